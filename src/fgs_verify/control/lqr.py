"""LQR with integral action (LQI) on the ZOH FSM model, designed with python-control.

Design model at the controller period ``Ts`` (exact ZOH of the 4-state FSM, ``C`` with the
LOS sensitivities), augmented with the integral of the centroid error
``z_{k+1} = z_k + Ts C x_k`` (arcsec·s):

::

    x_a = [theta, theta_dot, phi, phi_dot, z_x, z_y]
    A_a = [[Ad, 0], [Ts C, I]],  B_a = [[Bd], [0]]
    K   = control.dlqr(A_a, B_a, Q, R)[0]          u = -K x_a

**Sign.** python-control, like every textbook, returns ``K = (R + BᵀSB)⁻¹BᵀSA`` (discrete;
``K = +R⁻¹BᵀS`` continuous) for ``u = -Kx``. The paper prints ``K = -R⁻¹BᵀS`` *and*
``u = -Kx``: taken together that is positive feedback and unstable, a sign typo. This module
uses the correct sign; :data:`SIGN_NOTE` is reported as a model warning.

Weights (see :class:`~fgs_verify.spec.control.LqrControlSpec`) are given in image-plane
units and mapped to the design state: ``c = J theta`` (arcsec), ``ċ = J theta_dot``,
``v = J u``.
"""

from __future__ import annotations

import numpy as np

from ..errors import BuildError
from ..plant.fsm import DiscreteFsm
from ..spec.control import LqrControlSpec
from . import cache
from .discrete import N_CONTROLLER_INPUTS, DiscreteController

SIGN_NOTE = ("paper's LQR gain K = -R^-1 B^T S combined with u = -K x is a sign typo "
             "(positive feedback); the standard K = +R^-1 B^T S (python-control) is used")


def augmented_model(dfsm: DiscreteFsm) -> tuple[np.ndarray, np.ndarray]:
    """(A_a (6, 6), B_a (6, 2)) of the integral-augmented discrete FSM model."""
    n = dfsm.ad.shape[0]
    a = np.zeros((n + 2, n + 2))
    a[:n, :n] = dfsm.ad
    a[n:, :n] = dfsm.dt_s * dfsm.c
    a[n:, n:] = np.eye(2)
    b = np.zeros((n + 2, 2))
    b[:n] = dfsm.bd
    return a, b


def lqr_weights(spec: LqrControlSpec, jacobian_arcsec_per_rad: tuple[float, float]
                ) -> tuple[np.ndarray, np.ndarray]:
    """(Q (6, 6), R (2, 2)) in design-state units from the image-plane weights."""
    jx, jy = jacobian_arcsec_per_rad
    q = np.diag([spec.q_centroid_per_arcsec2.x * jx**2, spec.q_rate_s2_per_arcsec2.x * jx**2,
                 spec.q_centroid_per_arcsec2.y * jy**2, spec.q_rate_s2_per_arcsec2.y * jy**2,
                 spec.q_integral_per_arcsec2_s2.x, spec.q_integral_per_arcsec2_s2.y])
    r = np.diag([spec.r_per_arcsec2.x * jx**2, spec.r_per_arcsec2.y * jy**2])
    return q, r


def dlqr_gain(a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray,
              *, use_cache: bool = True) -> np.ndarray:
    """``control.dlqr(a, b, q, r)`` gain K (u = -K x), cached on disk by its inputs."""
    key = cache.design_key(a, b, q, r)
    if use_cache:
        hit = cache.load(key)
        if hit is not None and "k" in hit:
            return hit["k"]
    import control as ct  # slow import (~1.8 s): only on a cache miss

    try:
        k, _, _ = ct.dlqr(a, b, q, r)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
        # scipy's balancing of the symplectic pencil can make the QZ reordering fail for a
        # plain plant (found at FSM omega 625 / 687 rad/s, zeta 0.51 / 0.83): solve once
        # more without it, and keep that gain only if it verifiably solves the DARE
        k = unbalanced_dlqr_gain(a, b, q, r)
        if k is None:
            raise BuildError(f"LQR design failed for this plant and these weights "
                             f"({str(exc).splitlines()[0]}); check control.lqr and the FSM / "
                             "LOS layout (the LOS sensitivity J scales the weights)") from None
    k = np.asarray(k, dtype=np.float64)
    if not np.all(np.isfinite(k)):
        raise BuildError("LQR design gave a non-finite gain; check control.lqr and the FSM / "
                         "LOS layout")
    if use_cache:
        cache.store(key, k=k)
    return k


#: Largest relative residual of the Riccati equation a fallback solution may leave.
DARE_RESIDUAL_TOL = 1e-6


def unbalanced_dlqr_gain(a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray
                         ) -> np.ndarray | None:
    """The LQR gain K (u = -K x) from ``scipy.linalg.solve_discrete_are(balanced=False)``, or
    None unless P solves ``A'PA - P - A'PB (R + B'PB)^-1 B'PA + Q = 0`` to
    :data:`DARE_RESIDUAL_TOL` (relative to |P|) and A - BK is stable (spectral radius < 1)."""
    import scipy.linalg

    try:
        p = scipy.linalg.solve_discrete_are(a, b, q, r, balanced=False)
        k = np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError):
        return None
    residual = a.T @ p @ a - p - a.T @ p @ b @ k + q
    scale = max(float(np.abs(p).max()), 1e-300)
    if not (np.all(np.isfinite(k)) and float(np.abs(residual).max()) <= DARE_RESIDUAL_TOL * scale
            and float(np.abs(np.linalg.eigvals(a - b @ k)).max()) < 1.0):
        return None
    return np.asarray(k, dtype=np.float64)


def design_lqr(spec: LqrControlSpec, dfsm: DiscreteFsm,
               jacobian_arcsec_per_rad: tuple[float, float], *,
               use_cache: bool = True) -> DiscreteController:
    """Compile the LQI law; ``dfsm`` must be discretised at the controller period."""
    a, b = augmented_model(dfsm)
    q, r = lqr_weights(spec, jacobian_arcsec_per_rad)
    k = dlqr_gain(a, b, q, r, use_cache=use_cache)
    kx, kz = k[:, :4], k[:, 4:]
    ts = dfsm.dt_s
    bc = np.zeros((2, N_CONTROLLER_INPUTS))
    bc[:, :2] = ts * np.eye(2)
    dc = np.zeros((2, N_CONTROLLER_INPUTS))
    dc[:, 2:] = -kx
    # back-calculation: bleed the integral so that -Kz dz = (Ts/Tt)(u_sat - u)
    aw = -np.linalg.solve(kz, np.eye(2)) * (ts / spec.anti_windup_tracking_s)
    return DiscreteController("lqr", np.eye(2), bc, -kz, dc, aw, ts, dfsm.command_limit_rad,
                              (SIGN_NOTE,))
