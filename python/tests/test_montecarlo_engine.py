"""The Monte Carlo engine on real Dask clusters: bit-identical results for 1 and 2 workers, any chunking, an
interrupted and resumed study, a killed worker and a truncated part file; a scheduler and two workers started as
separate ``dask`` processes; the impact offsets against pymap3d; the footprint's spread against the linear
prediction from two deterministic runs."""

from __future__ import annotations

import json
import math
import os
import pathlib
import pickle
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pyarrow.parquet as pq
import pytest

from mc_cases import FAST
from quatdyn import _quatdyn as _k
from quatdyn import montecarlo as mc
from quatdyn.studies.montecarlo import engine
from quatdyn.cli import main

pytest.importorskip("distributed")


DISPERSIONS = """
[dispersion.gamma]
key = "entry.flight_path_angle"
distribution = "normal"
sigma = "0.1 deg"
[dispersion.warhead]
key = "vehicle.component.warhead.mass"
distribution = "uniform"
half_width = "3 kg"
[dispersion.cg]
key = "vehicle.cg_offset"
distribution = "normal"
sigma = "1 mm"
[dispersion.att]
key = "attitude.rotation_error"
distribution = "normal"
sigma = "0.5 deg"
[dispersion.rho]
key = "atmosphere.density_scale"
distribution = "lognormal"
sigma_log = 0.05
"""


def study(runs: int = 24, chunk: int | None = 5, extra: str = "") -> str:
    chunking = "" if chunk is None else f"chunk = {chunk}\n"
    return f"{FAST}\n[montecarlo]\nruns = {runs}\nseed = 42\n{chunking}keep_histories = [3]\n{extra}\n" \
           f"{DISPERSIONS}"


def assert_same_rows(a: mc.MonteCarloResult, b: mc.MonteCarloResult) -> None:
    """Every column equal bit for bit (floats compared as integers, so NaNs must match too)."""
    assert a.table.column_names == b.table.column_names
    for name in a.table.column_names:
        x = a.table.column(name).to_numpy(zero_copy_only=False)
        y = b.table.column(name).to_numpy(zero_copy_only=False)
        if x.dtype == np.float64:
            assert np.array_equal(x.view(np.int64), y.view(np.int64)), name
        else:
            assert list(x) == list(y), name


def no_temporaries(d: pathlib.Path) -> bool:
    return not any(p.name.endswith(".tmp") for p in d.rglob("*"))


@pytest.fixture(scope="module")
def reference(tmp_path_factory, dask_client) -> mc.MonteCarloResult:
    return mc.run(study(), out=tmp_path_factory.mktemp("mc") / "ref", client=dask_client)


def test_study_is_complete_and_readable_by_pandas_and_dask(reference: mc.MonteCarloResult) -> None:
    import dask.dataframe as dd
    import pandas as pd

    r = reference
    assert r.table.column("run_id").to_pylist() == list(range(24))
    assert r.n_failed == 0 and set(r.table.column("status").to_pylist()) == {"ok"}
    assert len(list((r.path / "runs").glob("part-*.parquet"))) == 5
    from quatdyn import reentry as rt

    kept = rt.read_result(r.path / "histories" / "run-000003.parquet")  # a re-entry result: `quatdyn view` reads it
    assert kept.summary["downrange"] == r.column("downrange")[3] and kept.stopped_by == "altitude"
    df = pd.read_parquet(r.path / "runs")
    assert sorted(df["run_id"]) == list(range(24))
    ddf = dd.read_parquet(str(r.path / "runs")).compute()
    assert np.array_equal(np.sort(ddf["downrange"].to_numpy()), np.sort(r.column("downrange")))
    meta = pq.read_schema(r.path / "runs" / "part-000000.parquet")
    assert meta.field("gamma").metadata[b"unit"] == b"rad"
    assert meta.field("gamma").metadata[b"key"] == b"entry.flight_path_angle"
    assert meta.field("downrange").metadata[b"unit"] == b"m"
    m = json.loads((r.path / "manifest.json").read_text())
    assert m["seed"] == 42 and m["runs"] == 24 and len(m["spec_hash"]) == 64 and m["version"]
    assert (r.path / "nominal.parquet").is_file() and (r.path / "summary.json").is_file()
    assert no_temporaries(r.path)


