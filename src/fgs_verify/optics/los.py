"""Chained LOS ray trace: FSM angles -> centroid on the FSC image frame, and its Jacobian.

The chief ray is reflected off each mirror in turn (:func:`reflect`), then intersected with
the detector plane. The centroid is the intersection expressed in the detector axes
``e_x = R·x̂``, ``e_y = R·ŷ`` with ``R = Rx(alpha)Ry(beta)Rz(gamma)``, relative to the
point where the chief ray lands with the FSM at (0, 0).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..spec.los import LosSpec
from ..units import ARCSEC_PER_RAD, deg_to_rad
from .reflection import intersect_plane, reflect
from .rotations import rot_x, rot_y, rot_z


@dataclass(frozen=True)
class LosModel:
    """Immutable, built ray-trace model of one FGS layout (see :func:`build_los_model`)."""

    spec: LosSpec

    @property
    def plate_scale_arcsec_per_m(self) -> float:
        """Sky arcsec per metre on the FSC, from the configured reading."""
        ps = self.spec.plate_scale
        if ps.reading == "paper_table":
            return ps.paper_table_arcsec_per_m
        return ARCSEC_PER_RAD / ps.focal_length_m

    def _detector_frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        det = self.spec.surfaces[-1]
        m = det.mount_deg
        rot = rot_x(deg_to_rad(m.alpha)) @ rot_y(deg_to_rad(m.beta)) @ rot_z(deg_to_rad(m.gamma))
        return np.asarray(det.point_m, float), rot[:, 2], rot[:, 0], rot[:, 1]

    def trace(self, theta_rad: float, phi_rad: float) -> np.ndarray:
        """Point (m, shape (3,)) where the chief ray lands on the detector plane."""
        ray = self.spec.chief_ray
        point = np.asarray(ray.origin_m, float)
        direction = np.asarray(ray.direction, float)
        for s in self.spec.surfaces[:-1]:
            th, ph = (theta_rad, phi_rad) if s.controlled else (0.0, 0.0)
            out = reflect(th, ph, deg_to_rad(s.mount_deg.alpha), deg_to_rad(s.mount_deg.beta),
                          np.asarray(s.point_m, float), point, direction, surface=s.name)
            point, direction = out.point_m, out.direction
        p_det, n_det, _, _ = self._detector_frame()
        return intersect_plane(p_det, n_det, point, direction, self.spec.surfaces[-1].name)

    def centroid_m(self, theta_rad: float, phi_rad: float) -> np.ndarray:
        """Nonlinear centroid c(theta, phi) on the image frame, m, shape (2,), c(0,0) = 0."""
        _, _, ex, ey = self._detector_frame()
        rel = self.trace(theta_rad, phi_rad) - self.trace(0.0, 0.0)
        return np.array([rel @ ex, rel @ ey])

    def jacobian_m_per_rad(self) -> np.ndarray:
        """Sensitivity J = ∂c/∂(theta, phi) at (0, 0), m/rad, (2, 2), by central differences."""
        h = self.spec.jacobian_step_rad
        cols = []
        for dq in (np.array([h, 0.0]), np.array([0.0, h])):
            cols.append((self.centroid_m(*dq) - self.centroid_m(*(-dq))) / (2.0 * h))
        return np.column_stack(cols)

    def jacobian_arcsec_per_rad(self) -> np.ndarray:
        """J in sky arcsec per rad of FSM angle: J_m_per_rad × plate scale, (2, 2)."""
        return self.jacobian_m_per_rad() * self.plate_scale_arcsec_per_m

    def nonlinearity(self, range_rad: float) -> Nonlinearity:
        """Largest deviation of c(theta, phi) from J·q on a square grid over ±range_rad."""
        jac = self.jacobian_m_per_rad()
        grid = np.linspace(-range_rad, range_rad, self.spec.nonlinearity_grid_points)
        worst_norm, worst_axis, at = 0.0, np.zeros(2), (0.0, 0.0)
        for th in grid:
            for ph in grid:
                err = self.centroid_m(th, ph) - jac @ np.array([th, ph])
                worst_axis = np.maximum(worst_axis, np.abs(err))
                nrm = float(np.linalg.norm(err))
                if nrm > worst_norm:
                    worst_norm, at = nrm, (float(th), float(ph))
        full_scale = np.abs(jac).sum(axis=1) * range_rad
        return Nonlinearity(max_um=worst_norm * 1e6, max_axis_um=(worst_axis * 1e6).tolist(),
                            at_rad=at, full_scale_fraction=(worst_axis / full_scale).tolist())


@dataclass(frozen=True)
class Nonlinearity:
    """Deviation of the nonlinear map from its linearisation over the FSM range."""

    max_um: float                      # max over the grid of |c - Jq| (2-norm), µm
    max_axis_um: list[float]           # per-axis max |c_i - (Jq)_i|, µm
    at_rad: tuple[float, float]        # (theta, phi) where the 2-norm maximum occurs, rad
    full_scale_fraction: list[float]   # per-axis max error / full-scale centroid travel


def build_los_model(spec: LosSpec) -> LosModel:
    """Build the ray-trace model; checks the layout by tracing the chief ray once."""
    model = LosModel(spec)
    model.trace(0.0, 0.0)
    return model
