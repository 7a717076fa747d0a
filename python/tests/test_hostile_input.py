"""Defects a hostile new user found (issue 16), each reproduced: refused with a clear error before any work, or
written so that an interruption leaves no partial file."""

from __future__ import annotations

import pathlib

import numpy as np
import pytest

import quatdyn
from quatdyn import reentry as rt
from quatdyn import tracking
from quatdyn.cli import main

FAST = '[output]\ninterval = "0.05 s"\n[integrator]\nrtol = 1e-6\natol = 1e-6\n'


def leftovers(d: pathlib.Path) -> list[str]:
    return [p.name for p in d.rglob("*") if ".tmp" in p.name]


def test_interrupted_csv_write_leaves_no_partial_file(tmp_path: pathlib.Path, monkeypatch) -> None:
    # (1) SIGINT while writing the CSV used to leave a truncated file: now a hidden temporary is renamed at the end
    res = rt.run(FAST, case="empty")

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savetxt", interrupted)
    with pytest.raises(KeyboardInterrupt):
        res.write(tmp_path, formats=("csv",))
    assert not (tmp_path / "empty.csv").exists() and leftovers(tmp_path) == []


def test_read_result_refuses_a_directory(tmp_path: pathlib.Path) -> None:
    # (6) two results in a directory were read as one
    res = rt.run(FAST, case="empty")
    res.to_parquet(tmp_path / "a.parquet")
    res.to_parquet(tmp_path / "b.parquet")
    with pytest.raises(quatdyn.ResultFileError, match="is a directory"):
        rt.read_result(tmp_path)


def test_cli_checks_the_output_directory_before_running(tmp_path: pathlib.Path, capsys, monkeypatch) -> None:
    # (7) `--out FILE` simulated first, then died with a traceback
    f = tmp_path / "taken"
    f.write_text("x", encoding="utf-8")
    monkeypatch.setattr(rt, "run", lambda *a, **k: pytest.fail("ran before checking --out"))
    assert main(["reentry", "--case", "empty", "--out", str(f)]) == 2
    assert capsys.readouterr().err.strip() == f"quatdyn: error: output directory {f} is a file"


@pytest.mark.parametrize("text, phrase", [
    ('[stop]\nmach = 100\n', "is not below the entry Mach number"),  # (13) was silently ignored
    ('[entry]\nflight_path_angle = "-91 deg"\n', "within ±90 deg"),  # (15) was accepted
])
def test_scenario_values_that_cannot_mean_anything_are_refused(text: str, phrase: str) -> None:
    with pytest.raises(quatdyn.ScenarioError, match=phrase):
        rt.Scenario(text)


def test_write_takes_one_format_as_a_string_and_refuses_before_creating(tmp_path: pathlib.Path) -> None:
    # (14) write(d, "csv") said "unknown output format 'c'"; write(d, ["hdf5"]) created d first
    res = rt.run(FAST, case="empty")
    paths = res.write(tmp_path / "one", "csv")
    assert sorted(p.suffix for p in paths) == [".csv", ".json", ".toml"]
    with pytest.raises(quatdyn.InputError, match="unknown output format 'hdf5'"):
        res.write(tmp_path / "never", ["hdf5"])
    assert not (tmp_path / "never").exists()


@pytest.mark.parametrize("method", tracking.METHODS)
def test_every_filter_form_refuses_a_negative_process_noise(method: str) -> None:
    # (3) joseph and conventional accepted -I and returned negative variances
    kf = tracking.KalmanFilter(np.zeros(2), np.eye(2), method=method)
    with pytest.raises(quatdyn.InputError, match="Q .*positive semi-definite"):
        kf.predict(np.eye(2), -np.eye(2))
    assert np.all(np.diag(kf.P) > 0)


def test_resolved_angles_are_written_as_given() -> None:
    # the resolved scenario printed -29.999999999999996 deg for -30 deg
    text = rt.Scenario('[entry]\nflight_path_angle = "-30 deg"\n').resolved()
    assert 'flight_path_angle = "-30 deg"' in text


