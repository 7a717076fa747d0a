"""The vectorized Rotation kernels (crates/quatdyn-py/src/simd.rs): the vector loop, its scalar tail, the
broadcast loops and the parallel chunks give the same bits for the same item; items the vector loop flags take
the scalar path; as_euler's branch-free atan2 stays within a few ulp of scipy's angles."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation as SciPyRotation

import quatdyn as qd
from quatdyn import Rotation
from quatdyn.errors import InputError

SEQS = [a + b + c for a in "xyz" for b in "xyz" for c in "xyz" if a != b and b != c]
SEQS += [s.upper() for s in SEQS]


def _quats(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).normal(size=(n, 4))


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5, 7, 8, 9, 4097])
def test_each_item_gets_the_bits_it_gets_alone(n):
    q = _quats(n, n)
    v = np.random.default_rng(n + 1).normal(size=(n, 3))
    r = Rotation.from_quat(q)
    p = Rotation.from_quat(_quats(n, n + 2))
    one = [Rotation.from_quat(x) for x in q]
    np.testing.assert_array_equal(r.as_quat(), [x.as_quat() for x in one])
    np.testing.assert_array_equal(r.as_matrix(), [x.as_matrix() for x in one])
    for inverse in (False, True):
        np.testing.assert_array_equal(r.apply(v, inverse=inverse), [x.apply(w, inverse=inverse) for x, w in zip(one, v)])
    np.testing.assert_array_equal((p * r).as_quat(), [(p[i] * one[i]).as_quat() for i in range(n)])
    # one side a single rotation: its own loop in the kernel
    np.testing.assert_array_equal((p[0] * r).as_quat(), [(p[0] * x).as_quat() for x in one])
    np.testing.assert_array_equal((r * p[0]).as_quat(), [(x * p[0]).as_quat() for x in one])
    np.testing.assert_array_equal(r[0].apply(v), [r[0].apply(w) for w in v])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for seq in ("ZYX", "xyx", "zxz", "YXY"):
            np.testing.assert_array_equal(r.as_euler(seq), [x.as_euler(seq) for x in one])


def test_parallel_chunks_agree_with_one_thread_bit_for_bit():
    n = qd._quatdyn.PARALLEL_MIN_ITEMS + 4099
    q = _quats(n, 11)
    r = Rotation.from_quat(q)
    p = Rotation.from_quat(_quats(n, 12))
    v = np.random.default_rng(13).normal(size=(n, 3))
    step = 3000  # below the parallel threshold: one thread per call
    parts = range(0, n, step)
    np.testing.assert_array_equal(r.as_quat(), np.concatenate([Rotation.from_quat(q[i : i + step]).as_quat() for i in parts]))
    np.testing.assert_array_equal((p * r).as_quat(), np.concatenate([(p[i : i + step] * r[i : i + step]).as_quat() for i in parts]))
    np.testing.assert_array_equal(r.apply(v), np.concatenate([r[i : i + step].apply(v[i : i + step]) for i in parts]))
    np.testing.assert_array_equal(r.as_euler("XYZ"), np.concatenate([r[i : i + step].as_euler("XYZ") for i in parts]))


def test_items_outside_the_fast_range_take_the_scalar_path():
    # tiny and huge components: their squares under- or overflow, so the vector loop flags the chunk and the
    # scalar path rescales first; oracle: divide by the largest component, then by the norm
    q = _quats(11, 5)
    q[3] *= 1e-200
    q[6] *= 1e200
    q[9] = [0.0, 5e-324, 0.0, 0.0]
    want = q / np.abs(q).max(axis=1, keepdims=True)
    want /= np.linalg.norm(want, axis=1, keepdims=True)
    np.testing.assert_allclose(Rotation.from_quat(q).as_quat(), want, rtol=0, atol=4e-16)


def test_compose_kernel_rescales_a_product_outside_the_range():
    a = _quats(6, 7)
    b = _quats(6, 8)
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    b /= np.linalg.norm(b, axis=1, keepdims=True)
    want = (SciPyRotation.from_quat(a) * SciPyRotation.from_quat(b)).as_quat()
    got = qd._quatdyn.compose(a * 1e-170, b)  # |a ⊗ b|² = 1e-340 underflows
    np.testing.assert_allclose(got * np.sign(got[:, 3:]), want * np.sign(want[:, 3:]), rtol=0, atol=1e-15)


@pytest.mark.parametrize("n", [5, 40000])
def test_a_bad_item_is_reported_by_its_index(n):
    q = _quats(n, 9)
    q[n - 2] = 0.0
    with pytest.raises(InputError, match=f"first at index {n - 2}"):
        Rotation.from_quat(q)
    q[n - 2] = np.nan
    with pytest.raises(InputError, match=f"index {n - 2}"):
        Rotation.from_quat(q)


@pytest.mark.parametrize("seq", SEQS)
def test_as_euler_within_a_few_ulp_of_scipy(seq):
    q = _quats(2001, 21)
    want = SciPyRotation.from_quat(q).as_euler(seq)
    got = Rotation.from_quat(q).as_euler(seq)
    # the middle angle's distance to its singular values (0 and π for proper sequences, ±π/2 otherwise): near
    # them the first and third angles are ill-conditioned in the quaternion, so compare them away from it
    proper = seq[0].lower() == seq[2].lower()
    mid = got[:, 1] if proper else got[:, 1] + np.pi / 2
    away = np.minimum(np.abs(mid), np.abs(mid - np.pi)) > 0.2
    # the first and third are sums of two atan2 values, up to 2π before they wrap into [-π, π]
    np.testing.assert_allclose(got[away], want[away], rtol=0, atol=8 * np.spacing(2 * np.pi))
    np.testing.assert_allclose(got[:, 1], want[:, 1], rtol=0, atol=8 * np.spacing(np.pi))
    # everywhere: the angles give the rotation back (scipy's from_euler as the oracle)
    back = SciPyRotation.from_euler(seq, got) * SciPyRotation.from_quat(q).inv()
    assert back.magnitude().max() < 2e-15


def test_gimbal_lock_counts_only_real_items():
    # five rotations, none at lock, in a kernel that pads its last block: no warning
    r = Rotation.from_euler("ZYX", [[0.1, 0.2, 0.3]] * 5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r.as_euler("ZYX")
    locked = Rotation.from_euler("ZYX", [[0.1, 0.2, 0.3]] * 4 + [[0.4, np.pi / 2, 0.0]])
    with pytest.warns(UserWarning, match="Gimbal lock"):
        e = locked.as_euler("ZYX")
    want = SciPyRotation.from_euler("ZYX", [[0.1, 0.2, 0.3]] * 4 + [[0.4, np.pi / 2, 0.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        np.testing.assert_allclose(e, want.as_euler("ZYX"), atol=1e-12)


def test_atan2_constants_are_the_fitting_scripts():
    # the committed polynomial and two-part constants equal what tools/fit_atan_poly.py computes (mpmath)
    import importlib.util
    import pathlib
    import re

    root = pathlib.Path(__file__).resolve().parents[2]
    spec = importlib.util.spec_from_file_location("fit_atan_poly", root / "tools" / "fit_atan_poly.py")
    fit = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fit)
    src = (root / "crates" / "quatdyn-rot" / "src" / "branchless.rs").read_text()

    def array(name: str) -> list[float]:
        body = re.search(rf"const {name}: [^=]*= \[(.*?)\];", src, re.S).group(1)
        env = {"FRAC_PI_2": np.pi / 2, "FRAC_PI_4": np.pi / 4, "PI": np.pi}
        return [float(eval(x, env)) for x in (t.strip() for t in re.split(r"[,\[\]]", body)) if x]

    assert array("ATAN_R") == fit.coefficients()
    consts = fit.constants()
    assert array("C_HI") == [x for _, hi, _ in consts for x in hi]
    assert array("C_LO") == [x for _, _, lo in consts for x in lo]


def test_near_unit_quaternions_normalize_to_within_an_ulp():
    # the Newton step that replaces 1/√n² near 1 (simd::inv_norm): oracle 50-digit arithmetic (mpmath)
    import mpmath as mp

    mp.mp.dps = 50
    rng = np.random.default_rng(31)
    q = rng.normal(size=(203, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[::3] *= 1 + rng.uniform(-1e-10, 1e-10, size=(68, 1))  # still within 2⁻³⁰ of unit
    got = Rotation.from_quat(q).as_quat()
    for g, x in zip(got, q):
        n = mp.sqrt(sum(mp.mpf(float(c)) ** 2 for c in x))
        want = np.array([float(mp.mpf(float(c)) / n) for c in x])
        assert np.all(np.abs(g - want) <= np.spacing(np.abs(want)))


_EVERY_KERNEL = """
import sys, warnings
import numpy as np
from quatdyn import Rotation, RigidTransform
rng = np.random.default_rng(41)
n = 4103
q = rng.normal(size=(n, 4))
q[7] *= 1e-200  # a chunk through the scalar path
r, p = Rotation.from_quat(q), Rotation.from_quat(rng.normal(size=(n, 4)))
v = rng.normal(size=(n, 3))
t = RigidTransform.from_components(rng.normal(size=(n, 3)), p)
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    parts = [r.as_quat(), (p * r).as_quat(), (p[0] * r).as_quat(), (r * p[3]).as_quat(), r.as_matrix(),
             r.apply(v), r.apply(v, inverse=True), r[0].apply(v), r.as_euler("ZYX"), r.as_euler("xzx"),
             t.apply(v), t.apply(v, inverse=True), Rotation.from_euler("XYZ", v).as_quat()]
