"""quatdyn.RigidTransform against scipy 1.17's (the oracle, same inputs) and quatdyn.DualQuaternion against products
built from numpy-quaternion's Hamilton product and 4×4 matrices; laws by hypothesis (seeded, bounded)."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import quaternion as npq  # numpy-quaternion, scalar first
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import RigidTransform as SR
from scipy.spatial.transform import Rotation as SRot

from strategies import PAIRING_SHAPES, check_apply_pairs_as_scipy

from quatdyn import DualQuaternion, InputError, RigidTransform, Rotation

RNG = np.random.default_rng(20261215)


def pair(n: int | tuple[int, ...]) -> tuple[RigidTransform, SR]:
    shape = (n,) if isinstance(n, int) else n
    q = RNG.normal(size=shape + (4,))
    t = RNG.normal(size=shape + (3,)) * 3
    ours = RigidTransform.from_components(t, Rotation.from_quat(q))
    theirs = SR.from_components(t, SRot.from_quat(q))
    return ours, theirs


def test_representations_agree_with_scipy() -> None:
    ours, theirs = pair(200)
    np.testing.assert_allclose(ours.as_matrix(), theirs.as_matrix(), atol=1e-15)
    np.testing.assert_allclose(ours.as_exp_coords(), theirs.as_exp_coords(), atol=1e-13)
    for sf in (False, True):
        np.testing.assert_allclose(ours.as_dual_quat(scalar_first=sf), theirs.as_dual_quat(scalar_first=sf),
                                   atol=1e-15)
        d = theirs.as_dual_quat(scalar_first=sf)
        np.testing.assert_allclose(RigidTransform.from_dual_quat(d, scalar_first=sf).as_matrix(),
                                   SR.from_dual_quat(d, scalar_first=sf).as_matrix(), atol=1e-15)
    x = RNG.normal(size=(200, 6))
    np.testing.assert_allclose(RigidTransform.from_exp_coords(x).as_matrix(), SR.from_exp_coords(x).as_matrix(),
                               atol=1e-14)
    t, r = ours.as_components()
    np.testing.assert_allclose(t, theirs.translation)
    np.testing.assert_allclose(r.as_matrix(), theirs.rotation.as_matrix(), atol=1e-15)


@pytest.mark.parametrize("sa, sb", [((), ()), ((5,), ()), ((), (5,)), ((5,), (5,)), ((2, 3), (3,)), ((1,), (4,)),
                                    ((2, 1), (1, 3))])
def test_compose_and_apply_broadcast_as_scipy(sa: tuple[int, ...], sb: tuple[int, ...]) -> None:
    a, a_s = pair(sa)
    b, b_s = pair(sb)
    np.testing.assert_allclose((a * b).as_matrix(), (a_s * b_s).as_matrix(), atol=1e-14)
    assert (a * b).shape == (a_s * b_s).shape
    v = RNG.normal(size=sb + (3,))
    for inverse in (False, True):
        np.testing.assert_allclose(a.apply(v, inverse=inverse), a_s.apply(v, inverse=inverse), atol=1e-13)


@pytest.mark.parametrize("sa", PAIRING_SHAPES)
@pytest.mark.parametrize("sv", PAIRING_SHAPES)
def test_apply_pairs_every_shape_as_scipy(sa: tuple[int, ...], sv: tuple[int, ...]) -> None:
    a, a_s = pair(sa)
    check_apply_pairs_as_scipy(a, a_s, RNG.normal(size=sv + (3,)), 1e-13)


def test_inverse_power_mean_indexing_and_pickling() -> None:
    a, a_s = pair(50)
    np.testing.assert_allclose(a.inv().as_matrix(), a_s.inv().as_matrix(), atol=1e-14)
    np.testing.assert_allclose((a * a.inv()).as_matrix(), np.tile(np.eye(4), (50, 1, 1)), atol=1e-14)
    # powers: Tⁿ = Exp(n Log T) (scipy's own fractional power takes another path, good to ~1e-8)
    for n in (0, 1, -1, 2, 0.5, -0.25):
        np.testing.assert_allclose((a**n).as_matrix(), SR.from_exp_coords(a_s.as_exp_coords() * n).as_matrix(),
                                   atol=1e-12)
    np.testing.assert_allclose(((a**0.5) * (a**0.5)).as_matrix(), a.as_matrix(), atol=1e-12)
    w = RNG.uniform(0, 1, 50)
    np.testing.assert_allclose(a.mean(weights=w).as_matrix(), a_s.mean(weights=w).as_matrix(), atol=1e-12)
    b, b_s = pair((4, 5))
    np.testing.assert_allclose(b.mean(axis=1).as_matrix(), b_s.mean(axis=1).as_matrix(), atol=1e-12)
    assert len(a) == 50 and a[3].single and a[3:7].shape == (4,)
    np.testing.assert_array_equal(a[[1, 2]].as_matrix(), a.as_matrix()[[1, 2]])
    c = RigidTransform.concatenate([a[0], a[1:3]])
    assert c.shape == (3,)
    back = pickle.loads(pickle.dumps(a))
    np.testing.assert_array_equal(back.as_matrix(), a.as_matrix())
    assert repr(a[0]).startswith("RigidTransform.from_matrix(array([[")
    np.testing.assert_array_equal(RigidTransform.from_scipy(a_s).as_matrix(), a_s.as_matrix())
    np.testing.assert_array_equal(a.to_scipy().as_matrix(), a.as_matrix())
    e = a.as_matrix().copy()
    b2 = RigidTransform(e)
    b2[0] = RigidTransform.identity()
    np.testing.assert_array_equal(b2[0].as_matrix(), np.eye(4))


def test_bad_input_is_a_clear_error() -> None:
    m = np.eye(4)
    m[3, 0] = 1e-9
    with pytest.raises(InputError, match="last row of transformation matrix"):
        RigidTransform.from_matrix(m)
    with pytest.raises(InputError, match=r"shape \(\.\.\., 4, 4\)"):
        RigidTransform.from_matrix(np.eye(3))
    with pytest.raises(InputError, match="exp_coords"):
        RigidTransform.from_exp_coords([1.0, 2.0])
    with pytest.raises(TypeError, match="Rotation"):
        RigidTransform.from_rotation(np.eye(3))
    with pytest.raises(TypeError, match="Single transform"):
        len(RigidTransform.identity())
    with pytest.raises(InputError, match="contains NaN"):
        RigidTransform.from_exp_coords([np.nan, 0, 0, 0, 0, 0])


def hamilton(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Scalar-first Hamilton products by numpy-quaternion (the independent oracle)."""
    return npq.as_float_array(npq.as_quat_array(a) * npq.as_quat_array(b))


