"""pandas and Jupyter faces of the re-entry results (issue 21, first part): ``EntryResult.to_pandas`` and
``summary_frame`` round-trip the result's own arrays and units exactly; ``_repr_html_`` of a result and of a
scenario shows what they hold, escaped."""

import html
import sys
from html.parser import HTMLParser

import numpy as np
import pytest

from quatdyn import reentry as rt
from quatdyn.errors import MissingExtraError

pd = pytest.importorskip("pandas")


@pytest.fixture(scope="module")
def result() -> rt.EntryResult:
    return rt.run(case="window")


def test_to_pandas_holds_every_series_bit_for_bit_with_its_unit(result: rt.EntryResult) -> None:
    df = result.to_pandas()
    assert list(df.columns) == list(result.columns)
    assert len(df) == len(result)
    for name, values in result.columns.items():
        got = df[name].to_numpy()
        assert got.dtype == np.float64
        np.testing.assert_array_equal(got, values, err_msg=name)  # NaN in the same places, the same bits elsewhere
    assert df.attrs["units"] == result.units
    assert df.attrs["descriptions"] == result.descriptions
    assert df.attrs["case"] == "window"
    # a copy: editing the frame leaves the result as it was
    before = result["altitude"].copy()
    df.loc[0, "altitude"] = -1.0
    np.testing.assert_array_equal(result["altitude"], before)


def test_summary_frame_is_one_row_with_the_summary_units(result: rt.EntryResult) -> None:
    s = result.summary_frame()
    assert s.shape == (1, len(result.summary))
    assert list(s.index) == ["window"] and s.index.name == "case"
    for k, v in result.summary.items():
        got = s.loc["window", k]
        assert (got == v) or (np.isnan(got) and np.isnan(v)), k
    assert s.attrs["units"] == result.summary_units


class _Wellformed(HTMLParser):
    """Counts open tags minus closed ones (void tags aside): zero for balanced markup."""

    def __init__(self) -> None:
        super().__init__()
        self.depth = 0

    def handle_starttag(self, tag: str, attrs: list) -> None:
        self.depth += 1

    def handle_endtag(self, tag: str) -> None:
        self.depth -= 1


def test_html_views_show_the_summary_and_the_resolved_scenario(result: rt.EntryResult) -> None:
    view = result._repr_html_()
    p = _Wellformed()
    p.feed(view)
    assert p.depth == 0
    for k, unit in result.summary_units.items():
        assert f">{html.escape(k)}<" in view
        assert f"<td>{html.escape(unit)}</td>" in view
    assert "ended by impact" in view
    peak = result.summary["peak_axial_load"]
    assert f"<td>{peak:.6g}</td>" in view
    scenario = rt.Scenario('[vehicle]\npreset = "window"\n')
    sv = scenario._repr_html_()
    assert html.escape(scenario.resolved()) in sv
    assert '"' not in sv.split("<pre>", 1)[1].split("</pre>", 1)[0]  # quotes in the TOML are escaped


def test_without_pandas_the_error_names_the_extra(result: rt.EntryResult, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(MissingExtraError, match=r"quatdyn\[pandas\]"):
        result.to_pandas()
    with pytest.raises(MissingExtraError, match=r"quatdyn\[pandas\]"):
        result.summary_frame()
