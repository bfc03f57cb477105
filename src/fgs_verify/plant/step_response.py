"""Step-response figures of the FSM: settling time, overshoot, rise time, -3 dB bandwidth.

Computed from the exact discrete step response on a fine grid (not from rule-of-thumb
formulas); python-control's ``step_info`` / ``bandwidth`` are the test oracles.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize

from .fsm import FsmModel


@dataclass(frozen=True)
class StepFigures:
    """Step response of one channel (input j -> angle j), normalised to its final value."""

    settling_time_2pct_s: float
    settling_time_5pct_s: float
    overshoot_pct: float
    rise_time_s: float
    peak_time_s: float
    bandwidth_hz: float


def _angle_outputs() -> np.ndarray:
    return np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])


def step_response(model: FsmModel, channel: int, duration_s: float,
                  dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Angle response (rad) of axis ``channel`` to a unit step on input ``channel``.

    Returns ``(t_s (N,), y (N,))`` with the exact ZOH-discretised model (exact for a step).
    From rest, ``x[k+m] = Ad^m x[k] + x[m]``: the first ``m ~ sqrt(N)`` states are stepped
    one by one, then whole blocks of ``m`` at once, so long records cost little. The FSM's
    pure command delay (``fsm.delay_s``) is left out: the figure shows the dynamics.
    """
    d = model.discretize(dt_s, with_delay=False)
    n = round(duration_s / dt_s) + 1
    out = _angle_outputs()[channel]
    u = np.zeros(2)
    u[channel] = 1.0
    bu = d.bd @ u
    m = max(1, min(n, int(np.sqrt(n))))
    block = np.empty((4, m))
    x = np.zeros(4)
    for k in range(m):
        block[:, k] = x
        x = d.ad @ x + bu
    ad_m, x_m = np.linalg.matrix_power(d.ad, m), x
    y = np.empty(n)
    for k0 in range(0, n, m):
        stop = min(m, n - k0)
        y[k0:k0 + stop] = out @ block[:, :stop]
        block = ad_m @ block + x_m[:, None]
    return np.arange(n) * dt_s, y


def _settling_time(t: np.ndarray, y: np.ndarray, final: float, band: float) -> float:
    outside = np.flatnonzero(np.abs(y - final) > band * abs(final))
    return float(t[outside[-1] + 1]) if outside.size else 0.0


def dc_gain(model: FsmModel) -> np.ndarray:
    """DC gain from commands to angles (2x2), -C_angle A^-1 B."""
    return -_angle_outputs() @ np.linalg.solve(model.a, model.b)


def bandwidth_hz(model: FsmModel, channel: int) -> float:
    """-3 dB bandwidth (Hz) of input ``channel`` -> angle ``channel``, other input at zero."""
    out = _angle_outputs()[channel]
    b = model.b[:, channel]
    g0 = abs(float(out @ np.linalg.solve(-model.a, b)))

    def mag_db_drop(w: float) -> float:
        g = out @ np.linalg.solve(1j * w * np.eye(4) - model.a, b)
        return 20.0 * np.log10(abs(g) / g0) + 3.0103  # -3 dB point (python-control: dbdrop=-3)

    w_hi = 10.0 * model.omega_rad_s[channel]
    while mag_db_drop(w_hi) > 0:
        w_hi *= 10.0
    w_lo = 1e-3 * w_hi
    while mag_db_drop(w_lo) <= 0:  # an overdamped axis: start the sweep below its -3 dB point
        w_lo *= 1e-3
    # the magnitude may peak above DC first; the first crossing from above is the bandwidth
    ws = np.geomspace(w_lo, w_hi, 2000)
    vals = np.array([mag_db_drop(w) for w in ws])
    i = int(np.flatnonzero(vals < 0)[0])
    w_bw = scipy.optimize.brentq(mag_db_drop, ws[i - 1], ws[i], xtol=1e-10)
    return float(w_bw / (2.0 * np.pi))


#: Most samples of a step record (the step shrinks below ``dt_s`` beyond that).
MAX_STEP_SAMPLES = 2_000_000


def step_figures(model: FsmModel, channel: int = 0, dt_s: float = 1e-6) -> StepFigures:
    """Step figures of one channel (0: tip/theta, 1: tilt/phi) on a grid of at most ``dt_s``.

    The record lasts 40/omega_min, or longer for a slowly decaying mode (8 time constants of
    the slowest pole, for light or heavy damping); the step is also kept below 1/1000 of the
    fastest oscillation period and coarsened to at most :data:`MAX_STEP_SAMPLES` samples.
    """
    wn = min(model.omega_rad_s)
    poles = np.linalg.eigvals(model.a)
    decay = float(np.min(-poles.real))
    duration = max(40.0 / wn, 8.0 / decay)  # ~ 8 time constants of the slowest mode
    dt_s = min(dt_s, 2.0 * np.pi / float(np.max(np.abs(poles))) / 1000.0)
    dt_s = max(dt_s, duration / MAX_STEP_SAMPLES)
    t, y = step_response(model, channel, duration, dt_s)
    final = float(dc_gain(model)[channel, channel])
    peak = int(np.argmax(y))
    overshoot = max(0.0, (y[peak] - final) / final * 100.0)
    t10 = t[np.flatnonzero(y >= 0.1 * final)[0]]
    t90 = t[np.flatnonzero(y >= 0.9 * final)[0]]
    return StepFigures(
        settling_time_2pct_s=_settling_time(t, y, final, 0.02),
        settling_time_5pct_s=_settling_time(t, y, final, 0.05),
        overshoot_pct=float(overshoot), rise_time_s=float(t90 - t10),
        peak_time_s=float(t[peak]), bandwidth_hz=bandwidth_hz(model, channel))
