"""Layouts (strides, order, misalignment, dtype), thread-count independence, and that bad input is a Python
exception naming the problem (never a Rust panic)."""

import pickle
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import quatdyn as qd
from quatdyn import Rotation


def misaligned(a):
    """A copy of `a` whose data pointer is offset by one byte (as unpickled buffers can be)."""
    raw = np.zeros(a.nbytes + 1, dtype=np.uint8)
    m = raw[1:].view(a.dtype).reshape(a.shape)
    m[...] = a
    assert not m.flags.aligned
    return m


@pytest.fixture
def quats():
    return np.random.default_rng(1).normal(size=(50, 4))


def test_every_layout_gives_the_same_answer(quats):
    want = Rotation.from_quat(quats).as_matrix()
    big = np.zeros((100, 8))
    big[::2, 1:8:2] = quats
    layouts = {
        "fortran": np.asfortranarray(quats),
        "strided view": big[::2, 1:8:2],
        "misaligned": misaligned(quats),
        "float32": quats.astype(np.float32),
        "list": quats.tolist(),
        "reversed": quats[::-1][::-1],
    }
    for name, q in layouts.items():
        got = Rotation.from_quat(q).as_matrix()
        tol = 1e-6 if name == "float32" else 0.0
        np.testing.assert_allclose(got, want, atol=tol, err_msg=name)
    v = np.random.default_rng(2).normal(size=(50, 3))
    r = Rotation.from_quat(quats)
    for vv in [np.asfortranarray(v), misaligned(v), v.astype(np.float32), v[:, [0, 1, 2]]]:
        np.testing.assert_allclose(r.apply(vv), r.apply(v), atol=1e-6)
    m = misaligned(Rotation.from_quat(quats).as_matrix())
    np.testing.assert_allclose(Rotation.from_matrix(m).as_matrix(), want, atol=1e-15)
    np.testing.assert_allclose(Rotation.from_euler("ZYX", misaligned(np.ones((3, 3)))).as_quat(),
                               Rotation.from_euler("ZYX", np.ones((3, 3))).as_quat())
    assert Rotation.from_quat(np.array([[0, 0, 0, 1]], dtype=np.int64)).single is False


def test_int_and_bool_inputs_convert():
    assert Rotation.from_quat([0, 0, 0, 1]).single
    np.testing.assert_allclose(Rotation.from_rotvec(np.array([0, 0, 1])).as_rotvec(), [0, 0, 1])


def test_contiguous_float64_input_is_not_copied(quats):
    q = np.ascontiguousarray(quats / np.linalg.norm(quats, axis=1, keepdims=True))
    assert Rotation(q, normalize=False, copy=False)._quat is q


def test_large_batches_use_threads_with_identical_results():
    n = qd._quatdyn.PARALLEL_MIN_ITEMS + 12345
    rng = np.random.default_rng(3)
    q = rng.normal(size=(n, 4))
    r = Rotation.from_quat(q)
    m = r.as_matrix()
    # the same items computed one small batch at a time (sequential path)
    chunks = np.concatenate([Rotation.from_quat(q[i : i + 5000]).as_matrix() for i in range(0, n, 5000)])
    np.testing.assert_array_equal(m, chunks)
    e = r.as_euler("zyx")
    np.testing.assert_array_equal(e, np.concatenate([r[i : i + 5000].as_euler("zyx") for i in range(0, n, 5000)]))
    assert qd._quatdyn.num_threads() >= 1


def _python_progress_during(call) -> tuple[float, float]:
    """Run `call` on this thread while another Python thread counts loop iterations; return (share of the call's
    duration during which the other thread advanced, the call's duration in s). The share is measured in 20
    slices of the call: a slice counts when the counter moved inside it."""
    count = [0]
    stop = threading.Event()
    marks: list[tuple[float, int]] = []

    def spin() -> None:
        while not stop.is_set():
            count[0] += 1

    def sample() -> None:
        # a third thread records (time, counter) every 1 ms; it needs the GIL too, so under a held GIL it stalls
        while not stop.is_set():
            marks.append((time.perf_counter(), count[0]))
            time.sleep(0.001)

    threads = [threading.Thread(target=spin), threading.Thread(target=sample)]
    for t in threads:
        t.start()
    time.sleep(0.05)
    t0 = time.perf_counter()
    call()
    t1 = time.perf_counter()
    stop.set()
    for t in threads:
        t.join()
    edges = np.linspace(t0, t1, 21)
    ts = np.array([m[0] for m in marks])
    cs = np.array([m[1] for m in marks])
    moved = 0
    for a, b in zip(edges[:-1], edges[1:]):
        inside = cs[(ts >= a) & (ts < b)]
        moved += int(inside.size >= 2 and inside[-1] > inside[0])
    return moved / 20, t1 - t0


