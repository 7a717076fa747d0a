import os

import pytest
from hypothesis import HealthCheck, settings

# Seeded and bounded so the suite is fast and repeatable (override with HYPOTHESIS_PROFILE=thorough).
settings.register_profile(
    "ci", max_examples=60, derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("thorough", max_examples=2000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


# Checks that need something outside Python (ffmpeg, Chromium). Where the environment promises it (CI sets
# QUATDYN_REQUIRE_BROWSER=1 and QUATDYN_REQUIRE_MP4=1) a missing piece fails the check instead of skipping it.
REQUIRED_CHECKS = {"browser": "QUATDYN_REQUIRE_BROWSER", "mp4": "QUATDYN_REQUIRE_MP4"}


def skip_unless_required(check: str, reason: str) -> None:
    """Skip the running test with `reason`, or fail it if the environment requires `check` to run."""
    if os.environ.get(REQUIRED_CHECKS[check]) == "1":
        pytest.fail(f"{reason}, but {REQUIRED_CHECKS[check]}=1 requires the {check} check", pytrace=False)
    pytest.skip(reason)


def pytest_terminal_summary(terminalreporter, exitstatus, config):  # noqa: ARG001 (pytest's hook signature)
    """One line that says which checks did not run, so a skip is never silent."""
    skipped = terminalreporter.stats.get("skipped", [])
    if not skipped:
        terminalreporter.write_line("quatdyn: no check was skipped")
        return
    names = ", ".join(sorted({r.nodeid.split("::")[-1] for r in skipped}))
    terminalreporter.write_line(f"quatdyn: {len(skipped)} check(s) SKIPPED: {names}", yellow=True, bold=True)


@pytest.fixture(scope="session")
def dask_client():
    """One LocalCluster of two single-threaded worker processes shared by the Monte Carlo tests."""
    import logging

    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  silence_logs=logging.ERROR) as cluster, distributed.Client(cluster) as client:
        yield client