def test_norms_neither_underflow_nor_overflow() -> None:
    # (10) the squares of 1e-160 underflow and of 1e200 overflow; exact answers by hand: |(a, a, 0, 0)| = a√2
    q = quatdyn.Rotation.from_quat([1e-160, 0.0, 0.0, 1e-160]).as_quat()
    np.testing.assert_allclose(q, [2**-0.5, 0.0, 0.0, 2**-0.5], rtol=1e-15)
    assert quatdyn.Quaternion(1e-200, 0, 0, 0).inverse().w == pytest.approx(1e200, rel=1e-15)
    assert quatdyn.Quaternion(1e200, 0, 0, 0).inverse().w == pytest.approx(1e-200, rel=1e-15)
    assert quatdyn.Quaternion(1e155, 1e155, 0, 0).norm() == pytest.approx(2**0.5 * 1e155, rel=1e-15)
    assert quatdyn.Quaternion(0, 0, 0, 0).norm() == 0.0
    with pytest.raises(ZeroDivisionError):
        quatdyn.Quaternion(0, 0, 0, 0).inverse()


@pytest.mark.parametrize("text, phrase", [
    ('[attitude]\nspin_rate = "1e6 rev/s"\n', "beyond 100 rev/s"),  # (4) ran for hours
    ('[entry]\nspeed = "1e308 m/s"\n', "beyond 100000 m/s"),  # (14) said "altitude is NaN or infinite"
    ('[integrator]\nmethod = "rk4"\nstep = "-1 ms"\n', "integrator.step: must be positive"),  # (14) "5000000 steps"
    ('[integrator]\nrtol = 1e-20\n', "below what f64 can deliver"),  # (5)
])
def test_scenarios_that_would_run_for_hours_or_mislead_are_refused(text: str, phrase: str) -> None:
    with pytest.raises(quatdyn.ScenarioError, match=phrase):
        rt.Scenario(text)


def test_propagation_arguments_are_checked_up_front() -> None:
    from quatdyn import dynamics

    j, q0, w0 = np.diag([1.0, 2.0, 3.0]), [1.0, 0.0, 0.0, 0.0], [0.1, 2.0, 0.1]
    with pytest.raises(quatdyn.InputError, match="below what f64 can deliver"):  # (5) 37 s and 5.3 GB
        dynamics.simulate_attitude(j, q0, w0, (0, 10), rtol=1e-20, atol=1e-30)
    with pytest.raises(quatdyn.InputError, match="no longer than the span"):  # (15) ‖q‖ = 6e17 silently
        dynamics.simulate_attitude(j, q0, w0, (0, 10), method="rk4", dt=100.0)
    with pytest.raises(quatdyn.InputError, match="max_steps"):  # (14) OverflowError
        dynamics.simulate_attitude(j, q0, w0, (0, 10), max_steps=-1)
    with pytest.raises(quatdyn.InputError, match="`method` must be one of"):  # (14) AttributeError
        dynamics.simulate_attitude(j, q0, w0, (0, 10), method=None)  # type: ignore[arg-type]
    with pytest.raises(quatdyn.InputError, match="at most 1e"):  # (9) asked numpy for 373 GiB
        dynamics.kinematics_accuracy(t_end=1e9)


def test_track_refuses_a_negative_run_count(capsys) -> None:
    with pytest.raises(SystemExit) as e:  # argparse: exit 2 with its usage line
        main(["track", "--runs", "-1"])
    assert e.value.code == 2 and "must be >= 1" in capsys.readouterr().err