def test_dual_quaternion_algebra_against_numpy_quaternion() -> None:
    a = RNG.normal(size=(100, 8))
    b = RNG.normal(size=(100, 8))
    p = (DualQuaternion(a) * DualQuaternion(b)).array
    real = hamilton(a[:, :4], b[:, :4])
    dual = hamilton(a[:, :4], b[:, 4:]) + hamilton(a[:, 4:], b[:, :4])
    np.testing.assert_allclose(p, np.concatenate([real, dual], axis=1), atol=1e-13)
    conj = np.array([1.0, -1, -1, -1] * 2)
    np.testing.assert_array_equal(DualQuaternion(a).conj().array, a * conj)
    np.testing.assert_array_equal(DualQuaternion(a).dual_conj().array, a * np.array([1.0] * 4 + [-1.0] * 4))
    np.testing.assert_array_equal(DualQuaternion(a).full_conj().array, a * conj * np.array([1.0] * 4 + [-1.0] * 4))
    one = (DualQuaternion(a) * DualQuaternion(a).inverse()).array
    np.testing.assert_allclose(one, np.tile([1.0, 0, 0, 0, 0, 0, 0, 0], (100, 1)), atol=1e-11)
    n = DualQuaternion(a).norm()
    np.testing.assert_allclose(n[:, 0], np.linalg.norm(a[:, :4], axis=1))
    np.testing.assert_allclose(n[:, 1], np.sum(a[:, :4] * a[:, 4:], axis=1) / n[:, 0])


def test_dual_quaternions_move_points_as_the_matrices() -> None:
    tf, _ = pair(100)
    d = DualQuaternion.from_rigid(tf)
    p = RNG.normal(size=(100, 3))
    hom = np.einsum("nij,nj->ni", tf.as_matrix(), np.concatenate([p, np.ones((100, 1))], axis=1))[:, :3]
    np.testing.assert_allclose(d.transform_point(p), hom, atol=1e-13)
    np.testing.assert_allclose(d.to_rigid().as_matrix(), tf.as_matrix(), atol=1e-14)
    # ScLERP: the ends, and halfway is the square root of the relative motion
    e, _ = pair(100)
    de = DualQuaternion.from_rigid(e)
    np.testing.assert_allclose(d.sclerp(de, 0.0).to_rigid().as_matrix(), tf.as_matrix(), atol=1e-12)
    np.testing.assert_allclose(d.sclerp(de, 1.0).to_rigid().as_matrix(), e.as_matrix(), atol=1e-10)
    half = tf * (tf.inv() * e) ** 0.5
    np.testing.assert_allclose(d.sclerp(de, 0.5).to_rigid().as_matrix(), half.as_matrix(), atol=1e-10)
    with pytest.raises(InputError):
        DualQuaternion([1.0, 2.0])


finite = st.floats(-5, 5, allow_nan=False)


@settings(max_examples=200, derandomize=True, deadline=None)
@given(st.lists(finite, min_size=7, max_size=7))
def test_round_trips(x: list[float]) -> None:
    q = np.array(x[:4]) + np.array([0.0, 0.0, 0.0, 0.1])  # away from zero
    t = np.array(x[4:])
    tf = RigidTransform.from_components(t, Rotation.from_quat(q))
    m = tf.as_matrix()
    np.testing.assert_allclose(RigidTransform.from_dual_quat(tf.as_dual_quat()).as_matrix(), m, atol=1e-12)
    np.testing.assert_allclose(RigidTransform.from_exp_coords(tf.as_exp_coords()).as_matrix(), m, atol=1e-10)
    np.testing.assert_allclose(RigidTransform.from_matrix(m).as_matrix(), m, atol=1e-14)
