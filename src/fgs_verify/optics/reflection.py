"""The REFLECTION step of the LOS ray trace (after Redding & Breckenridge 1991).

The paper's Algorithm 1 is only an image; this is the reconstruction in domain-notes §3.1,
with the *mirror-local* control convention (convention A): the surface orientation is

    R = Rx(alpha) · Ry(beta) · Rx(theta) · Ry(phi)

so the mounting angles (alpha, beta) place the mirror and the control angles (theta, phi)
tip and tilt it about its own local axes. The unit normal is ``n = R · z``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..errors import OpticsGeometryError
from .rotations import rot_x, rot_y

#: |cos(incidence)| below this means the ray grazes the surface (parallel): an error.
PARALLEL_TOLERANCE = 1e-12


class Reflection(NamedTuple):
    """Result of :func:`reflect`: intersection point (m), reflected unit direction, unit normal."""

    point_m: np.ndarray
    direction: np.ndarray
    normal: np.ndarray


def surface_rotation(theta_rad: float, phi_rad: float, alpha_rad: float,
                     beta_rad: float) -> np.ndarray:
    """3x3 orientation ``Rx(alpha) Ry(beta) Rx(theta) Ry(phi)`` of a controlled surface."""
    return rot_x(alpha_rad) @ rot_y(beta_rad) @ rot_x(theta_rad) @ rot_y(phi_rad)


def intersect_plane(plane_point_m: np.ndarray, normal: np.ndarray, ray_point_m: np.ndarray,
                    ray_direction: np.ndarray, surface: str = "surface") -> np.ndarray:
    """Point (m, shape (3,)) where the ray ``ray_point + t·ray_direction`` (t > 0) meets a plane.

    Raises :class:`OpticsGeometryError` when the ray is parallel to the plane, or when the
    plane lies behind the ray's starting point (the surface is missed).
    """
    d = np.asarray(ray_direction, dtype=float)
    d = d / np.linalg.norm(d)
    n = np.asarray(normal, dtype=float)
    denom = float(d @ n)
    if abs(denom) < PARALLEL_TOLERANCE:
        raise OpticsGeometryError(f"ray is parallel to {surface} (direction·normal = {denom:.3e})")
    t = float((np.asarray(plane_point_m, dtype=float) - ray_point_m) @ n) / denom
    if t <= 0.0:
        raise OpticsGeometryError(
            f"ray misses {surface}: the surface lies {abs(t):.4g} m behind the ray start")
    return np.asarray(ray_point_m, dtype=float) + t * d


def reflect(theta_rad: float, phi_rad: float, alpha_rad: float, beta_rad: float,
            p0_m: np.ndarray, pr_m: np.ndarray, ri: np.ndarray,
            surface: str = "mirror") -> Reflection:
    """Reflect a ray off a flat mirror.

    Parameters
    ----------
    theta_rad, phi_rad : control tip / tilt of the surface (rad); 0 for a fixed mirror.
    alpha_rad, beta_rad : mounting angles (rad).
    p0_m : (3,) a point on the mirror surface (its vertex / pivot), m.
    pr_m : (3,) a point on the incoming ray, m.
    ri : (3,) direction of the incoming ray (need not be unit length).

    Returns
    -------
    Reflection(point_m (3,), direction (3,) unit, normal (3,) unit).
    The reflected direction is the Householder image ``(I - 2 n nᵀ) r̂ᵢ``.
    """
    r = np.asarray(ri, dtype=float)
    norm = np.linalg.norm(r)
    if not np.isfinite(norm) or norm == 0.0:
        raise OpticsGeometryError(f"incoming ray direction at {surface} is zero or not finite")
    r = r / norm
    n = surface_rotation(theta_rad, phi_rad, alpha_rad, beta_rad) @ np.array([0.0, 0.0, 1.0])
    psi = intersect_plane(p0_m, n, np.asarray(pr_m, dtype=float), r, surface)
    rr = r - 2.0 * float(r @ n) * n
    return Reflection(psi, rr, n)
