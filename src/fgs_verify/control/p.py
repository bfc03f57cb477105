"""SuperBIT's flown proportional law, ``phi_k = K_fgs e_k`` (paper, "P Control").

The FSC sees the *residual* centroid (it sits downstream of the FSM), so read literally the
law leaves 1/(1+K) of the jitter (``law: direct``). ``law: accumulate`` reads it as the
incremental update the flight code must have used, ``v_k = v_{k-1} - K e_k``, i.e. a pure
integrator in the loop (domain-notes §6.5). Both are available; the model YAML picks one.
"""

from __future__ import annotations

import numpy as np

from ..spec.control import PControlSpec
from .discrete import N_CONTROLLER_INPUTS, DiscreteController


def design_p(spec: PControlSpec, jacobian_arcsec_per_rad: tuple[float, float], ts_s: float,
             u_limit_rad: float) -> DiscreteController:
    """Compile the P law for update period ``ts_s`` (s); gains are loop-normalised."""
    g = np.array([spec.loop_gain.x / jacobian_arcsec_per_rad[0],
                  spec.loop_gain.y / jacobian_arcsec_per_rad[1]])  # rad per arcsec
    dc = np.zeros((2, N_CONTROLLER_INPUTS))
    dc[:, :2] = -np.diag(g)
    if spec.law == "direct":
        z = np.zeros
        return DiscreteController("p", z((0, 0)), z((0, N_CONTROLLER_INPUTS)), z((2, 0)), dc,
                                  z((0, 2)), ts_s, u_limit_rad, ("P law read literally: "
                                  "v = -K e on the residual (law: direct)",))
    # xc = previous (saturated) command: u = xc - g e ; xc' = xc - g e + (u_sat - u) = u_sat
    bc = np.zeros((2, N_CONTROLLER_INPUTS))
    bc[:, :2] = -np.diag(g)
    return DiscreteController("p", np.eye(2), bc, np.eye(2), dc, np.eye(2), ts_s, u_limit_rad,
                              ("P law accumulates on the residual: v_k = v_(k-1) - K e_k "
                               "(law: accumulate)",))
