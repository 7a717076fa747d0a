"""quatdyn.Quaternion against numpy-quaternion (the oracle for the algebra) and the seeds' identities."""

import math

import numpy as np
import pytest
import quaternion as npq  # numpy-quaternion, scalar first like ours
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from quatdyn import Quaternion, Rotation

finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
arrays = st.sampled_from([(), (3,), (2, 5)]).flatmap(lambda s: hnp.arrays(np.float64, s + (4,), elements=finite))


def oracle(a):
    return npq.as_quat_array(np.asarray(a))


def back(q):
    return npq.as_float_array(q)


@given(arrays, arrays)
def test_product_sum_conj_norm_match_numpy_quaternion(a, b):
    try:
        np.broadcast_shapes(a.shape[:-1], b.shape[:-1])
    except ValueError:
        with pytest.raises(ValueError):
            Quaternion(a) * Quaternion(b)
        return
    qa, qb = Quaternion(a), Quaternion(b)
    np.testing.assert_allclose(np.asarray(qa * qb), back(oracle(a) * oracle(b)), rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(np.asarray(qa + qb), back(oracle(a) + oracle(b)), atol=1e-13)
    np.testing.assert_allclose(np.asarray(qa - qb), back(oracle(a) - oracle(b)), atol=1e-13)
    np.testing.assert_allclose(np.asarray(qa.conj()), back(oracle(a).conj()))
    # the norm against math.hypot (correctly scaled); numpy-quaternion's abs underflows to 0 below ~1e-154
    np.testing.assert_allclose(qa.norm(), np.apply_along_axis(lambda v: math.hypot(*v), -1, a), rtol=1e-14)
    np.testing.assert_allclose(qa.norm2(), np.abs(oracle(a)) ** 2, rtol=1e-13)
    np.testing.assert_allclose(np.asarray(qa * 2.5), back(oracle(a) * 2.5))
    np.testing.assert_allclose(np.asarray(2.5 * qa), back(2.5 * oracle(a)))
    if np.all(qb.norm2() > 1e-6):
        np.testing.assert_allclose(np.asarray(qa / qb), back(oracle(a) / oracle(b)), rtol=1e-11, atol=1e-11)
        np.testing.assert_allclose(np.asarray(qb.inverse()), back(np.reciprocal(oracle(b))), rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(np.asarray(qa.div_left(qb)), back(np.reciprocal(oracle(b)) * oracle(a)), rtol=1e-11, atol=1e-11)


@given(arrays)
def test_exp_log_sqrt_pow_match_numpy_quaternion(a):
    q = Quaternion(a)
    np.testing.assert_allclose(np.asarray(q.exp()), back(np.exp(oracle(a))), rtol=1e-12, atol=1e-12 * np.exp(10))
    if np.all(q.norm() > 1e-3):
        np.testing.assert_allclose(np.asarray(q.log().exp()), a, rtol=1e-12, atol=1e-12)
        # off the branch cut (negative reals, where numpy-quaternion picks +i and we follow v's direction)
        v = np.linalg.norm(a[..., 1:], axis=-1)
        off_cut = ~((a[..., 0] < 0) & (v < 1e-8 * np.linalg.norm(a, axis=-1)))
        np.testing.assert_allclose(np.asarray(q.log())[off_cut], back(np.log(oracle(a)))[off_cut], rtol=1e-12, atol=1e-12)
        s = q.sqrt()
        np.testing.assert_allclose(np.asarray(s * s), a, rtol=1e-12, atol=1e-11)
        np.testing.assert_allclose(np.asarray(q**2.0), np.asarray(q * q), rtol=1e-11, atol=1e-10)
        np.testing.assert_allclose(np.asarray(q ** -1), np.asarray(q.inverse()), rtol=1e-11, atol=1e-12)


def test_seed_example_and_laws():
    q, s = Quaternion(3, 1, -2, 1), Quaternion(2, -1, 2, 3)
    assert q * s == Quaternion(8, -9, -2, 11)
    assert (q * s).conj().allclose(s.conj() * q.conj())
    assert abs((q * s).norm2() - q.norm2() * s.norm2()) < 1e-12
    # pq − qp = 2 p×q for pure quaternions
    u, v = np.array([1.0, 2.0, -1.0]), np.array([0.5, -3.0, 2.0])
    c = Quaternion.pure(u) * Quaternion.pure(v) - Quaternion.pure(v) * Quaternion.pure(u)
    np.testing.assert_allclose(np.asarray(c), [0, *(2 * np.cross(u, v))])
    p = Quaternion(0.3, -0.2, 0.9, 0.1)
    lp = q.left_matrix() @ np.asarray(p)
    rp = p.right_matrix() @ np.asarray(q)
    np.testing.assert_allclose(lp, np.asarray(q * p))
    np.testing.assert_allclose(rp, np.asarray(q * p))


def test_rotation_operators_and_conversion():
    r = Quaternion(np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4))  # 90° about z
    np.testing.assert_allclose(r.rotate([1, 0, 0]), [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(r.rotate_frame([1, 0, 0]), [0, -1, 0], atol=1e-15)
    # non-unit q rotates like q/|q| (q v q⁻¹)
    np.testing.assert_allclose((r * 3.0).rotate([1, 0, 0]), [0, 1, 0], atol=1e-15)
    rng = np.random.default_rng(0)
    qs = Quaternion(rng.normal(size=(6, 4))).normalized()
    v = rng.normal(size=(6, 3))
    rot = qs.to_rotation()
    np.testing.assert_allclose(qs.rotate(v), rot.apply(v), atol=1e-14)
    np.testing.assert_allclose(qs.rotate_frame(v), rot.apply(v, inverse=True), atol=1e-14)
    np.testing.assert_allclose(np.asarray(Quaternion.from_rotation(rot)), np.asarray(qs), atol=1e-15)
    assert isinstance(rot, Rotation)


def test_construction_shapes_indexing():
    q = Quaternion(np.arange(4.0), 1.0, 2.0, 3.0)
    assert q.shape == (4,) and len(q) == 4
    np.testing.assert_array_equal(q.w, np.arange(4.0))
    np.testing.assert_array_equal(q.vector, np.tile([1.0, 2.0, 3.0], (4, 1)))
    assert q[1] == Quaternion(1, 1, 2, 3) and q[1:3].shape == (2,)
    assert np.asarray(q).shape == (4, 4)
    assert Quaternion(np.zeros((2, 3, 4))).shape == (2, 3)
    assert repr(Quaternion(1, 0, 0, 0)) == "Quaternion(1.0, 0.0, 0.0, 0.0)"
    with pytest.raises(ValueError):
        Quaternion(np.zeros(3))
    with pytest.raises(ValueError):
        Quaternion(1, 2)


def test_zero_quaternions_raise():
    z = Quaternion(0, 0, 0, 0)
    with pytest.raises(ZeroDivisionError):
        z.inverse()
    with pytest.raises(ValueError):
        z.normalized()
    with pytest.raises(ValueError, match="zero norm"):
        z.log()
    with pytest.raises(ValueError):
        z.rotate([1, 0, 0])
    with pytest.raises(ValueError):
        z.to_rotation()
    with pytest.raises(ZeroDivisionError):
        Quaternion(1, 0, 0, 0) / 0.0
    with pytest.raises(ValueError):
        Quaternion(np.nan, 0, 0, 0).normalized()


def test_pickle_and_array_protocol():
    import pickle

    q = Quaternion(np.random.default_rng(1).normal(size=(3, 2, 4)))
    q2 = pickle.loads(pickle.dumps(q))
    assert q2.shape == (3, 2) and np.all(q2 == q)
    a = np.asarray(q)
    assert a.shape == (3, 2, 4) and a.dtype == np.float64
    np.testing.assert_array_equal(np.array(q, copy=True), a)
    assert np.asarray(q, dtype=np.float32).dtype == np.float32
