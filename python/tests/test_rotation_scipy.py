"""quatdyn.Rotation against scipy.spatial.transform.Rotation (scipy 1.17) as the oracle, by hypothesis.

Tolerances: 1e-12 in quaternion/matrix entries and radians unless a comment says why an entry is looser."""

import pickle
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation as SR
from scipy.spatial.transform import RotationSpline as SRS
from scipy.spatial.transform import Slerp as SS
from strategies import PAIRING_SHAPES, SEQS, check_apply_pairs_as_scipy, quat_arrays, same_rotation, wrap

import quatdyn as qd
from quatdyn import Rotation as QR


def pair(q):
    return QR.from_quat(q), SR.from_quat(q)


@given(quat_arrays())
def test_quat_matrix_rotvec_mrp(q):
    a, b = pair(q)
    assert a.shape == b.shape and a.single == b.single
    np.testing.assert_allclose(a.as_quat(), b.as_quat(), atol=1e-15)
    np.testing.assert_allclose(a.as_quat(canonical=True), b.as_quat(canonical=True), atol=1e-15)
    np.testing.assert_allclose(a.as_quat(scalar_first=True), b.as_quat(scalar_first=True), atol=1e-15)
    np.testing.assert_allclose(a.as_matrix(), b.as_matrix(), atol=1e-15 * 4)
    np.testing.assert_allclose(a.as_rotvec(), b.as_rotvec(), atol=1e-12)
    np.testing.assert_allclose(a.as_rotvec(degrees=True), b.as_rotvec(degrees=True), atol=1e-10)
    np.testing.assert_allclose(a.as_mrp(), b.as_mrp(), atol=1e-12)
    np.testing.assert_allclose(a.magnitude(), b.magnitude(), atol=1e-12)
    m = b.as_matrix()
    assert same_rotation(QR.from_matrix(m).as_quat(), b.as_quat(), 1e-14)
    assert same_rotation(QR.from_rotvec(b.as_rotvec()).as_quat(), b.as_quat(), 1e-14)
    assert same_rotation(QR.from_mrp(b.as_mrp()).as_quat(), b.as_quat(), 1e-14)
    assert same_rotation(QR.from_quat(np.roll(q, 1, axis=-1), scalar_first=True).as_quat(), b.as_quat(), 1e-15)


def euler_tolerance(r: SR, axes: np.ndarray, extrinsic: bool) -> np.ndarray:
    """Allowed angle difference (rad) per rotation: 1e-13, plus 1e-15/δ near gimbal lock, where δ is the sine of
    the middle angle's distance from lock. Lock is when the first axis lines up with the rotated last one
    (R = R₁R₂R₃ intrinsic: n₁·R n₃ = ±1; extrinsic, R = R₃R₂R₁: n₃·R n₁ = ±1); there the split between the
    first and third angle loses 1/δ of the quaternion's last-bit agreement. Measured over 10⁵ rotations of all
    24 sequences: ≤ 5.3e-15 rad for δ > 0.01 and err·δ ≤ 1.3e-16 below, so the terms have 19× and 7× margins
    (and the suite passes the `thorough` hypothesis profile, 2000 examples).
    Once both libraries snap to lock (δ below scipy's 1e-7 rad) the angles agree to the first term again."""
    m = r.as_matrix().reshape(-1, 3, 3)
    first, last = (axes[2], axes[0]) if extrinsic else (axes[0], axes[2])
    c = np.einsum("i,nij,j->n", first, m, last)
    delta = np.sqrt(np.maximum(0.0, 1.0 - c * c))
    return 1e-13 + np.where(delta < 1e-7, 0.0, 1e-15 / np.maximum(delta, 1e-300))


