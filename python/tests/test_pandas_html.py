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


# ---- every other result type: to_pandas holds the result's arrays exactly, with a unit per column ----

from quatdyn import attitude as att  # noqa: E402
from quatdyn import dynamics as dyn  # noqa: E402
from quatdyn import tracking as trk  # noqa: E402
from quatdyn import Rotation  # noqa: E402


def _columns(df, name: str, shape: tuple[int, ...]) -> np.ndarray:
    """Reassembles the (N, …) array a result holds from the frame's ``name_…`` columns (C order)."""
    if not shape[1:]:
        return df[name].to_numpy()
    import re

    # (N, k): name_<label>; (N, a, b): name_<i>_<j> (so x_smooth_0 is not a column of x)
    pattern = re.compile(re.escape(name) + (r"_[^_]+" if len(shape) == 2 else r"_\d+_\d+") + "$")
    cols = [c for c in df.columns if pattern.match(c)]
    assert len(cols) == int(np.prod(shape[1:])), (name, cols)
    return np.column_stack([df[c].to_numpy() for c in cols]).reshape(shape)


def _round_trip(df, arrays: dict[str, np.ndarray], units: dict[str, str]) -> None:
    for name, a in arrays.items():
        np.testing.assert_array_equal(_columns(df, name, a.shape), a, err_msg=name)
    for col, unit in units.items():
        assert df.attrs["units"][col] == unit, col
    assert set(df.attrs["units"]) == set(df.columns)


def test_attitude_and_six_dof_results() -> None:
    a = dyn.simulate_attitude(np.diag([1.0, 2.0, 3.0]), q0_nb=[1, 0, 0, 0], omega0_b=[0.1, 1.0, 0.0], t_span=(0.0, 2.0))
    df = a.to_pandas()
    assert list(df.columns[:5]) == ["t", "q_nb_w", "q_nb_x", "q_nb_y", "q_nb_z"]
    _round_trip(df, {"t": a.t, "q_nb": a.q_nb, "omega_b": a.omega_b, "energy": a.energy, "momentum_ref": a.momentum_ref},
                {"t": "s", "q_nb_w": "1", "omega_b_z": "rad/s", "energy": "J", "momentum_ref_x": "kg·m²/s"})
    s = dyn.simulate(2.0, np.eye(3), [0, 0, 1000.0], [30, 0, 0], [1, 0, 0, 0], [0, 0, 0.3], (0, 10),
                     gravity=[0, 0, -9.80665])
    _round_trip(s.to_pandas(), {"t": s.t, "r_i": s.r_i, "v_i": s.v_i, "q_ib": s.q_ib, "omega_b": s.omega_b},
                {"r_i_z": "m", "v_i_x": "m/s", "q_ib_w": "1"})


def test_track_result_with_the_smoother() -> None:
    rng = np.random.default_rng(3)
    F = np.array([[1.0, 1.0], [0.0, 1.0]])
    zs = np.cumsum(rng.normal(size=30))[:, None]
    t = trk.run([0.0, 0.0], np.eye(2), F, 0.01 * np.eye(2), [[1.0, 0.0]], [[1.0]], zs, smooth=True)
    df = t.to_pandas()
    assert {"x_0", "P_1_1", "innovation_0", "nis", "x_smooth_1", "P_smooth_0_1"} <= set(df.columns)
    _round_trip(df, {"x": t.x, "P": t.P, "innovation": t.innovation, "nis": t.nis, "x_smooth": t.x_smooth,
                     "P_smooth": t.P_smooth}, {"nis": "1"})