def test_same_results_for_one_or_two_workers_and_any_chunking(tmp_path, reference, dask_client) -> None:
    one = mc.run(study(), out=tmp_path / "one", workers=1)
    assert_same_rows(reference, one)
    for chunk in (1, 7, 24):
        other = mc.run(study(chunk=chunk), out=tmp_path / f"c{chunk}", client=dask_client)
        assert_same_rows(reference, other)
        assert len(list((other.path / "runs").glob("part-*"))) == -(-24 // chunk)


def test_a_chunk_run_in_process_equals_the_workers(reference) -> None:
    s = mc.load(study())
    args = pickle.loads(pickle.dumps((s, 1, reference.manifest["impact_frame"])))  # what travels to a worker
    res = engine._run_chunk(*args)
    names = [f[0] for f in reference.manifest["figures"]]
    rows = reference.table.slice(5, 5)
    for j, n in enumerate(names):
        assert np.array_equal(res["figures"][:, j].view(np.int64), rows.column(n).to_numpy().view(np.int64)), n


def test_interrupted_study_resumes_to_the_same_results(tmp_path, reference, dask_client) -> None:
    out = tmp_path / "s"

    def stop_after_first_chunk(done: int, failed: int, total: int) -> None:
        if done > 0:
            raise KeyboardInterrupt

    with pytest.raises(mc.StudyInterrupted, match="--resume") as e:
        mc.run(study(), out=out, client=dask_client, progress=stop_after_first_chunk)
    assert e.value.done_chunks == 1 and len(list((out / "runs").glob("part-*"))) == 1
    assert no_temporaries(out)
    with pytest.raises(mc.StudyError, match="already holds a study"):
        mc.run(study(), out=out, client=dask_client)
    with pytest.raises(mc.StudyError, match="holds a different study"):
        mc.run(study(extra="sampling = \"lhs\""), out=out, client=dask_client, resume=True)
    assert len(list((out / "runs").glob("part-*"))) == 1  # refused runs touched nothing
    assert_same_rows(reference, mc.run(study(), out=out, client=dask_client, resume=True))


def test_interrupt_from_the_first_progress_call_is_a_study_interrupted(tmp_path, reference, dask_client) -> None:
    """The progress callback is first called before any chunk is sent; its KeyboardInterrupt there is the same
    StudyInterrupted as later, and the study resumes from nothing to the reference."""
    out = tmp_path / "s"

    def stop_at_once(done: int, failed: int, total: int) -> None:
        raise KeyboardInterrupt

    with pytest.raises(mc.StudyInterrupted, match="--resume") as e:
        mc.run(study(), out=out, client=dask_client, progress=stop_at_once)
    assert e.value.done_chunks == 0 and not list((out / "runs").glob("part-*"))
    assert no_temporaries(out)
    assert_same_rows(reference, mc.run(study(), out=out, client=dask_client, resume=True))


def test_resume_keeps_the_study_chunking(tmp_path, reference, dask_client) -> None:
    out = tmp_path / "s"

    def stop(done: int, failed: int, total: int) -> None:
        if done > 0:
            raise KeyboardInterrupt

    from quatdyn.studies.montecarlo.spec import balanced_chunk

    # no chunk given: a new study is chunked for the cluster it reaches (24 runs on two workers: 1), and keeps it
    k = balanced_chunk(24, sum(dask_client.nthreads().values()))
    with pytest.raises(mc.StudyInterrupted):
        mc.run(study(chunk=None), out=out, client=dask_client, progress=stop)
    with pytest.raises(mc.StudyError, match=f"chunked by {k} runs, not 5"):
        mc.run(study(chunk=None), out=out, client=dask_client, resume=True, chunk=5)
    res = mc.run(study(chunk=None), out=out, client=dask_client, resume=True)
    assert len(list((out / "runs").glob("part-*"))) == -(-24 // k) and res.manifest["chunk"] == k
    assert res.manifest["spec_hash"] == reference.manifest["spec_hash"]  # chunking is not part of the study
    assert_same_rows(reference, res)


def test_truncated_and_missing_parts_are_recomputed_on_resume(tmp_path, reference, dask_client) -> None:
    out = tmp_path / "copy"
    shutil.copytree(reference.path, out)
    p2, p4 = out / "runs" / "part-000002.parquet", out / "runs" / "part-000004.parquet"
    data = p2.read_bytes()
    p2.write_bytes(data[: len(data) // 2])
    p4.unlink()
    with pytest.raises(mc.StudyError, match="damaged"):
        mc.read(out)
    seen = []
    res = mc.run(study(), out=out, client=dask_client, resume=True, progress=lambda d, f, t: seen.append(d))
    assert seen[0] == 24 - 5 - 4  # the three intact chunks were kept
    assert_same_rows(reference, res)
    assert pq.ParquetFile(p2).metadata.num_rows == 5


def test_resume_needs_a_study(tmp_path, dask_client) -> None:
    with pytest.raises(mc.StudyError, match="holds no study"):
        mc.run(study(), out=tmp_path / "none", client=dask_client, resume=True)


def test_killed_worker_loses_no_run(tmp_path) -> None:
    import logging

    import distributed

    text = study(runs=40, chunk=4)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  silence_logs=logging.CRITICAL) as cluster, distributed.Client(cluster) as client:
        undisturbed = mc.run(text, out=tmp_path / "calm", client=client)
        pids = sorted(client.run(os.getpid).values())
        killed: list[int] = []

        def kill_one(done: int, failed: int, total: int) -> None:
            if done > 0 and not killed:
                os.kill(pids[0], signal.SIGKILL)  # its pid, not by name: the nanny restarts a new process
                killed.append(pids[0])

        res = mc.run(text, out=tmp_path / "killed", client=client, progress=kill_one)
        assert killed
        client.wait_for_workers(2, timeout=30)
        assert pids[0] not in client.run(os.getpid).values()
    ids = res.table.column("run_id").to_pylist()
    assert ids == list(range(40))  # none missing, none twice
    assert_same_rows(undisturbed, res)


def test_scheduler_and_workers_as_separate_dask_processes(tmp_path, reference) -> None:
    sched_file = tmp_path / "scheduler.json"
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    log = open(tmp_path / "dask.log", "w")
    procs = [subprocess.Popen([sys.executable, "-m", "dask", "scheduler", "--host", "127.0.0.1", "--port", "0",
                               "--no-dashboard", "--scheduler-file", str(sched_file)], stdout=log, stderr=log, env=env)]
    try:
        deadline = time.monotonic() + 60
        while not sched_file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for _ in range(2):
            procs.append(subprocess.Popen([sys.executable, "-m", "dask", "worker", address, "--nthreads", "1",
                                           "--nworkers", "1", "--no-dashboard", "--host", "127.0.0.1"],
                                          stdout=log, stderr=log, env=env))
        import distributed

        with distributed.Client(address, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
            assert len(set(c.run(os.getpid).values())) == 2
        f = tmp_path / "study.toml"
        f.write_text(study(), encoding="utf-8")
        assert main(["montecarlo", str(f), "--out", str(tmp_path / "remote"), "--scheduler", address]) == 0
        assert_same_rows(reference, mc.read(tmp_path / "remote"))
        assert main(["montecarlo", str(f), "--out", str(tmp_path / "by-file"), "--scheduler-file",
                     str(sched_file)]) == 0
        assert_same_rows(reference, mc.read(tmp_path / "by-file"))
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
        log.close()


def test_cli_ctrl_c_leaves_complete_parts_for_resume(tmp_path, dask_client) -> None:
    # 200 tasks of 2 runs (seconds of work): SIGINT lands while most are outstanding
    text = study(runs=400, chunk=2)
    f = tmp_path / "study.toml"
    f.write_text(text, encoding="utf-8")
    out = tmp_path / "cli"
    # a shell's background job inherits SIGINT ignored, and Python keeps it so: give the child the default back
    proc = subprocess.Popen([sys.executable, "-m", "quatdyn", "montecarlo", str(f), "--out", str(out), "--workers",
                             "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 90
    while len(list((out / "runs").glob("part-*"))) < 2 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.02)
    assert proc.poll() is None, "the study ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "--resume" in err.strip().splitlines()[-1]
    parts = {p.name: p.stat().st_mtime_ns for p in (out / "runs").glob("part-*")}
    assert 2 <= len(parts) < 200 and no_temporaries(out)
    res = mc.run(f, out=out, client=dask_client, resume=True)
    assert res.table.column("run_id").to_pylist() == list(range(400))
    assert all((out / "runs" / name).stat().st_mtime_ns == t for name, t in parts.items())  # kept, not redone


def test_rerun_replays_one_run_bit_identically(reference, capsys) -> None:
    assert main(["montecarlo", str(reference.path / "study.toml"), "--out", str(reference.path), "--rerun", "7"]) == 0
    out = capsys.readouterr().out
    assert "identical to the study's row: yes, bit for bit" in out
    hist = pq.read_table(reference.path / "rerun" / "run-000007.parquet")
    assert hist.num_rows > 500 and "alpha_total" in hist.column_names
    with pytest.raises(mc.SpecError, match="outside 0 … 23"):
        mc.rerun(reference.path, 24)


def test_failed_runs_are_recorded_and_the_study_goes_on(tmp_path, dask_client) -> None:
    text = f"""{FAST}
[montecarlo]
runs = 12
chunk = 4
[dispersion.nose]
key = "vehicle.shell.thickness_nose"
distribution = "uniform"
low = "-10 mm"
high = "30 mm"
"""
    res = mc.run(text, out=tmp_path / "f", client=dask_client)
    x = res.column("nose")
    failed = np.array([s != "ok" for s in res.table.column("status").to_pylist()])
    assert np.array_equal(failed, x <= 0) and failed.any() and not failed.all()
    msgs = [m for m, bad in zip(res.table.column("message").to_pylist(), failed) if bad]
    assert all("shell" in m for m in msgs)
    assert np.all(np.isnan(res.column("downrange")[failed]))
    s = res.summary()
    assert s["failed"] == failed.sum() and s["figures"]["downrange"]["n"] == (~failed).sum()


def test_impact_offsets_agree_with_pymap3d(reference) -> None:
    # downrange/crossrange: the ENU offset of each impact from the nominal impact (pymap3d, an independent
    # geodesy implementation), projected on the nominal's final heading
    import pymap3d

    from quatdyn import reentry as rt

    nom = rt.read_result(reference.path / "nominal.parquet")
    lat0, lon0, h0, az = (float(nom[c][-1]) for c in ("latitude", "longitude", "altitude", "heading"))
    lat, lon = reference.column("impact_latitude"), reference.column("impact_longitude")
    e, n, _ = pymap3d.geodetic2enu(lat, lon, np.zeros_like(lat), lat0, lon0, h0)
    s, c = math.sin(math.radians(az)), math.cos(math.radians(az))
    assert np.max(np.abs(reference.column("downrange") - (e * s + n * c))) < 1e-3
    assert np.max(np.abs(reference.column("crossrange") - (e * c - n * s))) < 1e-3
    assert np.ptp(reference.column("downrange")) > 1e3  # a real spread, not a degenerate check


def test_downrange_spread_matches_the_linear_prediction(tmp_path, dask_client) -> None:
    # one input, small σ: σ(downrange) ≈ |∂d/∂γ| σ_γ, ∂d/∂γ by a central difference of two deterministic runs;
    # the sample σ of n normal values has relative standard error 1/√(2(n − 1)) — allowed 3 of them
    n, sigma = 300, math.radians(0.02)
    text = f"""{FAST}
[montecarlo]
runs = {n}
seed = 5
[dispersion.gamma]
key = "entry.flight_path_angle"
distribution = "normal"
sigma = "0.02 deg"
"""
    res = mc.run(text, out=tmp_path / "lin", client=dask_client)
    g0 = math.radians(-25)
    study = mc.load(text)
    fig, status, _ = _k.montecarlo_chunk(study.core._core, list(study.setters), [g0 + sigma, g0 - sigma],
                                         res.manifest["impact_frame"], [], [None, None])
    i = [f[0] for f in res.manifest["figures"]].index("downrange")
    slope = (fig[0][i] - fig[1][i]) / (2 * sigma)
    predicted = abs(slope) * sigma
    sample = float(np.std(res.column("downrange"), ddof=1))
    tol = 3 / math.sqrt(2 * (n - 1))
    assert abs(sample / predicted - 1) < tol, (sample, predicted)
    assert predicted > 100.0


def test_report_has_the_monte_carlo_section(reference, tmp_path) -> None:
    from quatdyn.studies.montecarlo.report import write_report

    files = write_report(reference, tmp_path)
    assert {p.name for p in files} == {"footprint.png", "distributions.png", "tornado.png", "convergence.png",
                                       "report.html"}
    page = (tmp_path / "report.html").read_text(encoding="utf-8")
    assert 'id="montecarlo"' in page and "CEP50" in page and "99 % ellipse" in page
    assert page.count("<img alt=") == 4 and "mc-footprint" in page and "Nominal run" in page


def test_pandas_and_html_views_of_a_study(reference: mc.MonteCarloResult) -> None:
    df = reference.to_pandas()
    assert df is reference.runs and df.attrs["units"] == reference.units
    view = reference._repr_html_()
    s = reference.summary()
    assert f"{s['runs']} runs, {s['failed']} failed" in view
    for name, d in s["figures"].items():
        assert f">{name}<" in view
        if d["mean"] == d["mean"]:
            assert f"<td>{d['mean']:.6g}</td>" in view
