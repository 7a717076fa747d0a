"""Hypothesis strategies: random and adversarial rotations (near gimbal lock, 180°, tiny angles, non-unit
quaternions) in stacks of several shapes."""

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

SEQS = [a + b + c for a in "xyz" for b in "xyz" for c in "xyz" if a != b and b != c]
SEQS = SEQS + [s.upper() for s in SEQS]
SHAPES = [(), (0,), (1,), (3,), (3, 4)]


@st.composite
def quat_arrays(draw, shapes=SHAPES):
    """Scalar-last quaternion arrays (not necessarily unit) of shape (*shape, 4)."""
    shape = draw(st.sampled_from(shapes))
    n = int(np.prod(shape)) if shape else 1
    kind = draw(st.sampled_from(["random", "adversarial", "scaled"]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    q = rng.normal(size=(n, 4))
    if kind == "adversarial" and n:
        from scipy.spatial.transform import Rotation as SR

        choice = rng.integers(0, 5, size=n)
        for i in range(n):
            c = choice[i]
            if c == 0:  # near gimbal lock of a random sequence
                seq = SEQS[rng.integers(0, 24)]
                proper = seq[0].lower() == seq[2].lower()
                mid = rng.choice([0.0, np.pi]) if proper else rng.choice([np.pi / 2, -np.pi / 2])
                off = rng.choice([0.0, 1e-9, 1e-7, 1e-5])
                mid = off if mid == 0 else mid - np.sign(mid) * off
                q[i] = SR.from_euler(seq, [rng.uniform(-3, 3), mid, rng.uniform(-3, 3)]).as_quat()
            elif c == 1:  # 180° and just below
                ax = rng.normal(size=3)
                q[i] = SR.from_rotvec(ax / np.linalg.norm(ax) * (np.pi - rng.choice([0, 1e-9, 1e-6]))).as_quat()
            elif c == 2:  # tiny angles
                q[i] = SR.from_rotvec(rng.normal(size=3) * rng.choice([0, 1e-12, 1e-8, 1e-4])).as_quat()
            elif c == 3:  # w ≈ -1
                q[i] = [1e-9, -2e-9, 3e-9, -1.0]
            else:  # w = 0 exactly
                v = rng.normal(size=3)
                q[i] = [*v, 0.0]
    if kind == "scaled":
        q *= rng.choice([1e-6, 1e3, 7.0])
    return q.reshape(shape + (4,))


def unit_vectors(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def wrap(a):
    """Angles mod 2π into [-π, π)."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def same_rotation(qa, qb, atol=1e-12):
    """Quaternion arrays describe the same rotations (q ≡ −q)."""
    qa, qb = np.asarray(qa).reshape(-1, 4), np.asarray(qb).reshape(-1, 4)
    if len(qa) == 0:
        return len(qb) == 0
    d = np.abs(np.abs(np.sum(qa * qb, axis=1)) - 1.0)
    return bool(np.all(d < atol))


PAIRING_SHAPES = [(), (1,), (6,), (1, 1), (2, 3), (3, 1), (1, 6)]


def check_apply_pairs_as_scipy(ours, theirs, v: np.ndarray, atol: float) -> None:
    """``ours.apply(v)`` against scipy's ``theirs.apply(v)``: scipy decides the result's shape and whether the
    pairing raises (quatdyn's kernel is tried first and must refuse what it does not pair as numpy does)."""
    import pytest

    try:
        want = theirs.apply(v)
    except ValueError:
        with pytest.raises(ValueError):
            ours.apply(v)
        return
    got = ours.apply(v)
    assert got.shape == want.shape
    np.testing.assert_allclose(got, want, atol=atol)