def test_mekf_run_and_attitude_solution() -> None:
    dt, n = 0.5, 40
    omega = np.array([0.0, 0.0, 0.02])
    q_true = Rotation.from_rotvec(dt * np.arange(n)[:, None] * omega).as_quat(scalar_first=True)
    gyro, _ = att.simulate_gyro(np.tile(omega, (n, 1)), dt, sigma_v=1e-5, sigma_u=1e-8, seed=1)
    st, cov = att.simulate_star_tracker(q_true, sigma_cross=2e-5, sigma_boresight=2e-5, seed=2)
    run = att.MEKF(q_true[0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=1e-3, sigma_bias0=1e-5).run(
        gyro, dt, star_tracker=(st, cov))
    df = run.to_pandas()
    _round_trip(df, {"t": run.t, "q_nb": run.q_nb, "bias_b": run.bias_b, "covariance": run.covariance,
                     "nis_star_tracker": run.nis_star_tracker},
                {"covariance_0_0": "rad²", "covariance_0_3": "rad²/s", "covariance_4_4": "rad²/s²", "bias_b_x": "rad/s"})
    view = run._repr_html_()
    assert "<b>MEKFRun</b>" in view and "final 1σ bias" in view
    body = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    sol = att.quest(body, body, sigma=[1e-3, 1e-3])
    one = sol.to_pandas()
    assert len(one) == 1 and one.attrs["method"] == sol.method
    np.testing.assert_array_equal(one[["q_nb_w", "q_nb_x", "q_nb_y", "q_nb_z"]].to_numpy()[0], sol.q_nb)
    np.testing.assert_array_equal(_columns(one, "covariance", (1, 3, 3))[0], sol.covariance)
    assert one["loss"].iloc[0] == sol.loss and one.attrs["units"]["covariance_2_2"] == "rad²"


def test_html_views_of_the_other_results() -> None:
    a = dyn.simulate_attitude(np.diag([1.0, 2.0, 3.0]), q0_nb=[1, 0, 0, 0], omega0_b=[0.1, 1.0, 0.0], t_span=(0.0, 2.0))
    t = trk.run([0.0], np.eye(1), np.eye(1), 0.01 * np.eye(1), [[1.0]], [[1.0]], np.ones((5, 1)))
    body = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    sol = att.quest(body, body, sigma=[1e-3, 1e-3])
    s = dyn.simulate(2.0, np.eye(3), [0, 0, 1000.0], [30, 0, 0], [1, 0, 0, 0], [0, 0, 0.3], (0, 10),
                     gravity=[0, 0, -9.80665])
    for obj, title, must in [
        (a, "AttitudeResult", ["max |‖q‖ − 1|", "rad/s", f"{a.t[-1]:.6g}"]),
        (s, "SixDofResult", ["final r_i", f"{s.r_i[-1, 2]:.6g}"]),
        (t, "TrackResult", ["mean NIS", "χ² with 1 dof"]),
        (sol, "AttitudeSolution", [sol.method, f"{sol.loss:.6g}"]),
    ]:
        view = obj._repr_html_()
        p = _Wellformed()
        p.feed(view)
        assert p.depth == 0, title
        assert f"<b>{title}</b>" in view
        for m in must:
            assert html.escape(m) in view, (title, m)


def test_sensor_results() -> None:
    from quatdyn import sensors

    origin = np.array([[7.0e6, 0.0, 0.0], [0.0, 7.2e6, 1.0e5]])
    hit = sensors.intersect(origin, -origin)
    df = hit.to_pandas()
    np.testing.assert_array_equal(_columns(df, "point_ecef", (2, 3)), hit.point_ecef)
    for name in ("latitude", "longitude", "range", "incidence"):
        np.testing.assert_array_equal(df[name].to_numpy(), getattr(hit, name))
    assert df.attrs["units"]["range"] == "m" and df.attrs["units"]["latitude"] == "deg"
    look = sensors.Sensor(half_angle=10.0).look([[0.0, 0.1, 1.0], [1.0, 0.0, 0.0]], deg=False)
    lf = look.to_pandas()
    np.testing.assert_array_equal(lf["off_boresight"].to_numpy(), look.off_boresight)
    np.testing.assert_array_equal(lf["in_view"].to_numpy() == 1.0, look.in_view)
    assert lf.attrs["units"]["clock"] == "rad" and look.angle_unit == "rad"