def test_gil_is_released_during_batch_work():
    # control: a call that holds the GIL throughout (CPython's list sort runs in C without releasing it) stops
    # the other thread for its whole length, so the probe can tell held from released
    data = np.random.default_rng(4).random(1_500_000).tolist()
    held, t_held = _python_progress_during(lambda: sorted(data))
    q = np.random.default_rng(4).normal(size=(2_000_000, 4))
    r = Rotation.from_quat(q)
    released, t_rust = _python_progress_during(lambda: [r.as_matrix() for _ in range(3)])
    print(f"other thread advanced in {released:.0%} of a {t_rust * 1e3:.0f} ms batch call, "
          f"{held:.0%} of a {t_held * 1e3:.0f} ms GIL-holding call")
    assert t_held > 0.1 and t_rust > 0.1, (t_held, t_rust)  # slices long against the 1 ms sampling
    assert held <= 0.15, f"control: the GIL-holding call let the thread advance in {held:.0%} of its slices"
    assert released >= 0.75, f"the thread advanced in only {released:.0%} of the call's slices: GIL held?"


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: Rotation.from_quat(np.zeros((3, 4))), "zero norm"),
        (lambda: Rotation.from_quat([[0, 0, 0, 1], [np.inf, 0, 0, 1]]), "quat"),
        (lambda: Rotation.from_quat(np.ones((2, 3))), "shape"),
        (lambda: Rotation.from_matrix(np.diag([1.0, -1.0, 1.0])), "determinant"),
        (lambda: Rotation.from_matrix(np.ones((4, 3, 2))), "shape"),
        (lambda: Rotation.from_rotvec([np.nan, 0, 0]), "rot_vec"),
        (lambda: Rotation.from_euler("xyq", [1, 2, 3]), "seq"),
        (lambda: Rotation.from_euler("xyz", [np.nan, 0, 0]), "angles"),
        (lambda: Rotation.from_quat(np.array(["a", "b", "c", "d"])), "convert string to float"),
        (lambda: Rotation.identity(3).as_davenport(np.eye(3)[[0, 0, 1]], "e"), "orthogonal"),
    ],
)
def test_bad_input_raises_a_clear_exception(call, match):
    with pytest.raises((ValueError, TypeError), match=match):
        call()


@pytest.mark.filterwarnings("ignore::RuntimeWarning", "ignore::UserWarning")
def test_no_panic_reaches_python():
    """Fuzz the kernels with garbage through the public API: exceptions must be ordinary ones."""
    rng = np.random.default_rng(5)
    bad = [np.nan, np.inf, -np.inf, 0.0, 1e308, -1e-308]
    for _ in range(200):
        q = rng.normal(size=(4, 4))
        q[rng.integers(0, 4), rng.integers(0, 4)] = bad[rng.integers(0, len(bad))]
        for f in [
            lambda: Rotation.from_quat(q).as_euler("xyz"),
            lambda: Rotation.from_matrix(q[:3, :3]),
            lambda: Rotation.from_rotvec(q[:, :3]).as_matrix(),
            lambda: Rotation.from_mrp(q[:, :3]).mean(),
            lambda: Rotation.align_vectors(q[:, :3], q[:, 1:]),
            lambda: qd.Quaternion(q).log(),
            lambda: qd.Quaternion(q).sqrt(),
        ]:
            try:
                f()
            except (ValueError, ZeroDivisionError, TypeError, np.linalg.LinAlgError):
                pass


def test_unpickled_arrays_on_another_process_work():
    """Arrays that crossed a process boundary (as on Dask workers) are accepted whatever their alignment."""
    r = Rotation.random(1000, rng=7)
    code = (
        "import pickle, sys, numpy as np; import quatdyn; "
        "r, v = pickle.loads(sys.stdin.buffer.read()); "
        "sys.stdout.buffer.write(pickle.dumps(r.apply(v)))"
    )
    v = np.random.default_rng(8).normal(size=(1000, 3))
    out = subprocess.run([sys.executable, "-c", code], input=pickle.dumps((r, v), protocol=5),
                         capture_output=True, check=True)
    np.testing.assert_allclose(pickle.loads(out.stdout), r.apply(v), atol=0)


def test_stubs_match_the_native_module_and_the_package_type_checks():
    res = subprocess.run([sys.executable, "-m", "mypy.stubtest", "quatdyn._quatdyn"], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    res = subprocess.run([sys.executable, "-m", "mypy", "-p", "quatdyn"], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
