"""Discrete PID per axis: backward-Euler integral, filtered derivative, back-calculation.

Per axis, with loop-normalised gains and ``J`` the LOS sensitivity ("/rad):

::

    I_k  = I_{k-1} + Ts e_k                          integral of the error (arcsec·s)
    f_k  = a f_{k-1} + (1 - a) e_k,  a = Tf/(Tf+Ts)  first-order filtered error
    D_k  = (e_k - f_k)/Tf = (e_k - f_{k-1})/(Tf+Ts)  = backward Euler of s/(Tf s + 1)
    u_k  = -(kp e_k + ki I_k + kd D_k) / J           rad
    I   += -(J Ts / (ki Tt)) (u_sat - u)             back-calculation anti-windup

Controller state ``xc = [I_x, I_y, f_x, f_y]`` holding ``I_{k-1}`` and ``f_{k-1}``.
"""

from __future__ import annotations

import numpy as np

from ..spec.control import PidControlSpec
from .discrete import N_CONTROLLER_INPUTS, DiscreteController


def design_pid(spec: PidControlSpec, jacobian_arcsec_per_rad: tuple[float, float], ts_s: float,
               u_limit_rad: float) -> DiscreteController:
    """Compile two independent PIDs (x, y) for update period ``ts_s`` (s)."""
    tf, tt = spec.derivative_filter_s, spec.anti_windup_tracking_s
    a = tf / (tf + ts_s)
    ac = np.zeros((4, 4))
    bc = np.zeros((4, N_CONTROLLER_INPUTS))
    cc = np.zeros((2, 4))
    dc = np.zeros((2, N_CONTROLLER_INPUTS))
    aw = np.zeros((4, 2))
    for i, axis in enumerate("xy"):
        j = jacobian_arcsec_per_rad[i]
        kp, ki, kd = (getattr(spec.kp, axis), getattr(spec.ki_per_s, axis),
                      getattr(spec.kd_s, axis))
        ac[i, i] = 1.0
        bc[i, i] = ts_s
        ac[2 + i, 2 + i] = a
        bc[2 + i, i] = 1.0 - a
        cc[i, i] = -ki / j
        cc[i, 2 + i] = kd / (tf + ts_s) / j
        dc[i, i] = -(kp + ki * ts_s + kd / (tf + ts_s)) / j
        if ki > 0.0:
            aw[i, i] = -j * ts_s / (ki * tt)
    return DiscreteController("pid", ac, bc, cc, dc, aw, ts_s, u_limit_rad)
