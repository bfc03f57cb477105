"""The paper's 4-state FSM model, its exact ZOH discretisation, and step-response figures.

State ``x = [theta, theta_dot, phi, phi_dot]`` (rad, rad/s); input ``u = [u1, u2]``, the
commanded tip/tilt angles (rad); output ``y = C x`` the centroid in the chosen unit
(``C = [[J_x,0,0,0],[0,0,J_y,0]]``).
"""

from __future__ import annotations

from dataclasses import dataclass

import math

import numpy as np
import scipy.linalg

from ..spec.plant import FsmSpec


@dataclass(frozen=True)
class FsmModel:
    """Continuous-time FSM model (A 4x4, B 4x2, C 2x4) and its command limit."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    command_limit_rad: float

    @property
    def omega_rad_s(self) -> tuple[float, float]:
        """Natural frequencies (x, y), rad/s, read back from A."""
        return (float(np.sqrt(-self.a[1, 0])), float(np.sqrt(-self.a[3, 2])))

    delay_s: float = 0.0

    def discretize(self, dt_s: float, *, with_delay: bool = True) -> DiscreteFsm:
        """Exact zero-order-hold discretisation at step ``dt_s`` (block matrix exponential),
        with the pure command delay ``delay_s`` (see :func:`delayed_zoh`) unless
        ``with_delay`` is False (the plant a controller is designed for)."""
        if not dt_s > 0.0:
            raise ValueError(f"dt_s must be > 0, got {dt_s}")
        if with_delay and self.delay_s > 0.0:
            ad, bd, bd_prev, n = delayed_zoh(self.a, self.b, dt_s, self.delay_s)
            return DiscreteFsm(ad=ad, bd=bd, c=self.c.copy(), dt_s=dt_s,
                               command_limit_rad=self.command_limit_rad, delay_ticks=n,
                               bd_prev=bd_prev)
        ad, bd = _zoh(self.a, self.b, dt_s)
        return DiscreteFsm(ad=ad, bd=bd, c=self.c.copy(), dt_s=dt_s,
                           command_limit_rad=self.command_limit_rad)


def _zoh(a: np.ndarray, b: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
    """(e^{A t}, int_0^t e^{A s} ds B) by one block matrix exponential."""
    n, m = b.shape
    block = np.zeros((n + m, n + m))
    block[:n, :n] = a
    block[:n, n:] = b
    e = scipy.linalg.expm(block * t)
    return e[:n, :n].copy(), e[:n, n:].copy()


def delayed_zoh(a: np.ndarray, b: np.ndarray, dt_s: float, delay_s: float
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """``(Ad, B0, B1, n)``: the exact discretisation of ``x' = A x + B u(t - delay_s)`` for a
    command ``u`` held (ZOH) over steps of ``dt_s`` (the modified z-transform).

    With ``delay_s = (n + f) dt_s`` (n whole steps, 0 <= f < 1):
    ``x[k+1] = Ad x[k] + B0 u[k-n] + B1 u[k-n-1]``, ``B0 = int_0^{(1-f)T} e^{As} ds B``,
    ``B1 = e^{A(1-f)T} int_0^{fT} e^{As} ds B``. Exact for any delay, not an interpolation:
    the held command is piecewise constant, so its delayed copy is too, with one switch
    inside each step at ``f``. At a multiple of the step (f = 0) ``B1 = 0`` and ``B0`` is the
    undelayed ZOH ``Bd``: a pure shift by n steps."""
    steps = max(float(delay_s), 0.0) / dt_s
    n = math.floor(steps)
    f = steps - n
    if f < 1e-12:                 # a multiple of the step (up to rounding of delay / dt)
        ad, bd = _zoh(a, b, dt_s)
        return ad, bd, np.zeros_like(bd), n
    ad, _ = _zoh(a, b, dt_s)
    phi_rest, b0 = _zoh(a, b, (1.0 - f) * dt_s)
    _, g_f = _zoh(a, b, f * dt_s)
    return ad, b0, phi_rest @ g_f, n


@dataclass(frozen=True)
class DiscreteFsm:
    """ZOH-discretised FSM: x[k+1] = Ad x[k] + Bd u[k], y = C x; with a command delay
    (``delay_ticks`` n >= 0 and ``bd_prev`` B1 not None, see :func:`delayed_zoh`):
    x[k+1] = Ad x[k] + Bd u[k-n] + B1 u[k-n-1]."""

    ad: np.ndarray
    bd: np.ndarray
    c: np.ndarray
    dt_s: float
    command_limit_rad: float
    delay_ticks: int = 0
    bd_prev: np.ndarray | None = None

    @property
    def delayed(self) -> bool:
        """Whether the FSM applies its commands late (a model with ``fsm.delay_s`` > 0)."""
        return self.bd_prev is not None


def state_space_matrices(zeta: tuple[float, float], omega_rad_s: tuple[float, float],
                         coupling: tuple[float, float],
                         jacobian: tuple[float, float],
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A, B, C exactly as printed in the paper, for per-axis (x, y) parameters."""
    zx, zy = zeta
    wx, wy = omega_rad_s
    ax, ay = coupling
    a = np.array([
        [0.0, 1.0, 0.0, 0.0],
        [-wx**2, -2.0 * zx * wx, ax * wx**2, ax * 2.0 * zx * wx],
        [0.0, 0.0, 0.0, 1.0],
        [ay * wy**2, ay * 2.0 * zy * wy, -wy**2, -2.0 * zy * wy],
    ])
    b = np.array([[0.0, 0.0], [wx**2, 0.0], [0.0, 0.0], [0.0, wy**2]])
    c = np.array([[jacobian[0], 0.0, 0.0, 0.0], [0.0, 0.0, jacobian[1], 0.0]])
    return a, b, c


def build_fsm(spec: FsmSpec, jacobian_diag: tuple[float, float]) -> FsmModel:
    """FSM model from its spec; ``jacobian_diag`` = (J_x, J_y) in the output unit per rad."""
    a, b, c = state_space_matrices(
        (spec.damping_ratio.x, spec.damping_ratio.y), spec.effective_natural_frequency_rad_s,
        (spec.cross_coupling.x, spec.cross_coupling.y), jacobian_diag)
    return FsmModel(a=a, b=b, c=c, command_limit_rad=spec.command_limit_mrad * 1e-3,
                    delay_s=spec.delay_s)
