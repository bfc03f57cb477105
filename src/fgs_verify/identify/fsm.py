"""Grey-box identification of the paper's 4-state FSM from bench records.

Records: ``fsm_command`` u (K, 2) and ``fsm_angle`` y (K', 2), rad, x = tip, y = tilt, on a
uniform time base (the angle is interpolated onto the command's time stamps). Structure
(:func:`fgs_verify.plant.fsm.state_space_matrices` with C selecting theta, phi)::

    theta'' = -2 zx wx theta' - wx^2 theta + wx^2 u1(t - d) + ax (wx^2 phi + 2 zx wx phi')
    phi''   = ... the same with y, and ay

Parameters p = (wx, wy, zx, zy, ax, ay, d). The command is held (ZOH) between samples; the
delay d = (n + e) T is discretised exactly (modified z-transform): x[k+1] = Ad x[k] +
B1 u[k-n-1] + B2 u[k-n], B2 = int_0^{(1-e)T} e^{As} ds B, B1 = e^{A(1-e)T} int_0^{eT} e^{As}
ds B. Output-error fit (prediction-error method for output-error noise) by
``scipy.optimize.least_squares`` on the first ``train_fraction`` of the record, start values
from the step formulas (overshoot M: zeta = -ln M / sqrt(pi^2 + ln^2 M); peak time t_p:
omega = pi / (t_p sqrt(1 - zeta^2))) or the base model. 95 % intervals from the covariance
s^2 (J^T J)^-1; fit % = 100 (1 - ||y - yhat|| / ||y - mean y||) on the held-out rest
(MATLAB ``compare``); residual whiteness by Ljung-Box (statsmodels) on the held-out residual.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize
import scipy.signal

from ..plant.fsm import delayed_zoh, state_space_matrices
from ..spec.plant import FSM_DELAY_MAX_S, OMEGA_RANGE_RAD_S, FsmSpec
from .result import Identified, IdentificationError, normal_interval

#: Fewest samples of a bench record, and the fewest in its held-out part.
MIN_SAMPLES = 200
#: Longest delay searched, in sample periods.
MAX_DELAY_SAMPLES = 20
PARAM_NAMES = ("wx", "wy", "zx", "zy", "ax", "ay", "d")


@dataclass(frozen=True)
class FsmFit:
    """Fitted parameters ``p`` (7,), their covariance (7, 7), the held-out fit % per axis,
    the Ljung-Box p-value (smallest axis), the residual std per axis (rad) and the number of
    optimiser evaluations."""

    p: np.ndarray
    cov: np.ndarray
    fit_percent: tuple[float, float]
    ljung_box_p: float
    residual_std_rad: tuple[float, float]
    dt_s: float
    evaluations: int


def discretize_delayed(p, dt_s: float):
    """(Ad, B1, B2, n) of the exact ZOH discretisation with delay ``p[6]`` (see module; the
    simulation's own :func:`fgs_verify.plant.fsm.delayed_zoh`)."""
    wx, wy, zx, zy, ax, ay, d = (float(v) for v in p)
    a, b, _ = state_space_matrices((zx, zy), (wx, wy), (ax, ay), (1.0, 1.0))
    ad, b0, b1, n = delayed_zoh(a, b, dt_s, d)
    return ad, b1, b0, n


def simulate(p, u: np.ndarray, dt_s: float) -> np.ndarray:
    """Angles (K, 2), rad, of the model ``p`` for commands ``u`` (K, 2) held over ``dt_s``,
    starting at rest at the first command (its steady state)."""
    ad, b1, b2, n = discretize_delayed(p, dt_s)
    c = np.array([[1.0, 0, 0, 0], [0, 0, 1.0, 0]])
    u0 = u[0]
    du = u - u0
    k = du.shape[0]
    bb = np.hstack([b1, b2])                         # inputs: u[k-n-1] (2), u[k-n] (2)
    shifted = np.zeros((k, 4))
    shifted[n + 1:, :2] = du[:k - n - 1]
    shifted[n:, 2:] = du[:k - n]
    y = np.zeros((k, 2))
    for i in range(4):
        num, den = scipy.signal.ss2tf(ad, bb, c, np.zeros((2, 4)), input=i)
        for j in range(2):
            y[:, j] += scipy.signal.lfilter(num[j], den, shifted[:, i])
    a, b, _ = state_space_matrices((p[2], p[3]), (p[0], p[1]), (p[4], p[5]), (1.0, 1.0))
    x_ss = -np.linalg.solve(a, b @ u0)
    return y + c @ x_ss


def step_start_values(u: np.ndarray, y: np.ndarray, dt_s: float, axis: int
                      ) -> tuple[float, float] | None:
    """(omega, zeta) from the largest command step of ``axis`` (overshoot and peak time), or
    None when the record holds no clean underdamped step."""
    du = np.diff(u[:, axis])
    if not np.any(du):
        return None
    k = int(np.argmax(np.abs(du))) + 1
    nxt = np.flatnonzero(du[k:])
    end = k + (int(nxt[0]) + 1 if nxt.size else u.shape[0] - k)
    if end - k < 10:
        return None
    seg = y[k - 1:end, axis]
    step = du[k - 1]
    y0 = seg[0]
    final = float(np.median(seg[-max(3, (end - k) // 5):]))
    rel = (seg - y0) / step
    i_pk = int(np.argmax(rel))
    m = rel[i_pk] / ((final - y0) / step) - 1.0
    if not 1e-3 < m < 0.95 or i_pk == 0:
        return None
    lm = math.log(m)
    zeta = -lm / math.sqrt(math.pi ** 2 + lm * lm)
    omega = math.pi / (i_pk * dt_s * math.sqrt(1.0 - zeta * zeta))
    return omega, zeta


def _uniform_dt(path, t: np.ndarray) -> float:
    d = np.diff(t)
    dt = float((t[-1] - t[0]) / (t.size - 1))
    if np.max(np.abs(d - dt)) > 1e-3 * dt:
        raise IdentificationError(f"{path}: the fsm_command time stamps are not uniform "
                                  f"(steps {d.min():.6g} to {d.max():.6g} s); the FSM fit "
                                  "needs a fixed-rate bench record")
    return dt


def fit_fsm(path, t_cmd: np.ndarray, u: np.ndarray, t_ang: np.ndarray, y_ang: np.ndarray,
            base: FsmSpec, *, train_fraction: float = 0.7) -> FsmFit:
    """Fit the 4-state model to one bench record (see module); raises
    :class:`IdentificationError` naming ``path`` when the record cannot inform it."""
    if t_cmd.size < MIN_SAMPLES:
        raise IdentificationError(f"{path}: the FSM record has {t_cmd.size} command samples; "
                                  f"the fit needs at least {MIN_SAMPLES}")
    dt = _uniform_dt(path, t_cmd)
    if dt > math.pi / (4.0 * OMEGA_RANGE_RAD_S[0]) or 1.0 / dt < 2.0 * max(
            base.effective_natural_frequency_rad_s) / (2 * math.pi):
        raise IdentificationError(f"{path}: sample rate {1 / dt:.6g} Hz is too slow for the "
                                  "FSM resonance (need > 2x the natural frequency in Hz)")
    lo, hi = max(t_cmd[0], t_ang[0]), min(t_cmd[-1], t_ang[-1])
    keep = (t_cmd >= lo) & (t_cmd <= hi)
    t, u = t_cmd[keep], u[keep]
    y = np.stack([np.interp(t, t_ang, y_ang[:, i]) for i in range(2)], axis=1)
    if t.size < MIN_SAMPLES:
        raise IdentificationError(f"{path}: fsm_command and fsm_angle overlap in only "
                                  f"{t.size} samples; at least {MIN_SAMPLES} are needed")
    if np.ptp(u[:, 0]) == 0 or np.ptp(u[:, 1]) == 0:
        raise IdentificationError(f"{path}: the FSM command does not move on "
                                  f"{'x' if np.ptp(u[:, 0]) == 0 else 'y'}: a record without "
                                  "excitation cannot inform the dynamics (use steps, a chirp "
                                  "or a PRBS on both axes)")
    n_train = int(train_fraction * t.size)
    w0 = list(base.effective_natural_frequency_rad_s)
    z0 = [base.damping_ratio.x, base.damping_ratio.y]
    for ax in (0, 1):
        sv = step_start_values(u[:n_train], y[:n_train], dt, ax)
        if sv is not None and OMEGA_RANGE_RAD_S[0] < sv[0] < OMEGA_RANGE_RAD_S[1]:
            w0[ax], z0[ax] = sv
    p0 = np.array([w0[0], w0[1], z0[0], z0[1], base.cross_coupling.x, base.cross_coupling.y,
                   0.5 * dt])
    lo_b = [OMEGA_RANGE_RAD_S[0], OMEGA_RANGE_RAD_S[0], 1e-3, 1e-3, -0.99, -0.99, 0.0]
    hi_b = [OMEGA_RANGE_RAD_S[1], OMEGA_RANGE_RAD_S[1], 10.0, 10.0, 0.99, 0.99,
            MAX_DELAY_SAMPLES * dt]
    p0 = np.clip(p0, np.array(lo_b) + 1e-9, np.array(hi_b) - 1e-9)
    scale = np.array([p0[0], p0[1], 0.1, 0.1, 0.01, 0.01, dt])

    def resid(q):
        return (simulate(q * scale, u[:n_train], dt) - y[:n_train]).ravel()

    try:
        sol = scipy.optimize.least_squares(resid, p0 / scale, bounds=(np.array(lo_b) / scale,
                                                                      np.array(hi_b) / scale),
                                           x_scale=1.0, max_nfev=400)
    except (ValueError, np.linalg.LinAlgError) as exc:
        raise IdentificationError(f"{path}: the FSM fit failed: {exc}") from None
    if not sol.success or not np.all(np.isfinite(sol.x)):
        raise IdentificationError(f"{path}: the FSM fit did not converge ({sol.message})")
    p = sol.x * scale
    r = sol.fun
    dof = max(1, r.size - p.size)
    s2 = float(r @ r) / dof
    jac = sol.jac / scale                      # d r / d p
    try:
        cov = s2 * np.linalg.inv(jac.T @ jac)
    except np.linalg.LinAlgError:
        raise IdentificationError(f"{path}: the FSM record does not determine every parameter "
                                  "(singular information matrix); excite both axes") from None
    yhat = simulate(p, u, dt)
    test_y, test_hat = y[n_train:], yhat[n_train:]
    fit = tuple(float(100.0 * (1.0 - np.linalg.norm(test_y[:, i] - test_hat[:, i])
                               / max(np.linalg.norm(test_y[:, i] - test_y[:, i].mean()), 1e-300)))
                for i in range(2))
    from .result import optional_module

    acorr_ljungbox = optional_module("statsmodels.stats.diagnostic").acorr_ljungbox

    res = test_y - test_hat
    lb = min(float(acorr_ljungbox(res[:, i], lags=[10])["lb_pvalue"].iloc[0]) for i in range(2))
    return FsmFit(p=p, cov=cov, fit_percent=fit, ljung_box_p=lb,
                  residual_std_rad=(float(res[:, 0].std()), float(res[:, 1].std())), dt_s=dt,
                  evaluations=int(sol.nfev))


def fsm_parameters(fit: FsmFit) -> list[Identified]:
    """The fit as :class:`Identified` values at the model's ``fsm.*`` paths (``natural_
    frequency_rad_s`` is the effective one: the written model sets the scale factor to 1)."""
    sd = np.sqrt(np.maximum(np.diag(fit.cov), 0.0))
    q = {"fit_percent_x": round(fit.fit_percent[0], 3), "fit_percent_y":
         round(fit.fit_percent[1], 3), "ljung_box_p": round(fit.ljung_box_p, 4),
         "residual_std_urad_x": fit.residual_std_rad[0] * 1e6,
         "residual_std_urad_y": fit.residual_std_rad[1] * 1e6,
         "sample_rate_hz": 1.0 / fit.dt_s}
    m = "grey-box output-error fit of the 4-state model (exact ZOH with delay), covariance"
    rows = [("fsm.natural_frequency_rad_s.x", 0, "rad/s", OMEGA_RANGE_RAD_S),
            ("fsm.natural_frequency_rad_s.y", 1, "rad/s", OMEGA_RANGE_RAD_S),
            ("fsm.damping_ratio.x", 2, "", (1e-3, 10.0)),
            ("fsm.damping_ratio.y", 3, "", (1e-3, 10.0)),
            ("fsm.cross_coupling.x", 4, "", (-1.0, 1.0)),
            ("fsm.cross_coupling.y", 5, "", (-1.0, 1.0))]
    out = [Identified(path, float(fit.p[i]), unit, normal_interval(fit.p[i], sd[i], *rng), m, q)
           for path, i, unit, rng in rows]
    out.append(Identified("fsm.delay_s", float(fit.p[6]), "s",
                          normal_interval(fit.p[6], sd[6], 0.0, FSM_DELAY_MAX_S), m, q))
    return out


__all__ = [
    "MIN_SAMPLES",
    "PARAM_NAMES",
    "FsmFit",
    "discretize_delayed",
    "fit_fsm",
    "fsm_parameters",
    "simulate",
    "step_start_values",
]
