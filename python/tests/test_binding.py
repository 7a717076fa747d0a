"""The binding's stateful objects (issue 16): parsed once in Rust, picklable so they travel to Dask workers, one
entry point per system with keyword options, frame-explicit names with deprecated aliases, and long runs that
stop on Ctrl-C or on an output cap instead of running on."""

from __future__ import annotations

import pickle
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import quatdyn
from quatdyn import _quatdyn as _k
from quatdyn import dynamics as dyn
from quatdyn import reentry as rt

FAST = '[output]\ninterval = "0.05 s"\n[integrator]\nrtol = 1e-6\natol = 1e-6\n'


def test_a_scenario_is_parsed_once_in_rust_and_pickles_as_its_text() -> None:
    sc = rt.Scenario(FAST)
    assert isinstance(sc._core, _k.ScenarioCore) and sc.text == FAST
    back = pickle.loads(pickle.dumps(sc))
    assert back == sc and back.resolved() == sc.resolved() and back.info() == sc.info()
    core = pickle.loads(pickle.dumps(sc._core))
    assert isinstance(core, _k.ScenarioCore) and core.text == FAST
    # the same object runs several cases without being parsed again; runs are deterministic
    a, b = rt.run(sc, case="empty"), rt.run(back, case="empty")
    assert np.array_equal(a.columns["altitude"], b.columns["altitude"]) and a.summary == b.summary


def test_a_bad_scenario_is_refused_when_built_not_when_run() -> None:
    with pytest.raises(quatdyn.ScenarioError) as e:
        _k.ScenarioCore('[entry]\naltitude = "-5 km"\n')
    assert e.value.key is not None and "altitude" in e.value.key


def test_results_pickle_whole() -> None:
    res = rt.run(FAST, case="warhead")
    back = pickle.loads(pickle.dumps(res))
    assert back.summary == res.summary and back.scenario == res.scenario
    assert all(np.array_equal(back.columns[k], v, equal_nan=True) for k, v in res.columns.items())
    att = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.2, 0.3], (0.0, 1.0))
    a2 = pickle.loads(pickle.dumps(att))
    assert np.array_equal(a2.q_nb, att.q_nb) and a2.n_steps == att.n_steps


def test_mass_properties_are_held_in_rust_and_pickle_bit_exactly() -> None:
    # a cut-out result (the case most likely to sit on a validation edge) survives the round trip unchanged
    body = dyn.MassProperties.solid_cylinder(10.0, 0.3, 1.2) - dyn.MassProperties.solid_cylinder(2.0, 0.15, 0.5)
    placed = body.placed(quatdyn.Rotation.from_rotvec([0.1, 0.2, 0.3]).as_quat(scalar_first=True), [0.4, 0.0, -0.1], frame="vehicle")
    for m in (body, placed):
        back = pickle.loads(pickle.dumps(m))
        assert back == m and back.frame == m.frame
        assert np.array_equal(back.inertia_cg_b, m.inertia_cg_b) and np.array_equal(back.cg_b, m.cg_b)
    assert isinstance(pickle.loads(pickle.dumps(body._core)), _k.MassPropertiesCore)


def test_propagation_options_are_validated_once_and_pickle() -> None:
    o = dyn.PropagationOptions(method="rk4", dt=0.01, stabilization=2.0, t_eval=np.linspace(0, 1, 11))
    back = pickle.loads(pickle.dumps(o))
    assert (back.method, back.dt, back.stabilization, back.max_steps) == ("rk4", 0.01, 2.0, 50_000_000)
    assert "rk4" in repr(o)
    j, q0, w0 = [1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.2, 0.3]
    a = dyn.simulate_attitude(j, q0, w0, (0.0, 1.0), options=o)
    b = dyn.simulate_attitude(j, q0, w0, (0.0, 1.0), method="rk4", dt=0.01, stabilization=2.0,
                              t_eval=np.linspace(0, 1, 11))
    assert np.array_equal(a.q_nb, b.q_nb) and len(a.t) == 11
    for kw, msg in [({"method": "rk4"}, "fixed-step: give `dt`"), ({"rtol": 1e-20}, "below what f64"),
                    ({"max_steps": 0}, "max_steps"), ({"atol": -1.0}, "atol"), ({"method": "euler"}, "unknown method"),
                    ({"stabilization": -1.0}, "stabilization"), ({"max_output": True}, "max_output")]:
        with pytest.raises(quatdyn.InputError, match=msg):
            dyn.PropagationOptions(**kw)
    with pytest.raises(quatdyn.InputError, match="options"):
        dyn.simulate_attitude(j, q0, w0, (0.0, 1.0), options={"method": "rk4"})


