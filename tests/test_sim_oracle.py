"""The kernel against python-control: time domain (forced_response) and frequency domain.

With ideal sensors and no saturation the loop is linear: the kernel must agree with
python-control's simulation of the same closed loop, assembled here independently with
``control.interconnect`` from the plant and the compiled controller.
"""

from __future__ import annotations

import control as ct
import numpy as np
import pytest

from fgs_verify.control import build_controller
from fgs_verify.optics.los import build_los_model
from fgs_verify.plant.fsm import build_fsm
from fgs_verify.sim.loop import run_loop
from fgs_verify.spec import load_model

DT = 1e-3


@pytest.fixture(scope="module")
def setup():
    spec = load_model("superbit").spec
    jac = np.diag(build_los_model(spec.los).jacobian_arcsec_per_rad())
    jt = (float(jac[0]), float(jac[1]))
    fsm = build_fsm(spec.fsm, jt)
    return spec, jt, fsm


def closed_loop(fsm, ctrl) -> ct.StateSpace:
    """d (2) -> c (2) closed loop built by python-control from its parts."""
    plant = ct.c2d(ct.ss(fsm.a, np.hstack([fsm.b, np.zeros((4, 2))]),
                         np.vstack([fsm.c, np.eye(4)]),
                         np.vstack([np.hstack([np.zeros((2, 2)), np.eye(2)]), np.zeros((4, 4))])),
                   DT, method="zoh")
    # c2d of d -> c feedthrough keeps D; the d columns of B become 0 (d enters only in C x + d)
    plant = ct.ss(plant.A, plant.B, plant.C, plant.D, DT, inputs=["u0", "u1", "d0", "d1"],
                  outputs=["c0", "c1", "x0", "x1", "x2", "x3"], name="plant")
    n = ctrl.n_states
    a = ctrl.ac if n else np.zeros((1, 1))
    b = ctrl.bc if n else np.zeros((1, 6))
    c = ctrl.cc if n else np.zeros((2, 1))
    con = ct.ss(a, b, c, ctrl.dc, DT, inputs=["c0", "c1", "x0", "x1", "x2", "x3"],
                outputs=["u0", "u1"], name="ctrl")
    return ct.interconnect([plant, con], inplist=["d0", "d1"], outlist=["c0", "c1"])


def sines(n: int, amps=(0.2, 0.4), freqs=(0.4108, 0.31, 1.7)) -> np.ndarray:
    t = np.arange(n) * DT
    d = np.zeros((n, 2))
    for i, f in enumerate(freqs):
        d[:, 0] += amps[0] / (i + 1) * np.sin(2 * np.pi * f * t + 0.3 * i)
        d[:, 1] += amps[1] / (i + 1) * np.cos(2 * np.pi * f * t + 0.7 * i)
    return d


@pytest.mark.parametrize("name", ["p", "pid", "lqr"])
def test_kernel_equals_forced_response(setup, name):
    spec, jt, fsm = setup
    ctrl = build_controller(name, spec.control, fsm, jt)
    n = 4000
    d = sines(n)
    out = run_loop(fsm.discretize(DT), ctrl, d, sensors="ideal", ticks_per_control=1)
    assert out.saturated_updates == 0
    ref = ct.forced_response(closed_loop(fsm, ctrl), np.arange(n) * DT, d.T).outputs.T
    scale = np.max(np.abs(ref), axis=0)
    np.testing.assert_allclose(out.residual_arcsec / scale, ref / scale, rtol=0, atol=1e-9)


@pytest.mark.parametrize("name", ["p", "pid", "lqr"])
def test_sinusoid_residual_matches_sensitivity(setup, name):
    """Residual amplitude = |S(e^{jωT})| × input amplitude, within 1 %."""
    spec, jt, fsm = setup
    ctrl = build_controller(name, spec.control, fsm, jt)
    sys_cl = closed_loop(fsm, ctrl)
    f_hz, amp = 0.4108, np.array([0.2, 0.4])
    periods = 30
    n = round(periods / f_hz / DT)
    t = np.arange(n) * DT
    d = amp[None, :] * np.sin(2 * np.pi * f_hz * t)[:, None]
    out = run_loop(fsm.discretize(DT), ctrl, d, sensors="ideal", ticks_per_control=1)
    tail = t > t[-1] - 10 / f_hz          # steady state: last 10 periods
    w_t = 2 * np.pi * f_hz * t[tail]
    basis = np.column_stack([np.sin(w_t), np.cos(w_t)])
    h = sys_cl(np.exp(1j * 2 * np.pi * f_hz * DT))      # (2, 2) complex, d -> c
    for axis in range(2):
        coef, *_ = np.linalg.lstsq(basis, out.residual_arcsec[tail, axis], rcond=None)
        measured = np.hypot(*coef)
        predicted = abs(h[axis] @ amp)    # both axes driven in phase: includes coupling
        assert measured == pytest.approx(predicted, rel=0.01)
    assert abs(h[0, 0]) < 0.5                             # it does attenuate


def test_slower_controller_rate_holds_the_command(setup):
    spec, jt, fsm = setup
    ctl = spec.control.model_copy(update={"controller_rate_hz": 500})
    ctrl = build_controller("pid", ctl, fsm, jt)
    d = sines(2000)
    out = run_loop(fsm.discretize(DT), ctrl, d, sensors="ideal", ticks_per_control=2)
    u = out.command_rad
    np.testing.assert_array_equal(u[1::2], u[0::2])       # zero-order hold between updates
    assert out.controller_updates == 1000


@pytest.mark.parametrize("law, gain", [("direct", 1.0), ("accumulate", 0.01)])
def test_both_readings_of_the_p_law(setup, law, gain):
    """direct: a slow input keeps 1/(1 + K) of its amplitude (domain-notes §6.5);
    accumulate: the integrator drives it towards 0 (|S| ~ 2 pi f / (K f_c))."""
    spec, jt, fsm = setup
    p = spec.control.p.model_copy(update={"law": law, "loop_gain": spec.control.p.loop_gain
                                          .model_copy(update={"x": gain, "y": gain})})
    ctrl = build_controller("p", spec.control.model_copy(update={"p": p}), fsm, jt)
    f_hz = 0.05
    n = round(6 / f_hz / DT)
    t = np.arange(n) * DT
    d = np.column_stack([0.2 * np.sin(2 * np.pi * f_hz * t), np.zeros(n)])
    out = run_loop(fsm.discretize(DT), ctrl, d, sensors="ideal", ticks_per_control=1)
    tail = t > t[-1] - 2 / f_hz
    amp = np.hypot(*np.linalg.lstsq(np.column_stack([np.sin(2 * np.pi * f_hz * t[tail]),
                                                     np.cos(2 * np.pi * f_hz * t[tail])]),
                                    out.residual_arcsec[tail, 0], rcond=None)[0])
    if law == "direct":
        assert amp / 0.2 == pytest.approx(1.0 / (1.0 + gain), rel=0.01)
    else:
        assert amp / 0.2 == pytest.approx(2 * np.pi * f_hz / (gain / DT), rel=0.05)