np.save(sys.argv[1], np.concatenate([a.ravel() for a in parts]))
"""


def test_every_instruction_set_gives_the_same_bits(tmp_path):
    # QUATDYN_SIMD caps the instruction set (read once per process): AVX-512 where the CPU has it, AVX2, and the
    # plain build, each in a fresh interpreter, must agree bit for bit
    import os
    import subprocess
    import sys

    script = tmp_path / "kernels.py"
    script.write_text(_EVERY_KERNEL)
    out = {}
    for level in ("", "avx2", "none"):
        env = dict(os.environ, QUATDYN_SIMD=level)
        path = tmp_path / f"out-{level or 'cpu'}.npy"
        subprocess.run([sys.executable, str(script), str(path)], check=True, env=env, timeout=120)
        out[level] = np.load(path)
    assert out[""].tobytes() == out["avx2"].tobytes()
    assert out[""].tobytes() == out["none"].tobytes()


@pytest.mark.parametrize("n", [1, 3, 4, 9, 4097])
def test_from_matrix_vector_path_gives_the_scalar_paths_bits(n):
    # a batch of rotation matrices takes the SIMD loop; the same batch with one non-orthogonal matrix added is
    # recomputed by the scalar path (from_matrix_tol, renormalized, scipy's sign): every item must agree bit for
    # bit, and with scipy 1.17 to rounding
    m = SciPyRotation.from_quat(_quats(n, 40 + n)).as_matrix()
    # 180° turns and a near-identity: Day's pivots and the sign rule at their edges
    m[: min(n, 3)] = [np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]), np.eye(3)][: min(n, 3)]
    fast = Rotation.from_matrix(m).as_quat()
    slow = Rotation.from_matrix(np.concatenate([m, [np.diag([1.0, 1.0, 1.0 + 1e-6])]])).as_quat()[:n]
    np.testing.assert_array_equal(fast, slow)
    np.testing.assert_allclose(fast, SciPyRotation.from_matrix(m).as_quat(), rtol=0, atol=4e-16)
