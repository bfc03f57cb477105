"""Controller designs against closed forms and python-control (independent oracles)."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest

from fgs_verify.control import build_controller
from fgs_verify.control.lqr import augmented_model, lqr_weights
from fgs_verify.optics.los import build_los_model
from fgs_verify.plant.fsm import build_fsm
from fgs_verify.spec import load_model


@pytest.fixture(scope="module")
def superbit():
    spec = load_model("superbit").spec
    jac = np.diag(build_los_model(spec.los).jacobian_arcsec_per_rad())
    jt = (float(jac[0]), float(jac[1]))
    return spec, jt, build_fsm(spec.fsm, jt)


def _error_tf(ctrl, axis: int, z: complex) -> complex:
    """Transfer e_axis -> u_axis of the compiled controller at z (no saturation)."""
    n = ctrl.n_states
    dc = ctrl.dc[axis, axis]
    if n == 0:
        return dc
    res = np.linalg.solve(z * np.eye(n) - ctrl.ac, ctrl.bc[:, axis])
    return ctrl.cc[axis] @ res + dc


@pytest.mark.parametrize("law", ["accumulate", "direct"])
def test_p_law_matches_closed_form(superbit, law):
    spec, jt, fsm = superbit
    ctl = spec.control.model_copy(update={"p": spec.control.p.model_copy(update={"law": law})})
    ctrl = build_controller("p", ctl, fsm, jt)
    ts = 1.0 / ctl.controller_rate_hz
    for axis, key in enumerate("xy"):
        k = getattr(ctl.p.loop_gain, key) / jt[axis]
        for f in (0.1, 3.0, 50.0):
            z = np.exp(1j * 2 * np.pi * f * ts)
            # accumulate: v_k = v_{k-1} - K e_k  ->  -K z/(z-1);  direct: -K
            expected = -k * z / (z - 1) if law == "accumulate" else -k
            assert _error_tf(ctrl, axis, z) == pytest.approx(expected, rel=1e-12)


def test_pid_matches_discrete_closed_form(superbit):
    spec, jt, fsm = superbit
    ctl = spec.control
    ctrl = build_controller("pid", ctl, fsm, jt)
    ts, tf = 1.0 / ctl.controller_rate_hz, ctl.pid.derivative_filter_s
    for axis, key in enumerate("xy"):
        kp, ki, kd = (getattr(ctl.pid.kp, key), getattr(ctl.pid.ki_per_s, key),
                      getattr(ctl.pid.kd_s, key))
        for f in (0.05, 0.41, 10.0, 200.0):
            z = np.exp(1j * 2 * np.pi * f * ts)
            # backward Euler: 1/s -> Ts z/(z-1); s/(Tf s+1) -> (z-1)/((Tf+Ts) z - Tf)
            c = kp + ki * ts * z / (z - 1) + kd * (z - 1) / ((tf + ts) * z - tf)
            assert _error_tf(ctrl, axis, z) == pytest.approx(-c / jt[axis], rel=1e-10)


def test_lqr_gain_is_python_control_dlqr_and_stabilises(superbit, tmp_path, monkeypatch):
    monkeypatch.setenv("FGS_VERIFY_CACHE_DIR", str(tmp_path))
    spec, jt, fsm = superbit
    ctl = spec.control
    ts = 1.0 / ctl.controller_rate_hz
    ctrl = build_controller("lqr", ctl, fsm, jt, use_cache=False)
    # independent: python-control's own c2d of the continuous plant, augmented here
    plant = ct.c2d(ct.ss(fsm.a, fsm.b, fsm.c, np.zeros((2, 2))), ts, method="zoh")
    a = np.block([[plant.A, np.zeros((4, 2))], [ts * plant.C, np.eye(2)]])
    b = np.vstack([plant.B, np.zeros((2, 2))])
    q, r = lqr_weights(ctl.lqr, jt)
    k, s, _ = ct.dlqr(a, b, q, r)
    np.testing.assert_allclose(ctrl.dc[:, 2:], -k[:, :4], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(ctrl.cc, -k[:, 4:], rtol=1e-6)
    # correct sign K = (R + B'SB)^-1 B'SA stabilises u = -Kx; the paper's -K does not
    k_formula = np.linalg.solve(r + b.T @ s @ b, b.T @ s @ a)
    np.testing.assert_allclose(k_formula, k, rtol=1e-8)
    assert np.max(np.abs(np.linalg.eigvals(a - b @ k))) < 1.0
    assert np.max(np.abs(np.linalg.eigvals(a + b @ k))) > 1.0
    assert any("sign typo" in n for n in ctrl.notes)


def test_lqr_cache_returns_the_same_gain(superbit, tmp_path, monkeypatch):
    monkeypatch.setenv("FGS_VERIFY_CACHE_DIR", str(tmp_path))
    spec, jt, fsm = superbit
    first = build_controller("lqr", spec.control, fsm, jt)
    assert list(tmp_path.glob("*.npz")), "the design was not cached"
    second = build_controller("lqr", spec.control, fsm, jt)
    np.testing.assert_array_equal(first.dc, second.dc)
    np.testing.assert_array_equal(first.cc, second.cc)


def test_augmented_model_integrates_the_centroid(superbit):
    _spec, _jt, fsm = superbit
    d = fsm.discretize(1e-3)
    a, b = augmented_model(d)
    x = np.array([1e-4, 0.0, -2e-4, 0.0, 0.5, -0.5])
    nxt = a @ x
    np.testing.assert_allclose(nxt[4:], x[4:] + 1e-3 * (d.c @ x[:4]), rtol=1e-14)
    assert np.all(b[4:] == 0.0)


def test_every_controller_saturates_at_the_fsm_limit(superbit):
    spec, jt, fsm = superbit
    for name in ("p", "pid", "lqr"):
        assert build_controller(name, spec.control, fsm, jt).u_limit_rad == pytest.approx(2e-3)
