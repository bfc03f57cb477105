"""Schema of the ``sensors:`` section of a model file: focal-plane star cameras and gyro.

Datasheet units in the YAML (px, arcsec/px, Hz, s, deg/sqrt(h), deg/h); the sensor models
convert with ``fgs_verify.units``.
"""

from __future__ import annotations

from pydantic import Field, model_validator

from .base import StrictModel, per_axis, ranged
from ..units import (
    arw_deg_per_sqrt_h_to_arcsec_per_sqrt_s,
    deg_per_h_to_arcsec_per_s,
    rrw_deg_per_h_per_sqrt_h_to_arcsec_per_s_per_sqrt_s,
)


FrameRate = ranged(1.0, 1000.0, "Hz", "FSC frame rate")


class FscCamera(StrictModel):
    """One focal-plane star camera: its name (telemetry column prefix) and centroid noise."""

    name: str = Field(min_length=1, pattern=r"^[A-Za-z][A-Za-z0-9_]*$")
    centroid_noise_arcsec: ranged(0.0, 100.0, "arcsec", "centroid noise std per axis")


class FscSpec(StrictModel):
    """Focal-plane star cameras sharing one frame schedule (same trigger, same true centroid).

    Frame period T is drawn i.i.d. from a Beta distribution scaled to
    [1/max_rate_hz, 1/min_rate_hz] whose mean is 1/mean_rate_hz (so frames/second -> mean_rate_hz);
    ``period_concentration`` = alpha + beta sets how peaked it is. min = mean = max gives a
    fixed rate. Each frame integrates the centroid over ``exposure_s`` from its start, is
    delivered ``latency_s`` after the exposure ends, and is quantised to ``quantum_px``.
    """

    pixel_scale_arcsec_per_px: ranged(1e-3, 100.0, "arcsec/px", "FSC pixel scale")
    quantum_px: ranged(1e-6, 10.0, "px", "centroid quantisation step")
    mean_rate_hz: FrameRate
    min_rate_hz: FrameRate
    max_rate_hz: FrameRate
    period_concentration: ranged(0.01, 1.0e6, "", "alpha + beta of the period's Beta "
                                 "distribution") = 8.0
    exposure_s: ranged(1e-6, 1.0, "s", "exposure time of one frame")
    latency_s: ranged(0.0, 1.0, "s", "exposure end to delivery")
    cameras: list[FscCamera] = Field(min_length=1, max_length=8)

    @property
    def quantum_arcsec(self) -> float:
        """Quantisation step, arcsec (quantum_px * pixel scale)."""
        return self.quantum_px * self.pixel_scale_arcsec_per_px

    @property
    def effective_delay_s(self) -> float:
        """Delay of a delivered frame behind the true centroid: exposure/2 + latency, s."""
        return 0.5 * self.exposure_s + self.latency_s

    @property
    def n_cameras(self) -> int:
        return len(self.cameras)

    @model_validator(mode="after")
    def _check(self) -> FscSpec:
        if not self.min_rate_hz <= self.mean_rate_hz <= self.max_rate_hz:
            raise ValueError(f"need min_rate_hz <= mean_rate_hz <= max_rate_hz, got "
                             f"{self.min_rate_hz} / {self.mean_rate_hz} / {self.max_rate_hz} Hz")
        fixed = self.min_rate_hz == self.max_rate_hz
        if not fixed and self.mean_rate_hz in (self.min_rate_hz, self.max_rate_hz):
            raise ValueError("mean_rate_hz must lie strictly between min_rate_hz and "
                             "max_rate_hz (or set all three equal for a fixed rate)")
        if self.exposure_s > 1.0 / self.max_rate_hz + 1e-12:
            raise ValueError(f"exposure_s = {self.exposure_s} s is longer than the shortest "
                             f"frame period 1/max_rate_hz = {1.0 / self.max_rate_hz:.6g} s")
        names = [c.name for c in self.cameras]
        if len(set(n.lower() for n in names)) != len(names):
            raise ValueError(f"camera names must be unique (case-insensitive): {names}")
        if any(n.lower() == "gyro" for n in names):
            raise ValueError("'gyro' is reserved for the gyro; rename the camera")
        return self


BiasPerAxis = per_axis("BiasPerAxis", ranged(-3600.0, 3600.0, "deg/h", "initial gyro bias"),
                       "Initial gyro bias per focal-plane axis, deg/h.", __name__)


class GyroSpec(StrictModel):
    """Rate gyro projected to the focal-plane axes (x, y).

    measured = true + bias + white noise (ARW). bias = initial_bias + first-order Gauss-Markov
    (std bias_instability, correlation time bias_correlation_time_s) + rate random walk.
    """

    rate_hz: ranged(1.0, 1.0e4, "Hz", "gyro sample rate")
    arw_deg_per_sqrt_h: ranged(0.0, 10.0, "deg/sqrt(h)", "angle random walk")
    bias_instability_deg_per_h: ranged(0.0, 1000.0, "deg/h", "Gauss-Markov bias std") = 0.0
    bias_correlation_time_s: ranged(1.0, 1.0e6, "s", "bias correlation time") = 300.0
    rate_random_walk_deg_per_h_per_sqrt_h: ranged(0.0, 100.0, "deg/h/sqrt(h)",
                                                  "rate random walk") = 0.0
    initial_bias_deg_per_h: BiasPerAxis = BiasPerAxis(x=0.0, y=0.0)

    @property
    def arw_arcsec_per_sqrt_s(self) -> float:
        return arw_deg_per_sqrt_h_to_arcsec_per_sqrt_s(self.arw_deg_per_sqrt_h)

    @property
    def bias_instability_arcsec_per_s(self) -> float:
        return deg_per_h_to_arcsec_per_s(self.bias_instability_deg_per_h)

    @property
    def rate_random_walk_arcsec_per_s_per_sqrt_s(self) -> float:
        """RRW: deg/h/sqrt(h) -> arcsec/s/sqrt(s)."""
        return rrw_deg_per_h_per_sqrt_h_to_arcsec_per_s_per_sqrt_s(
            self.rate_random_walk_deg_per_h_per_sqrt_h)

    @property
    def initial_bias_arcsec_per_s(self) -> tuple[float, float]:
        return (deg_per_h_to_arcsec_per_s(self.initial_bias_deg_per_h.x),
                deg_per_h_to_arcsec_per_s(self.initial_bias_deg_per_h.y))


class SensorsSpec(StrictModel):
    """The FGS feedback sensors."""

    fsc: FscSpec
    gyro: GyroSpec


__all__ = ["BiasPerAxis", "FscCamera", "FscSpec", "GyroSpec", "SensorsSpec"]
