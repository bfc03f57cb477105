"""The paper's 4-state FSM model, its exact ZOH discretisation, and step-response figures.

State ``x = [theta, theta_dot, phi, phi_dot]`` (rad, rad/s); input ``u = [u1, u2]``, the
commanded tip/tilt angles (rad); output ``y = C x`` the centroid in the chosen unit
(``C = [[J_x,0,0,0],[0,0,J_y,0]]``).
"""

from __future__ import annotations

from dataclasses import dataclass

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

    def discretize(self, dt_s: float) -> DiscreteFsm:
        """Exact zero-order-hold discretisation at step ``dt_s`` (block matrix exponential)."""
        if not dt_s > 0.0:
            raise ValueError(f"dt_s must be > 0, got {dt_s}")
        n, m = self.b.shape
        block = np.zeros((n + m, n + m))
        block[:n, :n] = self.a
        block[:n, n:] = self.b
        e = scipy.linalg.expm(block * dt_s)
        return DiscreteFsm(ad=e[:n, :n].copy(), bd=e[:n, n:].copy(), c=self.c.copy(), dt_s=dt_s,
                           command_limit_rad=self.command_limit_rad)


@dataclass(frozen=True)
class DiscreteFsm:
    """ZOH-discretised FSM: x[k+1] = Ad x[k] + Bd u[k], y = C x."""

    ad: np.ndarray
    bd: np.ndarray
    c: np.ndarray
    dt_s: float
    command_limit_rad: float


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
    return FsmModel(a=a, b=b, c=c, command_limit_rad=spec.command_limit_mrad * 1e-3)
