"""FSM state space against the paper, ZOH against scipy, step figures against python-control."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st

from fgs_verify.plant.fsm import build_fsm, state_space_matrices
from fgs_verify.plant.step_response import bandwidth_hz, dc_gain, step_figures
from fgs_verify.spec import load_model

ANGLES = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
J_PAPER = (13141.0, 8558.0)


@pytest.fixture(scope="module")
def superbit_fsm(superbit_path):
    return build_fsm(load_model(superbit_path).spec.fsm, J_PAPER)


def test_matrices_are_the_papers(superbit_fsm):
    w2, zw = 700.0**2, 2 * 0.7 * 700.0
    a_paper = np.array([[0, 1, 0, 0],
                        [-w2, -zw, -0.02 * w2, -0.02 * zw],
                        [0, 0, 0, 1],
                        [-0.02 * w2, -0.02 * zw, -w2, -zw]])
    np.testing.assert_array_equal(superbit_fsm.a, a_paper)
    np.testing.assert_array_equal(superbit_fsm.b, [[0, 0], [w2, 0], [0, 0], [0, w2]])
    np.testing.assert_array_equal(superbit_fsm.c, [[13141.0, 0, 0, 0], [0, 0, 8558.0, 0]])
    assert superbit_fsm.command_limit_rad == pytest.approx(2e-3)


@settings(max_examples=25, deadline=None)
@given(st.floats(min_value=1e-5, max_value=5e-3))
def test_zoh_matches_scipy_cont2discrete(dt_s):
    a, b, c = state_space_matrices((0.7, 0.6), (700.0, 650.0), (-0.02, 0.03), J_PAPER)
    fsm = build_fsm_from(a, b, c)
    d = fsm.discretize(dt_s)
    ad, bd, _, _, _ = scipy.signal.cont2discrete((a, b, c, np.zeros((2, 2))), dt_s, method="zoh")
    np.testing.assert_allclose(d.ad, ad, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(d.bd, bd, rtol=1e-10, atol=1e-14)


def build_fsm_from(a, b, c):
    from fgs_verify.plant.fsm import FsmModel

    return FsmModel(a=a, b=b, c=c, command_limit_rad=2e-3)


def test_discretize_rejects_bad_step(superbit_fsm):
    with pytest.raises(ValueError):
        superbit_fsm.discretize(0.0)


@pytest.mark.parametrize("channel", [0, 1])
def test_step_figures_match_python_control(superbit_fsm, channel):
    dt = 1e-6
    figs = step_figures(superbit_fsm, channel, dt_s=dt)
    sys = ct.ss(superbit_fsm.a, superbit_fsm.b, ANGLES, 0)[channel, channel]
    t = np.arange(0.0, 0.06, dt)
    for thr, mine in ((0.02, figs.settling_time_2pct_s), (0.05, figs.settling_time_5pct_s)):
        info = ct.step_info(sys, T=t, SettlingTimeThreshold=thr)
        assert mine == pytest.approx(info["SettlingTime"], abs=2 * dt)
    info = ct.step_info(sys, T=t)
    assert figs.overshoot_pct == pytest.approx(info["Overshoot"], abs=1e-3)
    assert figs.rise_time_s == pytest.approx(info["RiseTime"], abs=2 * dt)
    assert figs.peak_time_s == pytest.approx(info["PeakTime"], abs=2 * dt)
    assert figs.bandwidth_hz == pytest.approx(ct.bandwidth(sys) / (2 * np.pi), rel=2e-3)


def test_superbit_step_numbers(superbit_fsm):
    """The paper's '5 ms settling' holds only under the 5 % criterion (domain-notes §4)."""
    figs = step_figures(superbit_fsm, 0)
    assert 8.4e-3 < figs.settling_time_2pct_s < 8.7e-3
    assert figs.settling_time_5pct_s < 5e-3
    assert 4.4 < figs.overshoot_pct < 4.8


def test_bandwidth_of_decoupled_second_order_matches_closed_form():
    """For A_x = A_y = 0 each axis is omega^2/(s^2+2 zeta omega s+omega^2); its -3 dB point is
    omega*sqrt(1-2z^2+sqrt((1-2z^2)^2+1)) (with -3 dB ~ 1/sqrt(2))."""
    zeta, omega = 0.7, 700.0
    a, b, c = state_space_matrices((zeta, zeta), (omega, omega), (0.0, 0.0), J_PAPER)
    fsm = build_fsm_from(a, b, c)
    k = 1 - 2 * zeta**2
    w_closed = omega * np.sqrt(k + np.sqrt(k**2 + 1))
    # python-control uses a drop of exactly 3 dB, not 20 log10(1/sqrt 2) = 3.0103 dB
    assert bandwidth_hz(fsm, 0) * 2 * np.pi == pytest.approx(w_closed, rel=2e-4)


def test_dc_gain_shows_cross_coupling(superbit_fsm):
    g = dc_gain(superbit_fsm)
    # steady state: theta = u1 + A_x phi, phi = u2 + A_y theta  =>  (I - A)^-1
    expected = np.linalg.inv(np.array([[1.0, 0.02], [0.02, 1.0]]))
    np.testing.assert_allclose(g, expected, rtol=1e-12)


@pytest.mark.parametrize("direction,factor_applied", [("multiply", 1.5), ("divide", 1 / 1.5)])
def test_gigabit_frequency_scaling_both_readings(gigabit_path, direction, factor_applied):
    spec = load_model(gigabit_path).spec
    fsm_spec = spec.fsm.model_copy(update={"natural_frequency_scale":
                                           spec.fsm.natural_frequency_scale.model_copy(
                                               update={"direction": direction})})
    fsm = build_fsm(fsm_spec, J_PAPER)
    assert fsm.omega_rad_s[0] == pytest.approx(700.0 * factor_applied)
    # time scaling: settling x omega is invariant (same zeta and coupling)
    ref = build_fsm(load_model(gigabit_path).spec.fsm.model_copy(
        update={"natural_frequency_scale": fsm_spec.natural_frequency_scale.model_copy(
            update={"factor": 1.0})}), J_PAPER)
    ts = step_figures(fsm, 0, dt_s=2e-6).settling_time_2pct_s
    ts_ref = step_figures(ref, 0, dt_s=2e-6).settling_time_2pct_s
    assert ts * factor_applied == pytest.approx(ts_ref, rel=1e-3)


def test_gigabit_default_is_papers_literal_multiply(gigabit_path):
    spec = load_model(gigabit_path).spec
    assert spec.fsm.natural_frequency_scale.direction == "multiply"
    assert spec.fsm.effective_natural_frequency_rad_s == pytest.approx((1050.0, 1050.0))