def test_frame_free_names_still_work_and_warn() -> None:
    j, w0 = [1.0, 2.0, 3.0], [0.1, 0.2, 0.3]
    new = dyn.simulate_attitude(j, q0_nb=[1, 0, 0, 0], omega0_b=w0, t_span=(0.0, 1.0))
    with pytest.warns(DeprecationWarning, match="q0_nb"):
        old = dyn.simulate_attitude(j, q0=[1, 0, 0, 0], omega0=w0, t_span=(0.0, 1.0))
    with pytest.warns(DeprecationWarning, match="q_nb"):
        assert np.array_equal(old.q, new.q_nb)
    with pytest.raises(TypeError, match="both"):
        dyn.simulate_attitude(j, q0=[1, 0, 0, 0], q0_nb=[1, 0, 0, 0], omega0_b=w0, t_span=(0.0, 1.0))
    six = dyn.simulate(1.0, np.eye(3), [0, 0, 0], [1, 0, 0], [1, 0, 0, 0], [0, 0, 0.1], (0.0, 1.0))
    with pytest.warns(DeprecationWarning, match="q_ib"):
        assert np.array_equal(six.q, six.q_ib)


def test_one_entry_point_per_system() -> None:
    # the DCM and Euler-angle systems through their own kernels agree with the quaternion one on a short run
    j = np.diag([3.0, 3.0, 1.2])
    w0 = np.array([0.02, 0.5, 0.15])
    o = dyn.PropagationOptions(method="dop853", rtol=1e-12, atol=1e-14)
    _, yq, *_ = _k.propagate_attitude(j, np.r_[1.0, 0, 0, 0, w0], (0.0, 2.0), o)
    _, yd, *_ = _k.propagate_dcm(j, np.r_[np.eye(3).ravel(), w0], (0.0, 2.0), o)
    _, ye, *_ = _k.propagate_euler_angles(j, np.r_[0.0, 0.0, 0.0, w0], (0.0, 2.0), o)
    r_q = quatdyn.Rotation.from_quat(yq[-1, :4], scalar_first=True)
    r_d = quatdyn.Rotation.from_matrix(yd[-1, :9].reshape(3, 3))
    r_e = quatdyn.Rotation.from_euler("ZYX", ye[-1, :3])
    assert (r_q.inv() * r_d).magnitude() < 1e-10 and (r_q.inv() * r_e).magnitude() < 1e-10
    with pytest.raises(quatdyn.InputError, match="quaternion of norm 0"):
        _k.propagate_attitude(j, np.r_[0.0, 0, 0, 0, w0], (0.0, 1.0), o)
    with pytest.raises(quatdyn.InputError, match="quaternion of norm 0"):
        _k.propagate_sixdof(1.0, j, np.zeros(13), (0.0, 1.0), o)


def test_a_run_that_would_store_too_much_stops_with_an_integration_error() -> None:
    # (5) rtol at its floor over a long span asked for gigabytes; the output cap stops it with a clear error
    with pytest.raises(quatdyn.IntegrationError, match="output samples"):
        dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.2, 3.0], (0.0, 1e4), rtol=1e-13, atol=1e-16,
                              max_output=10_000)


def test_ctrl_c_stops_a_long_propagation() -> None:
    # (5) a long run without Python callbacks releases the GIL; the solver asks for Ctrl-C every few thousand steps
    code = textwrap.dedent("""
        import sys, time
        from quatdyn import dynamics as dyn
        print("ready", flush=True)
        t0 = time.monotonic()
        try:
            dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.2, 3.0], (0.0, 1e9), method="rk4",
                                  dt=1e-3, t_eval=[0.0, 1e9], max_steps=10**13)
        except KeyboardInterrupt:
            print(f"interrupted {time.monotonic() - t0:.2f}", flush=True)
            sys.exit(130)
    """)
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    assert proc.stdout is not None and proc.stdout.readline().strip() == "ready"
    time.sleep(1.0)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=30)
    assert proc.returncode == 130 and out.startswith("interrupted"), out
    assert time.monotonic() - sent < 5.0