@given(quat_arrays(), st.sampled_from(SEQS), st.booleans())
def test_euler_all_sequences(q, seq, degrees):
    a, b = pair(q)
    with warnings.catch_warnings(record=True) as wa:
        warnings.simplefilter("always")
        ea = a.as_euler(seq, degrees=degrees)
    with warnings.catch_warnings(record=True) as wb:
        warnings.simplefilter("always")
        eb = b.as_euler(seq, degrees=degrees)
    assert ea.shape == eb.shape
    assert (len(wa) > 0) == (len(wb) > 0), "gimbal-lock warning must match scipy's"
    scale = 180 / np.pi if degrees else 1.0
    axes = np.eye(3)[["xyz".index(c) for c in seq.lower()]]
    err = np.abs(wrap(ea / scale - eb / scale)).reshape(-1, 3)
    tol = euler_tolerance(b, axes, extrinsic=seq.islower())
    assert np.all(err <= tol[:, None]), f"{err.max(axis=1)} > {tol}"
    # the angles reproduce the rotation; at lock to the snapped ≤ 1e-7 rad offset of the middle angle
    back = QR.from_euler(seq, ea, degrees=degrees)
    assert np.all(back.approx_equal(a, atol=2e-7 if wa else 1e-10))
    assert same_rotation(QR.from_euler(seq, eb, degrees=degrees).as_quat(), SR.from_euler(seq, eb, degrees=degrees).as_quat(), 1e-14)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        a.as_euler(seq, suppress_warnings=True)


@given(st.integers(1, 3), st.sampled_from(["xyz", "XYZ"]), st.integers(0, 2**31))
def test_from_euler_short_sequences(n, letters, seed):
    rng = np.random.default_rng(seed)
    seq = "".join(rng.permutation(list(letters))[:n])
    for angles in [rng.uniform(-4, 4, size=n), rng.uniform(-4, 4, size=(5, n))]:
        assert same_rotation(QR.from_euler(seq, angles).as_quat(), SR.from_euler(seq, angles).as_quat(), 1e-14)
    if n == 1:
        r = QR.from_euler(seq, 0.3)
        assert r.single and same_rotation(r.as_quat(), SR.from_euler(seq, 0.3).as_quat())


@given(quat_arrays(shapes=[(), (4,)]), st.sampled_from(["e", "i", "extrinsic", "intrinsic"]), st.integers(0, 2**31))
def test_davenport(q, order, seed):
    rng = np.random.default_rng(seed)
    n1 = rng.normal(size=3)
    n2 = np.cross(n1, rng.normal(size=3))
    n3 = np.cross(n2, rng.normal(size=3))
    axes = np.array([n1, n2, n3])
    a, b = pair(q)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        da, db = a.as_davenport(axes, order), b.as_davenport(axes, order)
    err = np.abs(wrap(da - db)).reshape(-1, 3)
    tol = euler_tolerance(b, axes / np.linalg.norm(axes, axis=1, keepdims=True), extrinsic=order[0] == "e")
    assert np.all(err <= tol[:, None]), f"{err.max(axis=1)} > {tol}"
    ang = rng.uniform(-3, 3, size=q.shape[:-1] + (3,))
    assert same_rotation(QR.from_davenport(axes, order, ang).as_quat(), SR.from_davenport(axes, order, ang).as_quat(), 1e-13)


@given(quat_arrays(), quat_arrays(shapes=[(), (1,), (3,)]), st.integers(0, 2**31))
def test_compose_apply_inverse_pow(q1, q2, seed):
    rng = np.random.default_rng(seed)
    a1, b1 = pair(q1)
    a2, b2 = pair(q2)
    try:
        expected = b1 * b2
    except ValueError:
        with pytest.raises(ValueError):
            a1 * a2
        return
    got = a1 * a2
    assert got.shape == expected.shape and got.single == expected.single
    assert same_rotation(got.as_quat(), expected.as_quat(), 1e-14)
    for vshape in [(3,), (1, 3), (3, 3), b1.shape + (3,)]:
        v = rng.normal(size=vshape)
        for inverse in (False, True):
            try:
                want = b1.apply(v, inverse=inverse)
            except ValueError:
                with pytest.raises(ValueError):
                    a1.apply(v, inverse=inverse)
                continue
            np.testing.assert_allclose(a1.apply(v, inverse=inverse), want, atol=1e-13)
    assert same_rotation(a1.inv().as_quat(), b1.inv().as_quat(), 1e-15)
    for n in [0, 1, -1, 2, 0.5, -2.7, np.array([3.0])]:
        assert same_rotation((a1**n).as_quat(), (b1**n).as_quat(), 1e-12)
    np.testing.assert_array_equal(a1.approx_equal(a1 * QR.from_rotvec([1e-9, 0, 0])), b1.approx_equal(b1 * SR.from_rotvec([1e-9, 0, 0])))


