"""The FSM's pure command delay (``fsm.delay_s``) in the compiled loop, against python-control.

Open loop: a controller whose command is the kernel's disturbance input (``u = d``, the
FSM-state feed-through cancelled exactly) turns the kernel into the FSM driven by a given
command sequence; its response to a step is compared with python-control's continuous
simulation of the same FSM whose input step comes ``delay_s`` later. The kernel's
discretisation of the delayed held command is exact (the modified z-transform), so the
agreement is to rounding for a fractional delay too, not only at multiples of the step.
Closed loop: at a multiple of the step, python-control's interconnection of the plant, an
n-sample shift register and the compiled controller.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import control as ct
import numpy as np
import pytest

from fgs_verify.campaign.fingerprint import model_content
from fgs_verify.control import build_controller
from fgs_verify.plant.fsm import FsmModel
from fgs_verify.sim.loop import run_loop
from fgs_verify.spec import load_model
from fgs_verify.spec.overrides import parse_set

DT = 1e-3


@pytest.fixture(scope="module")
def setup(superbit_plant):
    return superbit_plant


@dataclass(frozen=True)
class CommandFeed:
    """A 'controller' whose command is the kernel's disturbance input: u = d (rad)."""

    c: np.ndarray
    ts_s: float = DT
    u_limit_rad: float = 1e9
    name: str = "feed"

    def kernel_arrays(self):
        # D = [De, Dx] with Dx = -De C: the kernel folds Dx + De C = 0 exactly, so u = d
        dc = np.hstack([np.eye(2), -self.c])
        return (np.zeros((0, 0)), np.zeros((0, 6)), np.zeros((2, 0)), dc, np.zeros((0, 2)))


def open_loop(fsm: FsmModel, command: np.ndarray) -> np.ndarray:
    """The kernel's FSM output y = C x (N, 2) for the held ``command`` (N, 2), rad."""
    out = run_loop(fsm.discretize(DT), CommandFeed(fsm.c), command, sensors="ideal",
                   ticks_per_control=1)
    return out.residual_arcsec - command


@pytest.mark.parametrize("delay_ticks", [0.0, 1.0, 3.0, 2.3, 0.45])
@pytest.mark.parametrize("axis", [0, 1])
def test_open_loop_step_matches_python_control(setup, delay_ticks, axis):
    _, _, fsm0 = setup
    fsm = replace(fsm0, delay_s=delay_ticks * DT)
    n, k_step, fine = 120, 10, 20
    cmd = np.zeros((n, 2))
    cmd[k_step:, axis] = 1.0
    y = open_loop(fsm, cmd)
    # python-control: the continuous FSM's step response, the step at k_step DT + delay, on
    # a uniform grid DT / fine holding every kernel tick's offset from it (a constant input
    # between grid points: exact)
    sys = ct.ss(fsm.a, fsm.b, fsm.c, np.zeros((2, 2)))
    lag = round(delay_ticks * fine)
    assert lag == delay_ticks * fine
    t_fine = np.arange(n * fine) * (DT / fine)
    resp = np.asarray(ct.step_response(sys, t_fine, input=axis).outputs).reshape(2, -1)
    ref = np.zeros((n, 2))
    for k in range(n):
        j = (k - k_step) * fine - lag
        if j > 0:
            ref[k] = resp[:, j]
    scale = np.max(np.abs(ref))
    assert scale > 0.5
    np.testing.assert_allclose(y / scale, ref / scale, rtol=0, atol=1e-9)


