"""The navigation study on the framework (quatdyn.studies.navigation, ``quatdyn navigate``): a run from the
command line with its result files and report, scenario errors named by key, and its Monte Carlo through the
Dask engine with a bit-identical rerun — with no change to the framework. The physics is checked in
test_navigation.py; here, that what the study reports is what the filter did (errors inside its own 3σ)."""

from __future__ import annotations

import json
import pathlib

import numpy as np
import pytest

from quatdyn import ScenarioError
from quatdyn import montecarlo as mc
from quatdyn.cli import main
from quatdyn.studies import framework

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = (ROOT / "examples" / "navigation" / "ins_gnss.toml").read_text(encoding="utf-8")
SHORT = '[trajectory]\nsegments = ["straight 10 s", "turn 10 s 90 deg", "straight 10 s"]\n'


def test_navigate_writes_results_and_a_report(tmp_path: pathlib.Path) -> None:
    f = tmp_path / "nav.toml"
    f.write_text(SCENARIO, encoding="utf-8")
    assert main(["navigate", str(f), "--out", str(tmp_path / "out"), "--report"]) == 0
    out = tmp_path / "out"
    for name in ("navigation.parquet", "navigation.csv", "report.html", "position_errors.png", "nis.png",
                 "track.png", "biases.png"):
        assert (out / name).is_file(), name
    res = framework.read_result(out / "navigation.parquet")
    assert res.study == "navigation" and res.units["err_n"] == "m" and res.units["sigma_att_d"] == "rad"
    # the filter's errors inside its own 3σ almost everywhere (the study's figure), the NIS near its 6 dof
    assert res.summary["within_3_sigma"] > 0.95
    assert 4.5 < res.summary["nis_mean"] < 7.5
    summary = json.loads((out / "navigation.summary.json").read_text())
    assert "horizontal_error_max" in json.dumps(summary)


def test_free_inertial_drift_grows_without_gnss() -> None:
    st = framework.get("navigation")
    free = st.run(st.load(SHORT + '[filter]\nmode = "free"\n[imu]\ngrade = "consumer"\n'))
    aided = st.run(st.load(SHORT + '[imu]\ngrade = "consumer"\n'))
    assert free.summary["horizontal_error_final"] > 10 * aided.summary["horizontal_error_final"]
    assert np.isnan(free.summary["within_3_sigma"])


@pytest.mark.parametrize("text, key, words", [
    ('[imu]\ngrade = "paper"\n', "imu.grade", "not one of"),
    ('[trajectory]\nsegments = ["loop 10 s"]\n', "trajectory.segments[0]", "expected"),
    ('[gnss]\noutages = ["50 s 40 s"]\n', "gnss.outages[0]", "start < stop"),
    ('[start]\nlat = "95 deg"\n', "start.lat", "beyond ±90°"),
    ('[filter]\ncolour = 1\n', "filter.colour", "unknown key"),
    ('[gnss]\nrate = "1000 1/s"\n', "gnss.rate", "at most the IMU"),
])
def test_a_bad_scenario_names_its_key(text: str, key: str, words: str) -> None:
    with pytest.raises(ScenarioError) as e:
        framework.get("navigation").load(text)
    assert e.value.key == key and words in str(e.value)


def test_monte_carlo_of_the_navigation_study(tmp_path: pathlib.Path, dask_client) -> None:
    text = SCENARIO.replace("runs = 100", "runs = 6").replace(
        'segments = ["straight 20 s", "turn 10 s 90 deg", "accelerate 10 s 10 m/s", "turn 10 s -90 deg", '
        '"climb 5 s 3 deg",\n            "straight 25 s", "turn 20 s 180 deg", "straight 20 s"]',
        'segments = ["straight 10 s", "turn 10 s 90 deg", "straight 10 s"]').replace('outages = ["70 s 110 s"]',
                                                                                    "outages = []")
    res = mc.run(text, out=tmp_path / "mc", client=dask_client, study_type="navigation")
    runs = res.runs
    assert len(runs) == 6 and res.n_failed == 0
    # each run drew its own sensor record: the figures differ from run to run
    assert runs["horizontal_error_final"].nunique() == 6
    history, figures, same = mc.rerun(tmp_path / "mc", 2)
    assert same is True
