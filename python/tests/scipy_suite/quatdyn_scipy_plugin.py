"""scipy's own tests of ``scipy.spatial.transform`` run against quatdyn (``make test``): a pytest plugin that, before
scipy's test modules are imported, points scipy's class names (``Rotation``, ``Slerp``, ``RotationSpline``,
``RigidTransform``) at quatdyn's, and registers quatdyn's methods in scipy's array-API capability table under the
same entries as scipy's (the test modules look their marks up there). The tests themselves are scipy's, unchanged,
from its installed wheel. Deselected tests and their reasons are in ``DESELECTED`` (and docs/scipy-compat.md);
the run fails if more than 1 % of the tests are deselected, skipped or failing.

    python -m pytest -p quatdyn_scipy_plugin --pyargs scipy.spatial.transform.tests   (PYTHONPATH=this folder)
"""

from __future__ import annotations

from typing import Any

import pytest
import scipy.spatial.transform as sst
from scipy._lib._array_api import xp_capabilities_table

import quatdyn

CLASSES = ("Rotation", "Slerp", "RotationSpline", "RigidTransform")

#: test node id (as scipy names it) → why it cannot pass against another implementation
DESELECTED: dict[str, str] = {
    "test_rotation.py::test_cython_backend_selection":
        "asserts which of scipy's private backend modules (`_rotation_cy`, `_rotation_xp`) an instance holds in "
        "its `_backend` attribute: scipy's internals, not behaviour",
}

for _name in CLASSES:
    theirs, ours = getattr(sst, _name), getattr(quatdyn, _name)
    for attr in dir(theirs):
        try:
            t, o = getattr(theirs, attr), getattr(ours, attr)
            if t in xp_capabilities_table and o not in xp_capabilities_table:
                xp_capabilities_table[o] = xp_capabilities_table[t]
        except (AttributeError, TypeError):
            continue
    setattr(sst, _name, ours)

_counts = {"collected": 0, "deselected": 0, "passed": 0, "failed": 0, "skipped": 0}


def pytest_collection_modifyitems(config: Any, items: list[Any]) -> None:
    keep, drop = [], []
    for item in items:
        node = item.nodeid.split("/")[-1]
        (drop if node in DESELECTED else keep).append(item)
    _counts["collected"] = len(items)
    _counts["deselected"] = len(drop)
    if drop:
        config.hook.pytest_deselected(items=drop)
    items[:] = keep


def pytest_runtest_logreport(report: Any) -> None:
    if report.when == "call":
        _counts["passed" if report.passed else "failed" if report.failed else "skipped"] += 1
    elif report.when == "setup" and report.skipped:
        _counts["skipped"] += 1
    elif report.when == "setup" and report.failed:
        _counts["failed"] += 1


def pytest_terminal_summary(terminalreporter: Any) -> None:
    n = _counts["collected"]
    if not n:
        return
    ok = _counts["passed"]
    terminalreporter.write_line(
        f"quatdyn against scipy's own tests: {ok} of {n} pass ({100 * ok / n:.2f} %), "
        f"{_counts['deselected']} deselected, {_counts['skipped']} skipped by scipy's own marks, "
        f"{_counts['failed']} failed")


def pytest_sessionfinish(session: Any, exitstatus: int) -> None:
    n = _counts["collected"]
    if n and _counts["passed"] < 0.99 * n:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