@given(quat_arrays(shapes=[(1,), (5,), (40,), (3, 4)]), st.booleans(), st.integers(0, 2**31))
def test_mean(q, weighted, seed):
    rng = np.random.default_rng(seed)
    a, b = pair(q)
    w = rng.uniform(0.1, 2.0, size=a.shape) if weighted else None
    ma, mb = a.mean(weights=w), b.mean(weights=w)
    assert ma.single and mb.single
    # the mean is the dominant eigenvector; when the top two eigenvalues nearly tie it is ill-conditioned,
    # so compare the attained objective Σ wᵢ (q·qᵢ)² as well as the rotation
    qq = q.reshape(-1, 4) / np.linalg.norm(q.reshape(-1, 4), axis=1, keepdims=True)
    ww = np.ones(len(qq)) if w is None else w.reshape(-1)
    f = lambda m: np.sum(ww * (qq @ m.as_quat()) ** 2)
    assert f(ma) >= f(mb) - 1e-12
    if len(q.shape) == 3:
        assert same_rotation(a.mean(weights=w, axis=1).as_quat(), b.mean(weights=w, axis=1).as_quat(), 1e-8)


@given(st.integers(1, 8), st.sampled_from(["none", "finite", "inf"]), st.booleans(), st.integers(0, 2**31))
def test_align_vectors(n, wkind, sens, seed):
    rng = np.random.default_rng(seed)
    c = SR.random(rng=rng)
    b = rng.normal(size=(n, 3))
    a = c.apply(b) + 0.01 * rng.normal(size=(n, 3))
    w = None if wkind == "none" else rng.uniform(0.5, 2, size=n)
    if wkind == "inf":
        w[0] = np.inf
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            want = SR.align_vectors(a, b, weights=w, return_sensitivity=sens)
    except ValueError:
        with pytest.raises(ValueError):
            QR.align_vectors(a, b, weights=w, return_sensitivity=sens)
        return
    got = QR.align_vectors(a, b, weights=w, return_sensitivity=sens)
    # n = 2 without an infinite weight is exactly determined up to noise; rank-deficient sets are checked below
    assert got[0].approx_equal(QR.from_quat(want[0].as_quat()), atol=1e-9)
    assert abs(got[1] - want[1]) < 1e-9
    if sens:
        np.testing.assert_allclose(got[2], want[2], rtol=1e-9, atol=1e-12)


def test_align_vectors_special_cases():
    r, rssd = QR.align_vectors([1, 0, 0], [0, 1, 0])
    s, srssd = SR.align_vectors([1, 0, 0], [0, 1, 0])
    assert same_rotation(r.as_quat(), s.as_quat(), 1e-15) and abs(rssd - srssd) < 1e-15
    # opposite primary vectors: a half turn
    r, _ = QR.align_vectors([[1, 0, 0], [0, 1, 0]], [[-1, 0, 0], [0, 1, 0]], weights=[np.inf, 1])
    assert abs(r.magnitude() - np.pi) < 1e-12
    np.testing.assert_allclose(r.apply([-1, 0, 0]), [1, 0, 0], atol=1e-12)
    with pytest.raises(ValueError):
        QR.align_vectors([[1, 0, 0], [0, 1, 0]], [[1, 0, 0], [0, 1, 0]], weights=[np.inf, np.inf])
    with pytest.raises(ValueError):
        QR.align_vectors([[1, 0, 0]], [[1, 0, 0], [0, 1, 0]])
    with pytest.raises(ValueError):
        QR.align_vectors([[1, 0, 0], [0, 1, 0]], [[1, 0, 0], [0, 1, 0]], weights=[-1, 1])


