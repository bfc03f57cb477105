"""Schema of the ``disturbance:`` section of a model file: the synthetic balloon jitter.

The jitter source is defined in gondola axes (yaw, pitch, roll) as a sum of independent,
stationary components (narrowband lines, a drift, a broadband floor). Component amplitudes are
*relative* weights; the absolute level is set by ``target_rms_arcsec``: the per-axis focal-plane
standard deviation (FGS off) over ``calibration_window_s`` at ``default_elevation_deg``. The
generator (``fgs_verify.disturbance.jitter``) derives two gains from it, one for pitch (the
elevation axis) and one common to yaw and roll (the cross-elevation axis), so at any other
elevation the focal-plane RMS changes the way the projection (domain-notes §7.3) says.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from .base import StrictModel, per_axis, ranged

ElevationDeg = ranged(0.0, 90.0, "deg", "telescope elevation", lo_open=True, hi_open=True)
Weight = ranged(0.0, 1.0e6, "", "relative RMS weight")
TargetRms = per_axis("TargetRms", ranged(1e-6, 600.0, "arcsec", "focal-plane jitter std "
                                         "(FGS off)"),
                     "Per-axis focal-plane jitter std with the FGS off, arcsec.", __name__)


class GondolaWeights(StrictModel):
    """Relative RMS weight of one component on each gondola axis (dimensionless, >= 0)."""

    yaw: Weight = 0.0
    pitch: Weight = 0.0
    roll: Weight = 0.0

    def as_tuple(self) -> tuple[float, float, float]:
        """(yaw, pitch, roll)."""
        return (self.yaw, self.pitch, self.roll)


class JitterLine(StrictModel):
    """A narrowband line: a 2nd-order resonator (band-pass, -3 dB width f/Q) driven by noise."""

    name: str = Field(min_length=1)
    frequency_hz: ranged(1e-3, 100.0, "Hz", "line centre frequency")
    quality_factor: ranged(0.5, 1000.0, "", "quality factor Q (centre frequency / -3 dB width)")
    weight: GondolaWeights


class DriftSpec(StrictModel):
    """Slow drift: white noise through a first-order low-pass (PSD ~ 1/f^2 above corner_hz)."""

    corner_hz: ranged(1e-4, 10.0, "Hz", "low-pass corner frequency")
    weight: GondolaWeights


class BroadbandSpec(StrictModel):
    """Broadband floor: white noise through a 2nd-order Butterworth low-pass at bandwidth_hz."""

    bandwidth_hz: ranged(1e-3, 100.0, "Hz", "Butterworth bandwidth")
    weight: GondolaWeights


class DisturbanceSpec(StrictModel):
    """Synthetic residual telescope attitude jitter (FGS off), see module docstring."""

    default_elevation_deg: ElevationDeg
    calibration_elevation_deg: ElevationDeg | None = Field(
        default=None, description="elevation at which target_rms_arcsec holds, deg, within "
                                  "(0, 90); None: default_elevation_deg")
    target_rms_arcsec: TargetRms
    calibration_window_s: ranged(1.0, 3600.0, "s", "window of the target std") = 300.0
    rms_normalisation: Literal["expected", "exact"] = "expected"
    focal_plane_axes: Literal["x_el_y_xel", "x_xel_y_el"] = Field(
        default="x_el_y_xel",
        description="x_el_y_xel: focal-plane x = elevation (-pitch), y = cross-elevation "
                    "(yaw-aligned, the paper's reading); x_xel_y_el: the swap")
    lines: list[JitterLine] = Field(default_factory=list)
    drift: DriftSpec | None = None
    broadband: BroadbandSpec | None = None

    @property
    def calibration_elevation(self) -> float:
        """Elevation (deg) at which ``target_rms_arcsec`` holds."""
        if self.calibration_elevation_deg is None:
            return self.default_elevation_deg
        return self.calibration_elevation_deg

    @model_validator(mode="after")
    def _check(self) -> DisturbanceSpec:
        names = [ln.name for ln in self.lines]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"duplicate line name(s) {', '.join(dup)}; names must be unique")
        comps = [ln.weight for ln in self.lines]
        comps += [c.weight for c in (self.drift, self.broadband) if c is not None]
        if not any(w.pitch > 0 for w in comps):
            raise ValueError("no component has a pitch weight > 0, so the elevation axis cannot "
                             "be scaled to target_rms_arcsec; give one a pitch weight")
        if not any(w.yaw > 0 or w.roll > 0 for w in comps):
            raise ValueError("no component has a yaw or roll weight > 0, so the "
                             "cross-elevation axis cannot be scaled to target_rms_arcsec")
        return self


__all__ = ["BroadbandSpec", "DisturbanceSpec", "DriftSpec", "GondolaWeights", "JitterLine"]
