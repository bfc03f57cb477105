"""Schema of the ``los`` section: the FGS optical layout for the LOS ray trace."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from .base import StrictModel, ranged, vector3

MountAngle = ranged(-360.0, 360.0, "deg", "mounting angle")
#: A point of the FGS layout, m: it fits in a telescope.
Point = vector3(-100.0, 100.0, "m", "coordinate")


class MountAngles(StrictModel):
    """Mounting angles in degrees: normal = Rx(alpha)·Ry(beta)·z; detector axes also Rz(gamma)."""

    alpha: MountAngle = 0.0
    beta: MountAngle = 0.0
    gamma: MountAngle = 0.0


class SurfaceSpec(StrictModel):
    """One surface on the LOS path, in the order the chief ray meets it."""

    name: str = Field(min_length=1)
    kind: Literal["mirror", "detector"]
    controlled: bool = Field(False, description="true for the FSM: control angles act on it")
    point_m: Point
    mount_deg: MountAngles = MountAngles()


class ChiefRay(StrictModel):
    """The incoming chief ray: a point on it (m) and its direction."""

    origin_m: Point
    direction: vector3(-1.0e3, 1.0e3, "", "direction component (any length > 0)")

    @model_validator(mode="after")
    def _direction_not_zero(self) -> ChiefRay:
        if sum(c * c for c in self.direction) < 1e-12:
            raise ValueError(f"direction {self.direction} has (almost) zero length; give a "
                             "vector along the incoming chief ray, e.g. [0, 0, -1]")
        return self


class PlateScale(StrictModel):
    """Sky angle per metre on the FSC detector plane.

    ``reading: paper_table`` uses the ratio of the paper's two forms of J
    (13141 "/rad ÷ 0.337915 m/rad = 38 888 "/m, i.e. f_eff = 5.304 m);
    ``reading: focal_length`` uses 206265/f with ``focal_length_m`` (5.5 m in the
    collaboration's code, 37 503 "/m). The difference is 3.6 %.
    """

    reading: Literal["paper_table", "focal_length"]
    paper_table_arcsec_per_m: ranged(100.0, 1.0e8, "arcsec/m", "FSC plate scale")
    focal_length_m: ranged(1.0e-3, 1.0e3, "m", "FSC effective focal length")


class LosSpec(StrictModel):
    """Optical layout: chief ray, surfaces (exactly one controlled mirror, detector last)."""

    chief_ray: ChiefRay
    surfaces: list[SurfaceSpec] = Field(min_length=2)
    plate_scale: PlateScale
    jacobian_step_rad: ranged(1e-12, 1e-3, "rad", "finite-difference step of the Jacobian") = 1e-7
    nonlinearity_grid_points: ranged(3, 101, "points", "grid points per axis of the "
                                     "nonlinearity map", integer=True) = 21

    @model_validator(mode="after")
    def _check_order(self) -> LosSpec:
        kinds = [s.kind for s in self.surfaces]
        if kinds[-1] != "detector" or kinds.count("detector") != 1:
            raise ValueError("the last surface must be the (only) detector")
        if sum(s.controlled for s in self.surfaces) != 1:
            raise ValueError("exactly one surface must be 'controlled: true' (the FSM)")
        if any(s.controlled and s.kind != "mirror" for s in self.surfaces):
            raise ValueError("the controlled surface must be a mirror")
        return self
