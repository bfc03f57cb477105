"""The one discrete form every controller compiles to, executed by the simulation kernel.

At each controller update (period ``ts_s``) with input ``w = [e_x, e_y, x_1..x_4]`` —
the centroid-error estimate (sky arcsec, the residual to drive to zero) followed by the FSM
state ``x = [theta, theta_dot, phi, phi_dot]`` (rad, rad/s) —

::

    u      = Cc xc + Dc w                       unsaturated command (rad), shape (2,)
    u_sat  = clip(u, -u_limit, +u_limit)        FSM range, per axis
    xc'    = Ac xc + Bc w + Aw (u_sat - u)      controller state update with anti-windup

``xc`` has ``n`` states (``n`` may be 0). P and PID ignore the FSM-state columns of ``Dc``;
LQR uses them (the FSM angle is known from the actuator's strain gauges / its model).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Width of the controller input vector w = [e_x, e_y, theta, theta_dot, phi, phi_dot].
N_CONTROLLER_INPUTS = 6


@dataclass(frozen=True)
class DiscreteController:
    """Compiled controller: arrays for the kernel (see the module docstring).

    Shapes: ``ac`` (n, n), ``bc`` (n, 6), ``cc`` (2, n), ``dc`` (2, 6), ``aw`` (n, 2).
    ``ts_s`` is the update period (s); ``u_limit_rad`` the per-axis saturation (rad).
    ``notes`` lists design remarks (e.g. the paper's LQR sign typo) for reports.
    """

    name: str
    ac: np.ndarray
    bc: np.ndarray
    cc: np.ndarray
    dc: np.ndarray
    aw: np.ndarray
    ts_s: float
    u_limit_rad: float
    notes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        n = self.ac.shape[0]
        shapes = {"ac": (n, n), "bc": (n, N_CONTROLLER_INPUTS), "cc": (2, n),
                  "dc": (2, N_CONTROLLER_INPUTS), "aw": (n, 2)}
        for key, shape in shapes.items():
            arr = getattr(self, key)
            if arr.shape != shape:
                raise ValueError(f"{self.name}: {key} has shape {arr.shape}, expected {shape}")
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"{self.name}: {key} has non-finite entries")
            arr.setflags(write=False)

    @property
    def n_states(self) -> int:
        """Number of controller states."""
        return int(self.ac.shape[0])

    def kernel_arrays(self) -> tuple[np.ndarray, ...]:
        """(ac, bc, cc, dc, aw) as contiguous float64 arrays (n >= 1: a zero dummy state is
        added for a static controller so the kernel never sees empty arrays)."""
        ac, bc, cc, dc, aw = self.ac, self.bc, self.cc, self.dc, self.aw
        if self.n_states == 0:
            ac, bc = np.zeros((1, 1)), np.zeros((1, N_CONTROLLER_INPUTS))
            cc, aw = np.zeros((2, 1)), np.zeros((1, 2))
        return tuple(np.ascontiguousarray(a, dtype=np.float64) for a in (ac, bc, cc, dc, aw))


def null_controller(ts_s: float, u_limit_rad: float) -> DiscreteController:
    """A controller that always commands zero (open loop: the FGS off)."""
    z = np.zeros
    return DiscreteController("off", z((0, 0)), z((0, N_CONTROLLER_INPUTS)), z((2, 0)),
                              z((2, N_CONTROLLER_INPUTS)), z((0, 2)), ts_s, u_limit_rad)