def test_a_flipped_byte_in_a_data_page_is_detected(tmp_path: pathlib.Path) -> None:
    # (16) a corrupted page was read without complaint: pages carry CRC-32s, verified on read
    res = rt.run(FAST, case="empty")
    p = res.to_parquet(tmp_path / "r.parquet")
    import pyarrow.parquet as pq

    col = pq.ParquetFile(p).metadata.row_group(0).column(1)  # "altitude": one large page
    data = bytearray(p.read_bytes())
    data[col.data_page_offset + col.total_compressed_size // 2] ^= 0x10  # inside the page body, not its header
    p.write_bytes(bytes(data))
    with pytest.raises(quatdyn.ResultFileError, match="(?i)checksum|crc|corrupt"):
        rt.read_result(p)


@pytest.mark.parametrize("damage, phrase", [
    (lambda t: t.slice(0, 0), "holds 0 samples"),
    (lambda t: t.drop_columns(["alpha_total"]), "lacks the columns alpha_total"),
    (lambda t: t.set_column(t.column_names.index("altitude"), t.schema.field("altitude"),
                            __import__("pyarrow").array(np.full(t.num_rows, np.nan))), "'altitude' holds no finite"),
])
def test_view_refuses_a_damaged_result_and_writes_nothing(tmp_path: pathlib.Path, capsys, damage, phrase) -> None:
    # (8) 0 rows or a missing column gave tracebacks and left PNGs behind; an all-NaN column rendered with exit 0
    import pyarrow.parquet as pq

    p = rt.run(FAST, case="empty").to_parquet(tmp_path / "r.parquet")
    t = pq.read_table(p)
    pq.write_table(damage(t).replace_schema_metadata(t.schema.metadata), p)
    out = tmp_path / "view"
    assert main(["view", str(p), "--out", str(out), "--video", "none"]) == 2
    assert phrase in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize("text, phrase", [
    ('[vehicle]\npreset = "warhead"\n[[vehicle.component]]\nname = "big"\nshape = "cylinder"\nmass = "10 kg"\nstation = "1 m"\nradius = "3 m"\n'
     'length = "0.2 m"\n', "wider than the body"),
    ('[vehicle]\npreset = "warhead"\n[[vehicle.component]]\nname = "long"\nshape = "cylinder"\nmass = "10 kg"\nstation = "1.5 m"\n'
     'radius = "0.1 m"\nlength = "0.5 m"\n', "outside the body"),
    ('[vehicle]\npreset = "empty"\n[vehicle.shell]\ndensity = "1450 kg/m^3"\nthickness = "10 m"\n',
     "not below the base radius"),
    ('[vehicle]\nname = "x"\n[vehicle.base]\ndensity = "2700 kg/m^3"\nthickness = "4 mm"\n',
     "vehicle.geometry: is missing: without a preset a vehicle needs its geometry"),
])
def test_vehicles_that_cannot_be_built_are_refused(text: str, phrase: str) -> None:
    # (12) a 3 m component in a 0.25 m cone, a 10 m shell, and a name + base silently taken as the warhead
    with pytest.raises(quatdyn.ScenarioError) as e:
        rt.Scenario(text)
    assert phrase in str(e.value)


@pytest.mark.parametrize("a, b, w", [
    ([[0, 0, 0], [0, 0, 0]], [[1, 0, 0], [0, 1, 0]], None),
    ([[1, 0, 0], [0, 0, 0]], [[0, 0, 0], [0, 1, 0]], [1.0, 2.0]),
])
def test_align_vectors_with_zero_vectors_matches_scipy(a, b, w) -> None:
    # raised "input is degenerate" where scipy (the oracle) returns the identity and its rssd
    from scipy.spatial.transform import Rotation as SciRotation

    r, rssd = quatdyn.Rotation.align_vectors(a, b, w)
    r_s, rssd_s = SciRotation.align_vectors(a, b, w)
    np.testing.assert_array_equal(r.as_quat(), r_s.as_quat())
    assert rssd == pytest.approx(rssd_s, rel=1e-15)


def test_a_wrong_length_measurement_is_named_as_such() -> None:
    # (14) a 3-element z against a 2×2 H was reported as "H must be 3×2"
    kf = tracking.KalmanFilter(np.zeros(2), np.eye(2))
    with pytest.raises(quatdyn.InputError, match="z has 3 elements but H has 2 rows"):
        kf.update(np.zeros(3), np.eye(2), np.eye(2))


def test_the_summary_does_not_depend_on_the_output_interval() -> None:
    # (11) at interval = "1 s" the α envelope at 30 km was 1.09° against 1.38° at 2 ms: figures now come from
    # the integrator's steps
    coarse = rt.run(FAST.replace('"0.05 s"', '"1 s"'), case="warhead")
    fine = rt.run(FAST, case="warhead")
    assert len(coarse["t"]) < len(fine["t"]) / 10
    assert coarse.summary == fine.summary


@pytest.mark.parametrize("when", ["2152-01-01T00:00:00", "2200-06-01T12:30:00", "2600-01-01T00:00:00",
                                  "2999-12-31T23:59:59"])
def test_epochs_beyond_2152_are_the_dates_given(when: str) -> None:
    # (2) datetime64[ns] nanoseconds since 1858 overflowed in 2152: 2600 came back as a 2015 date and 2152–2300
    # were refused as "before 1972". Oracle: erfa (SOFA) dtf2d → utctai → taitt, TAI − UTC held at 37 s
    import warnings

    import erfa

    from quatdyn import frames as fr

    e = fr.Epoch.from_utc(when, ut1_minus_utc=0.0)
    y, mo, d = int(when[:4]), int(when[5:7]), int(when[8:10])
    h, mi, s = int(when[11:13]), int(when[14:16]), float(when[17:19])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # erfa calls years after its leap-second table "dubious"
        u1, u2 = erfa.dtf2d("UTC", y, mo, d, h, mi, s)
        t1, t2 = erfa.taitt(*erfa.utctai(u1, u2))
    assert abs((e.tt1 - t1) + (e.tt2 - t2)) * 86_400 < 1e-6  # s
    assert e.tt1 == t1


def test_epochs_outside_the_models_span_are_refused_clearly() -> None:
    from quatdyn import frames as fr

    for when in ("3000-01-01T00:00:00", "0999-12-31T00:00:00"):
        with pytest.raises(quatdyn.InputError, match="outside the years 1000 to 2999"):
            fr.Epoch.from_utc(when, ut1_minus_utc=0.0)
    with pytest.raises(quatdyn.InputError, match="before 1972"):
        fr.Epoch.from_utc("1600-01-01T00:00:00", ut1_minus_utc=0.0)
    # the day's own unit and a day-unit array both work; nanoseconds are kept
    d = fr.Epoch.from_utc(np.array(["2020-01-01", "2020-01-02"], dtype="datetime64[D]"), ut1_minus_utc=0.0)
    assert np.allclose(np.diff(d.jd_tt), 1.0, atol=1e-12)
    ns = fr.Epoch.from_utc(np.datetime64("2020-01-01T00:00:00.000000001"), ut1_minus_utc=0.0)
    s0 = fr.Epoch.from_utc(np.datetime64("2020-01-01T00:00:00"), ut1_minus_utc=0.0)
    assert abs((ns.tt2 - s0.tt2) * 86_400 - 1e-9) < 1e-13  # s: the ulp of tt2 there is 7e-15 s


def test_geodetic_conversions_refuse_what_they_cannot_give_back() -> None:
    # (15) ecef_to_geodetic([1e308, 1e308, 0]) was NaN; a point 7000 km below the surface came back as another
    from quatdyn import frames as fr

    with pytest.raises(quatdyn.InputError, match="beyond 1e15 m"):
        fr.ecef_to_geodetic([1e308, 1e308, 0.0])
    with pytest.raises(quatdyn.InputError, match="not a unique geodetic point"):
        fr.geodetic_to_ecef(30.0, 40.0, -7000e3)
    back = fr.ecef_to_geodetic(fr.geodetic_to_ecef(30.0, 40.0, -6000e3))
    assert np.allclose(back, [30.0, 40.0, -6000e3], rtol=0, atol=1e-6)
    # far away the geodetic latitude tends to the geocentric one (their gap is ~e²a/r = 4e-11 rad at 1e15 m)
    far = fr.ecef_to_geodetic([9e14, 3e14, 2e14])
    assert abs(far[0] - np.degrees(np.arctan2(2e14, np.hypot(9e14, 3e14)))) < 1e-8


def test_existing_results_are_not_replaced_without_force(tmp_path: pathlib.Path, capsys) -> None:
    # (also) outputs were overwritten without a word: the command refuses before running, --force replaces
    sc = tmp_path / "fast.toml"
    sc.write_text(FAST + '[vehicle]\npreset = "empty"\n')
    args = ["reentry", "--scenario", str(sc), "--out", str(tmp_path / "o"), "--format", "csv"]
    assert main(args) == 0
    first = (tmp_path / "o" / "empty.csv").stat().st_mtime_ns
    capsys.readouterr()
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "empty.csv: exists; pass --force" in err[0], err
    assert (tmp_path / "o" / "empty.csv").stat().st_mtime_ns == first
    assert main(args + ["--force"]) == 0
    assert (tmp_path / "o" / "empty.csv").stat().st_mtime_ns != first
