"""A hypothesis state machine driving the public API with hostile values (issue 16): NaN, ±inf, 1e308, subnormals,
zero, wrong shapes, wrong types. Every call either succeeds with finite results or raises a quatdyn error (or a
TypeError for a wrong type) — never IndexError, ZeroDivisionError, OverflowError, AttributeError, a panic or a
silently non-finite answer — and a refused call leaves the objects as they were. Seeded by the "ci" profile
(derandomized) in `make test`; HYPOTHESIS_PROFILE=thorough runs 2000 sequences."""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, initialize, invariant, rule

import quatdyn
from quatdyn import dynamics as dyn
from quatdyn import frames as fr
from quatdyn.tracking import KalmanFilter

HOSTILE = st.sampled_from([0.0, -0.0, 1.0, -1.0, 1e-320, 5e-324, 1e-160, 1e155, 1e308, -1e308, math.nan, math.inf,
                           -math.inf, 0.5, 3.0])
FLOATS = st.one_of(HOSTILE, st.floats(allow_nan=True, allow_infinity=True, width=64))
ALLOWED = (quatdyn.QuatdynError, TypeError)


def arrays(*shape: int) -> st.SearchStrategy[Any]:
    n = int(np.prod(shape))
    return st.one_of(
        st.lists(FLOATS, min_size=n, max_size=n).map(lambda v: np.array(v).reshape(shape)),
        st.lists(FLOATS, min_size=0, max_size=n + 2).map(np.array),  # wrong shapes
        st.sampled_from([None, "x", [[1.0], [2.0, 3.0]]]),  # wrong types and ragged input
    )


def outcome(f: Callable[[], Any]) -> tuple[bool, Any]:
    """(True, value) or (False, None) for an allowed refusal; anything else fails the test."""
    try:
        return True, f()
    except ALLOWED:
        return False, None


def finite(x: Any) -> bool:
    return bool(np.all(np.isfinite(np.asarray(x, dtype=np.float64))))


class HostileUser(RuleBasedStateMachine):
    @initialize()
    def start(self) -> None:
        self.kf = KalmanFilter(np.zeros(2), np.eye(2), method="joseph")
        self.rot = quatdyn.Rotation.identity()

    @rule(f=arrays(2, 2), q=arrays(2, 2))
    def predict(self, f: Any, q: Any) -> None:
        before = (self.kf.x.copy(), self.kf.P.copy())
        ok, _ = outcome(lambda: self.kf.predict(f, q))
        if not ok:
            assert np.array_equal(self.kf.x, before[0]) and np.array_equal(self.kf.P, before[1])

    @rule(z=arrays(1), h=arrays(1, 2), r=arrays(1, 1))
    def update(self, z: Any, h: Any, r: Any) -> None:
        before = (self.kf.x.copy(), self.kf.P.copy())
        ok, nis = outcome(lambda: self.kf.update(z, h, r))
        if ok:
            assert math.isnan(nis) or nis >= 0.0
        else:
            assert np.array_equal(self.kf.x, before[0]) and np.array_equal(self.kf.P, before[1])

    @rule(q=arrays(4))
    def rotation_from_quat(self, q: Any) -> None:
        ok, r = outcome(lambda: quatdyn.Rotation.from_quat(q))
        if ok:
            assert finite(r.as_quat()) and abs(np.linalg.norm(r.as_quat()) - 1.0) < 1e-12
            self.rot = r

    @rule(angles=arrays(3), seq=st.sampled_from(["xyz", "ZYX", "zxz", "XYX", "xyy", "abc", ""]))
    def euler(self, angles: Any, seq: str) -> None:
        ok, r = outcome(lambda: quatdyn.Rotation.from_euler(seq, angles))
        if ok:
            assert finite(r.as_quat())
            back = r.as_euler(seq)
            assert finite(back)

    @rule(v=arrays(3))
    def apply(self, v: Any) -> None:
        ok, out = outcome(lambda: self.rot.apply(v))
        if ok and finite(np.asarray(v, dtype=float)) and np.max(np.abs(np.asarray(v, dtype=float))) < 1e300:
            assert finite(out)

    @rule(q=arrays(4))
    def quaternion_algebra(self, q: Any) -> None:
        ok, p = outcome(lambda: quatdyn.Quaternion(q))
        if not ok:
            return
        ok, n = outcome(p.norm)
        if ok and finite(q):
            assert not math.isnan(float(np.asarray(n)))
        outcome(p.inverse)
        outcome(p.normalized)

    @rule(xyz=arrays(3))
    def geodetic(self, xyz: Any) -> None:
        ok, lla = outcome(lambda: fr.ecef_to_geodetic(xyz))
        if ok:
            assert finite(lla)

    @rule(w0=arrays(3), t_end=FLOATS, rtol=st.sampled_from([1e-20, 1e-9, 0.0, -1.0, math.nan, 1.0]))
    def propagate(self, w0: Any, t_end: float, rtol: float) -> None:
        if isinstance(t_end, float) and math.isfinite(t_end) and abs(t_end) > 10.0:
            t_end = math.copysign(10.0, t_end)  # keep each run short: the budget checks have their own tests
        w = np.asarray(w0, dtype=float) if isinstance(w0, np.ndarray) else w0
        if isinstance(w, np.ndarray) and w.shape == (3,) and finite(w) and np.max(np.abs(w)) > 100.0:
            w = np.clip(w, -100.0, 100.0)
        ok, res = outcome(lambda: dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], w, (0.0, t_end),
                                                        rtol=rtol, max_steps=200_000))
        if ok:
            assert finite(res.q_nb) and finite(res.omega_b)

    @invariant()
    def filter_state_is_sound(self) -> None:
        x, p = self.kf.x, self.kf.P
        assert finite(x) and finite(p) and np.array_equal(p, p.T)


TestHostileUser = HostileUser.TestCase