def test_multiple_of_the_step_is_an_exact_shift(setup):
    _, _, fsm0 = setup
    n = 300
    rng = np.random.default_rng(4)
    cmd = np.repeat(rng.normal(size=(n // 10, 2)) * 1e-4, 10, axis=0)
    y0 = open_loop(fsm0, cmd)
    for k in (1, 4, 37):
        yk = open_loop(replace(fsm0, delay_s=k * DT), cmd)
        # (y is read back as residual - command: one rounding of that subtraction)
        np.testing.assert_allclose(yk[k:], y0[:-k], rtol=0, atol=1e-15)
        np.testing.assert_array_equal(yk[:k], 0.0)


def test_zero_delay_through_the_delay_line_is_bit_identical(setup):
    """The delay line with n = 0 and B1 = 0 gives the bits of the undelayed loop."""
    spec, jt, fsm = setup
    ctrl = build_controller("lqr", spec.control, fsm, jt)
    d = np.column_stack([np.sin(np.arange(5000) * 2e-3), np.cos(np.arange(5000) * 3e-3)]) * 0.3
    plain = fsm.discretize(DT)
    lined = replace(plain, delay_ticks=0, bd_prev=np.zeros((4, 2)))
    a = run_loop(plain, ctrl, d, sensors="ideal", ticks_per_control=1)
    b = run_loop(lined, ctrl, d, sensors="ideal", ticks_per_control=1)
    np.testing.assert_array_equal(a.residual_arcsec, b.residual_arcsec)
    np.testing.assert_array_equal(a.command_rad, b.command_rad)


def _closed_loop_with_shift(fsm, ctrl, n_delay: int) -> ct.StateSpace:
    """d (2) -> c (2): plant (ZOH at DT), an n-sample delay on each command, controller."""
    plant = ct.c2d(ct.ss(fsm.a, np.hstack([fsm.b, np.zeros((4, 2))]),
                         np.vstack([fsm.c, np.eye(4)]),
                         np.vstack([np.hstack([np.zeros((2, 2)), np.eye(2)]),
                                    np.zeros((4, 4))])), DT, method="zoh")
    plant = ct.ss(plant.A, plant.B, plant.C, plant.D, DT, inputs=["ud0", "ud1", "d0", "d1"],
                  outputs=["c0", "c1", "x0", "x1", "x2", "x3"], name="plant")
    shift = np.eye(n_delay, k=-1)                       # x[k+1] = S x[k] + e1 u
    b1 = np.zeros((n_delay, 1))
    b1[0] = 1.0
    c1 = np.zeros((1, n_delay))
    c1[0, -1] = 1.0
    lines = [ct.ss(shift, b1, c1, 0.0, DT, inputs=[f"u{i}"], outputs=[f"ud{i}"],
                   name=f"delay{i}") for i in range(2)]
    con = ct.ss(ctrl.ac, ctrl.bc, ctrl.cc, ctrl.dc, DT,
                inputs=["c0", "c1", "x0", "x1", "x2", "x3"], outputs=["u0", "u1"], name="ctrl")
    return ct.interconnect([plant, *lines, con], inplist=["d0", "d1"], outlist=["c0", "c1"])


@pytest.mark.parametrize("name, n_delay", [("lqr", 1), ("pid", 5)])
def test_closed_loop_with_delay_matches_interconnect(setup, name, n_delay):
    spec, jt, fsm0 = setup
    fsm = replace(fsm0, delay_s=n_delay * DT)
    ctrl = build_controller(name, spec.control, fsm, jt)
    n = 5000                              # more than one block of the kernel (2048 ticks)
    t = np.arange(n) * DT
    d = np.column_stack([0.2 * np.sin(2 * np.pi * 0.41 * t), 0.3 * np.cos(2 * np.pi * 1.7 * t)])
    out = run_loop(fsm.discretize(DT), ctrl, d, sensors="ideal", ticks_per_control=1)
    assert out.saturated_updates == 0
    ref = ct.forced_response(_closed_loop_with_shift(fsm, ctrl, n_delay), t, d.T).outputs.T
    scale = np.max(np.abs(ref), axis=0)
    np.testing.assert_allclose(out.residual_arcsec / scale, ref / scale, rtol=0, atol=1e-9)
    plain = run_loop(fsm0.discretize(DT), ctrl, d, sensors="ideal", ticks_per_control=1)
    assert np.std(out.residual_arcsec[1000:, 0]) > np.std(plain.residual_arcsec[1000:, 0])


def test_absent_or_zero_delay_keeps_the_model_dump():
    """A model without the field and one with ``delay_s: 0`` dump alike (run keys kept);
    a non-zero delay is part of the content."""
    base = model_content(load_model("superbit"))
    assert "delay_s" not in base["fsm"]
    zero = load_model("superbit", overrides=[parse_set("fsm.delay_s=0")])
    assert model_content(zero) == base
    late = load_model("superbit", overrides=[parse_set("fsm.delay_s=0.002")])
    assert model_content(late)["fsm"]["delay_s"] == 0.002
    assert late.spec.fsm.delay_s == 0.002


@pytest.mark.parametrize("bad", ["-0.001", "0.5", "nan"])
def test_delay_out_of_range_is_rejected(bad):
    from fgs_verify.errors import SpecError

    with pytest.raises(SpecError, match="delay_s"):
        load_model("superbit", overrides=[parse_set(f"fsm.delay_s={bad}")])


def test_a_long_delay_destabilises_the_lqr(setup):
    """The LQR is designed for the undelayed plant; 2 ms at 1 kHz drives it unstable (the
    loop saturates), 1 ms does not: the delay is simulated, not only recorded."""
    spec, jt, fsm0 = setup
    ctrl = build_controller("lqr", spec.control, fsm0, jt)
    t = np.arange(3000) * DT
    d = np.column_stack([0.2 * np.sin(2 * np.pi * 0.41 * t), 0.3 * np.cos(2 * np.pi * 1.7 * t)])
    runs = {k: run_loop(replace(fsm0, delay_s=k * DT).discretize(DT), ctrl, d, sensors="ideal",
                        ticks_per_control=1) for k in (1, 2)}
    assert runs[1].saturated_updates == 0
    assert runs[2].saturated_updates > 1000
