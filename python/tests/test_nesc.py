"""quatdyn against NASA's NESC 6-DOF check cases (NASA/TM-2015-218675): at every reference sample every compared
variable lies inside the band the reference tools span, widened by the stated tolerance (quatdyn.studies.nesc). The
reference time histories are the report's own, copied with their provenance into examples/nesc/reference."""

from __future__ import annotations

import json

import numpy as np
import pytest

from quatdyn import flight
from quatdyn.studies import nesc as _nesc


@pytest.mark.parametrize("case", _nesc.CASES_WITH_DATA)
def test_check_case_lies_inside_the_band_of_the_reference_tools(case: int, capsys: pytest.CaptureFixture[str]) -> None:
    result = flight.run(_nesc.scenario_path(case))
    excursions = _nesc.compare(case, result)
    with capsys.disabled():
        print("\n" + _nesc.table(case, excursions))
    compared = {e.variable for e in excursions}
    expected = {"altitude", "latitude", "longitude", "v_north", "v_east", "v_down", "yaw", "pitch", "roll",
                "p", "q", "r"}
    if _nesc.has_aerodynamics(result):
        expected |= set(_nesc.AIR)
    assert expected <= compared, expected - compared
    failed = [f"{e.variable}: {e.worst:.3g} {e.unit} outside the band at t = {e.time} s (allowed {e.tolerance:.3g})"
              for e in excursions if not e.passed]
    assert not failed, failed


def test_reference_data_keep_their_provenance() -> None:
    prov = json.loads((_nesc.ROOT / "reference" / "provenance.json").read_text())
    assert "NASA/TM-2015-218675" in prov["source"]
    for name, f in prov["files"].items():
        rows = (_nesc.ROOT / "reference" / name).read_text().splitlines()
        assert len(rows) - 1 == f["rows"] and rows[0].split(",") == f["columns"], name
        assert len(f["sha256"]) == 64


def test_the_bands_are_a_real_check() -> None:
    # a run 0.1 % too heavy in drag (case 6) leaves the band: the comparison resolves what it claims to
    base = _nesc.scenario_path(6).read_text()
    r = flight.run(base.replace("C_D = 0.1", "C_D = 0.1001"))
    bad = [e.variable for e in _nesc.compare(6, r) if not e.passed]
    assert "altitude" in bad and "v_down" in bad, bad


@pytest.mark.parametrize("case", [3, 4, 5, 7, 8, 10])
def test_the_other_atmospheric_cases_run_and_obey_their_physics(case: int) -> None:
    r = flight.run(_nesc.scenario_path(case))
    assert r.stopped_by == "time" and abs(r["t"][-1] - 30.0) < 1e-12
    if case == 3:
        # pure damping (C_lp, C_mq, C_nr < 0, no static moment): the kinetic energy of rotation only decreases
        j = np.diag([0.00189422, 0.006211019, 0.007194665]) * 1.3558179483314004
        w = np.column_stack([r["p"], r["q"], r["r"]])
        e = 0.5 * np.einsum("ni,ij,nj->n", w, j, w)
        assert np.all(np.diff(e) <= 1e-15) and e[-1] < 1e-3 * e[0]
    if case in (4, 5):
        # the sphere falls with drag; over a non-rotating Earth it stays on its meridian (to rounding)
        assert r["altitude"][-1] < 0.6 * r["altitude"][0]
        if case == 4:
            assert np.max(np.abs(r["longitude"])) < 1e-30 and np.max(np.abs(r["v_east"])) < 1e-12
    if case == 7:
        # a steady east wind (20 ft/s) drags the sphere east, ever faster but never faster than the wind
        assert np.all(np.diff(r["v_east"]) > 0) and 0 < r["v_east"][-1] < 6.096
    if case == 8:
        # in the shear the wind at the sphere is the profile's value at its altitude
        expect = np.interp(r["altitude"], [0.0, 9144.0], [0.0, 70 * 0.3048])
        assert np.max(np.abs(r["wind_east"] - expect)) < 1e-9
    if case == 10:
        # launched north from the equator: the Coriolis force pushes it west of its meridian's rotation
        assert r["latitude"][-1] > 0.0 and r["v_east"][-1] < 0.0