@given(st.sampled_from(["C1", "C4", "D1", "D3", "D6", "T", "O", "I"]), st.sampled_from("XYZxyz"))
def test_groups_equal_scipy_as_sets(group, axis):
    a, b = QR.create_group(group, axis), SR.create_group(group, axis)
    assert len(a) == len(b)
    d = np.abs(np.abs(a.as_quat() @ b.as_quat().T) - 1) < 1e-9
    assert d.any(axis=1).all() and d.any(axis=0).all()


@given(quat_arrays(shapes=[(), (6,)]), st.sampled_from(["T", "O", "I"]))
def test_reduce(q, group):
    a, b = pair(q)
    g, sg = QR.create_group(group), SR.create_group(group)
    for kw in [dict(left=g), dict(right=g), dict(left=g, right=g)]:
        skw = {k: sg for k in kw}
        ra, rb = a.reduce(**kw), b.reduce(**skw)
        np.testing.assert_allclose(np.atleast_1d(ra.magnitude()), np.atleast_1d(rb.magnitude()), atol=1e-12)
        red, li, ri = a.reduce(**kw, return_indices=True)
        if "left" in kw:
            assert li is not None
        # the reduced rotation is l ⊗ p ⊗ r with the returned indices
        lq = g[li] if li is not None else QR.identity()
        rq = g[ri] if ri is not None else QR.identity()
        assert np.all((lq * a * rq).approx_equal(red, atol=1e-12))


def test_slerp_and_spline():
    rng = np.random.default_rng(3)
    times = np.cumsum(rng.uniform(0.2, 1.5, size=8))
    keys = SR.random(8, rng=rng)
    ours = QR.from_quat(keys.as_quat())
    tt = np.linspace(times[0], times[-1], 101)
    assert same_rotation(qd.Slerp(times, ours)(tt).as_quat(), SS(times, keys)(tt).as_quat(), 1e-13)
    assert qd.Slerp(times, ours)(times[3]).single
    with pytest.raises(ValueError):
        qd.Slerp(times, ours)(times[-1] + 1)
    # scipy stops its fixed-point iteration at 10 steps or 1e-9; run it to convergence for a 1e-12 comparison
    sp = qd.RotationSpline(times, ours)
    SRS.MAX_ITER, SRS.TOL = 200, 1e-15
    try:
        ss = SRS(times, keys)
    finally:
        SRS.MAX_ITER, SRS.TOL = 10, 1e-9
    assert same_rotation(sp(tt).as_quat(), ss(tt).as_quat(), 1e-12)
    np.testing.assert_allclose(sp(tt, 1), ss(tt, 1), atol=1e-10)
    np.testing.assert_allclose(sp(tt, 2), ss(tt, 2), atol=1e-9)
    np.testing.assert_allclose(sp(times[2], 1), ss(times[2], 1), atol=1e-10)
    # keys are interpolated exactly
    assert same_rotation(sp(times).as_quat(), keys.as_quat(), 1e-12)


