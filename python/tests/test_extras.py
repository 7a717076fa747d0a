"""Dependencies by use (issue 16): with numpy alone the scipy drop-in, dynamics, frames, filters and the re-entry
engine work; everything else names its extra in a one-line error. Checked in a child interpreter where every
optional package fails to import, as on a machine where `pip install quatdyn` brought numpy only."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

BLOCKER = textwrap.dedent("""
    import importlib.abc, sys
    OPTIONAL = {"rich", "pyarrow", "matplotlib", "plotly", "imageio_ffmpeg", "dask", "distributed", "scipy",
                "pandas"}

    class Block(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name.split(".")[0] in OPTIONAL:
                raise ModuleNotFoundError(f"No module named {name!r}", name=name)
            return None

    sys.meta_path.insert(0, Block())
""")


def run_bare(code: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", BLOCKER + textwrap.dedent(code), *args], capture_output=True,
                          text=True, timeout=300)


def test_numpy_alone_runs_the_core() -> None:
    res = run_bare("""
        import numpy as np
        import quatdyn
        from quatdyn import dynamics, frames, reentry, tracking
        r = quatdyn.Rotation.from_euler("ZYX", [0.3, 0.2, 0.1]) * quatdyn.Rotation.random(5, rng=1)
        assert r.as_matrix().shape == (5, 3, 3)
        assert abs(quatdyn.Quaternion(1.0, 2.0, 3.0, 4.0).norm() - 30 ** 0.5) < 1e-12
        a = dynamics.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.2, 0.3], (0.0, 1.0))
        assert a.q_nb.shape[1] == 4
        assert abs(frames.geodetic_to_ecef(0.0, 0.0, 0.0)[0] - 6378137.0) < 1e-6
        kf = tracking.KalmanFilter(np.zeros(2), np.eye(2))
        kf.predict(np.eye(2), 0.1 * np.eye(2))
        res = reentry.run('[output]\\ninterval = "0.5 s"\\n[integrator]\\nrtol = 1e-6\\natol = 1e-6\\n', case="empty")
        assert res.stopped_by == "altitude"
        import sys, tempfile, pathlib
        with tempfile.TemporaryDirectory() as d:
            res.write(d, formats=("csv",))
            assert sorted(p.name for p in pathlib.Path(d).iterdir()) == ["empty.csv", "empty.scenario.toml", "empty.summary.json"]
        assert not {"scipy", "pyarrow", "rich", "matplotlib", "dask"} & set(sys.modules)
        print("ok")
    """)
    assert res.returncode == 0 and res.stdout.strip() == "ok", res.stderr[-3000:]


@pytest.mark.parametrize("code, extra, module", [
    ("res.to_parquet(d + '/x.parquet')", "study", "pyarrow"),
    ("plotting.plot_reentry([res], d)", "plot", "matplotlib"),
    ("montecarlo.load(open('examples/montecarlo_warhead.toml').read()).inputs(0, 2)", "montecarlo", "scipy"),
    ("quatdyn.Rotation.identity().to_scipy()", "scipy", "scipy"),
])
def test_each_feature_names_its_extra(code: str, extra: str, module: str) -> None:
    res = run_bare(f"""
        import tempfile
        import quatdyn
        from quatdyn import montecarlo, plotting, reentry
        res = reentry.run('[output]\\ninterval = "0.5 s"\\n[integrator]\\nrtol = 1e-6\\natol = 1e-6\\n', case="empty")
        with tempfile.TemporaryDirectory() as d:
            try:
                {code}
            except quatdyn.MissingExtraError as e:
                assert isinstance(e, ImportError) and isinstance(e, quatdyn.QuatdynError)
                print(e.extra, e.name, str(e), sep="|")
    """)
    assert res.returncode == 0, res.stderr[-3000:]
    got_extra, got_module, message = res.stdout.strip().split("|")
    assert (got_extra, got_module) == (extra, module) and "\n" not in message
    assert (f"quatdyn[{extra}]" if extra != "scipy" else "pip install scipy") in message


def test_the_cli_without_its_extra_says_so_in_one_line() -> None:
    res = run_bare("""
        import sys
        from quatdyn.cli import main
        sys.exit(main(["reentry", "--case", "empty", "--out", sys.argv[1]]))
    """, "/tmp/quatdyn-no-extra-out")
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "quatdyn[study]" in lines[0] and "rich" in lines[0], res.stderr
