"""Small-angle projection of gondola attitude errors onto the telescope line of sight.

Closed form of domain-notes §7.3. Frame: x forward-horizontal, y left, z up; boresight
b = (cos E, 0, sin E) at elevation E. Small rotations roll phi (about x), pitch theta (about y),
yaw psi (about z) move the boresight by delta_b = omega x b, giving::

    cross-elevation  d_xel = psi cos E - phi sin E
    elevation        d_el  = -theta
    field rotation   d_rot = psi sin E + phi cos E     (about the boresight)

Sign convention of the focal-plane output: it is the LOS pointing error in sky arcsec (the
star image moves by the same sky angle on the focal plane; any detector sign flip belongs to
the detector mapping, not here). ``focal_plane_axes`` maps (d_el, d_xel) to (x, y).
"""

from __future__ import annotations

import math

import numpy as np

from ..units import deg_to_rad

#: Names accepted for ``focal_plane_axes`` and the (x, y) they mean.
AXIS_MAPS = {"x_el_y_xel": ("el", "xel"), "x_xel_y_el": ("xel", "el")}


def projection_matrix(elevation_deg: float, focal_plane_axes: str = "x_el_y_xel") -> np.ndarray:
    """(3, 3) matrix M with [x, y, rot]^T = M @ [yaw, pitch, roll]^T (all arcsec)."""
    if focal_plane_axes not in AXIS_MAPS:
        raise ValueError(f"focal_plane_axes must be one of {sorted(AXIS_MAPS)}, "
                         f"got {focal_plane_axes!r}")
    e = deg_to_rad(float(elevation_deg))
    c, s = math.cos(e), math.sin(e)
    rows = {"xel": [c, 0.0, -s], "el": [0.0, -1.0, 0.0]}
    ax_x, ax_y = AXIS_MAPS[focal_plane_axes]
    return np.array([rows[ax_x], rows[ax_y], [s, 0.0, c]])


def project_gondola(gondola_arcsec: np.ndarray, elevation_deg: float,
                    focal_plane_axes: str = "x_el_y_xel") -> tuple[np.ndarray, np.ndarray]:
    """Project gondola errors (N, 3) [yaw, pitch, roll] arcsec to the focal plane.

    Returns ``(focal_plane_arcsec (N, 2) [x, y], field_rotation_arcsec (N,))``. Works the same
    for rates (arcsec/s), the map being linear.
    """
    g = np.asarray(gondola_arcsec, dtype=float)
    if g.ndim != 2 or g.shape[1] != 3:
        raise ValueError(f"gondola_arcsec must have shape (N, 3), got {g.shape}")
    out = g @ projection_matrix(elevation_deg, focal_plane_axes).T
    return np.ascontiguousarray(out[:, :2]), np.ascontiguousarray(out[:, 2])