def test_container_protocol_and_pickle():
    q = np.random.default_rng(5).normal(size=(5, 4))
    a, b = pair(q)
    for idx in [0, -1, slice(1, 3), [0, 2], np.array([True, False, True, False, True]), None, np.array([4, 0])]:
        assert a[idx].shape == b[idx].shape and a[idx].single == b[idx].single
        assert same_rotation(a[idx].as_quat(), b[idx].as_quat(), 1e-15)
    assert len(a) == len(b) == 5
    assert [r.single for r in a] == [True] * 5
    with pytest.raises(TypeError):
        len(a[0])
    with pytest.raises(TypeError):
        a[0][0]
    with pytest.raises(TypeError):
        list(a[0])
    c = QR.from_quat(q)
    c[1:3] = a[0:2]
    assert same_rotation(c[1:3].as_quat(), a[0:2].as_quat())
    for r in [a, a[0], a[:0], QR.from_quat(np.ones((2, 3, 4)))]:
        r2 = pickle.loads(pickle.dumps(r))
        assert r2.shape == r.shape and r2.single == r.single
        np.testing.assert_array_equal(r2.as_quat(), r.as_quat())
    assert repr(a[0]) == repr(b[0]) and repr(a[:2]) == repr(b[:2])
    assert same_rotation(QR.concatenate([a[0], a[1:3]]).as_quat(), SR.concatenate([b[0], b[1:3]]).as_quat())
    assert QR.identity().single and QR.identity(3).shape == (3,) and QR.identity(shape=(2, 3)).shape == (2, 3)
    # same generator state, same rotations (to the last bit of the normalization)
    np.testing.assert_allclose(QR.random(4, rng=np.random.default_rng(9)).as_quat(), SR.random(4, rng=np.random.default_rng(9)).as_quat(), atol=1e-15)
    np.testing.assert_allclose(QR.random(2, random_state=1).as_quat(), SR.random(2, random_state=1).as_quat(), atol=1e-15)
    assert QR.random(shape=(2, 2)).shape == (2, 2)
    # scipy interop
    assert same_rotation(QR.from_scipy(b).as_quat(), b.as_quat()) and same_rotation(a.to_scipy().as_quat(), b.as_quat())
    assert bool(a[:0]) is True


@pytest.mark.parametrize(
    "call",
    [
        lambda R: R.from_quat([1, 2, 3]),
        lambda R: R.from_quat([0, 0, 0, 0]),
        lambda R: R.from_quat([np.nan, 0, 0, 1]),
        lambda R: R.from_matrix(np.eye(2)),
        lambda R: R.from_matrix(np.diag([1.0, 1.0, -1.0])),
        lambda R: R.from_rotvec([0, 0, 1, 1]),
        lambda R: R.from_mrp([0, 1]),
        lambda R: R.from_euler("xyzz", [1, 2, 3, 4]),
        lambda R: R.from_euler("xYz", [1, 2, 3]),
        lambda R: R.from_euler("xxz", [1, 2, 3]),
        lambda R: R.from_euler("xyz", [1, 2]),
        lambda R: R.from_davenport(np.eye(3), "q", [1, 2, 3]),
        lambda R: R.from_davenport([[1, 0, 0], [1, 1, 0], [0, 0, 1]], "e", [1, 2, 3]),
        lambda R: R.identity().as_euler("xy"),
        lambda R: R.identity().as_euler("abc"),
        lambda R: R.random(5) * R.random(3),
        lambda R: R.random(5).apply(np.ones((4, 3))),
        lambda R: R.random(5).apply([1, 0]),
        lambda R: R.random(3) ** np.array([2.0, 3.0]),
        lambda R: R.random(3)[:0].mean(),
        lambda R: R.random(3).mean(weights=[-1, 1, 1]),
        lambda R: R.identity(num=2, shape=(2,)),
    ],
)
def test_errors_are_the_same_type_as_scipy(call):
    with pytest.raises(Exception) as theirs:
        call(SR)
    with pytest.raises(theirs.type):
        call(QR)


def test_nonorthogonal_matrix_is_projected_like_scipy():
    m = np.array([[1, 0.1, 0], [0, 1, 0], [0, 0, 1.0]])
    assert same_rotation(QR.from_matrix(m).as_quat(), SR.from_matrix(m).as_quat(), 1e-14)
    with pytest.raises(ValueError, match="determinant"):
        QR.from_matrix(-np.eye(3))
    with pytest.raises(ValueError):
        QR.from_matrix([[np.nan, 0, 0], [0, 1, 0], [0, 0, 1]])


@pytest.mark.parametrize("sr", PAIRING_SHAPES + [(2, 1, 3)])
@pytest.mark.parametrize("sv", PAIRING_SHAPES + [(2, 1, 3)])
def test_apply_pairs_shapes_as_scipy(sr: tuple[int, ...], sv: tuple[int, ...]) -> None:
    rng = np.random.default_rng(len(sr) * 10 + len(sv))
    q = rng.normal(size=sr + (4,))
    check_apply_pairs_as_scipy(QR.from_quat(q), SR.from_quat(q), rng.normal(size=sv + (3,)), 1e-14)
