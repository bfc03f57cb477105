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

from pydantic import Field, SerializationInfo, model_serializer, model_validator

from .base import StrictModel, per_axis, ranged

ElevationDeg = ranged(0.0, 90.0, "deg", "telescope elevation", lo_open=True, hi_open=True)
Weight = ranged(0.0, 1.0e6, "", "relative RMS weight")
TargetRms = per_axis("TargetRms", ranged(1e-6, 600.0, "arcsec", "focal-plane jitter std "
                                         "(FGS off)"),
                     "Per-axis focal-plane jitter std with the FGS off, arcsec.", __name__)


class _GondolaAxes(StrictModel):
    """A value per gondola axis (``yaw``, ``pitch``, ``roll`` fields of the subclass)."""

    def as_tuple(self) -> tuple[float, float, float]:
        """(yaw, pitch, roll)."""
        return (self.yaw, self.pitch, self.roll)


class GondolaWeights(_GondolaAxes):
    """Relative RMS weight of one component on each gondola axis (dimensionless, >= 0)."""

    yaw: Weight = 0.0
    pitch: Weight = 0.0
    roll: Weight = 0.0


Amplitude = ranged(0.0, 600.0, "arcsec", "amplitude on a gondola axis")


class GondolaAmplitude(_GondolaAxes):
    """An absolute amplitude on each gondola axis, arcsec (>= 0); all 0: inactive."""

    yaw: Amplitude = 0.0
    pitch: Amplitude = 0.0
    roll: Amplitude = 0.0

    @property
    def active(self) -> bool:
        """True when any axis has a non-zero amplitude."""
        return any(v > 0 for v in self.as_tuple())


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


class ExtraLine(StrictModel):
    """A line added to the calibrated spectrum: the same resonator as :class:`JitterLine`,
    with an absolute stationary RMS per gondola axis instead of a relative weight."""

    name: str = Field(min_length=1)
    frequency_hz: ranged(1e-3, 100.0, "Hz", "line centre frequency")
    quality_factor: ranged(0.5, 1000.0, "", "quality factor Q (centre frequency / -3 dB width)")
    rms_arcsec: GondolaAmplitude = Field(default_factory=GondolaAmplitude)

    @property
    def active(self) -> bool:
        return self.rms_arcsec.active


class TransientSpec(StrictModel):
    """A deterministic event on the gondola axes, starting at ``start_s`` (run time).

    ``pendulation_kick``: ``A e^{-(t-t0)/tau} sin(2 pi f (t-t0))`` for t >= t0, with f the
    centre frequency of the line named by ``line`` (a mode of ``lines``) and tau = ``decay_s``
    or, when absent, that line's ``Q / (pi f)`` (the envelope of a resonance of quality Q);
    ``amplitude_arcsec`` is A, the envelope at the kick. ``gust``: the 1-cosine pulse
    ``(A/2)(1 - cos(2 pi (t-t0)/T))`` on [t0, t0 + T], T = ``duration_s``, peak A.
    """

    kind: Literal["pendulation_kick", "gust"]
    name: str = Field(min_length=1)
    start_s: ranged(0.0, 1.0e5, "s", "start time in the run")
    amplitude_arcsec: GondolaAmplitude = Field(default_factory=GondolaAmplitude)
    line: str | None = Field(default=None, description="pendulation_kick: the line (of "
                                                       "'lines') whose mode is kicked")
    decay_s: ranged(0.01, 1.0e5, "s", "pendulation_kick: e-folding time of the envelope; "
                                      "absent: Q / (pi f) of the line") | None = None
    duration_s: ranged(0.5, 3600.0, "s", "gust: length of the 1-cosine pulse") | None = None

    @property
    def active(self) -> bool:
        return self.amplitude_arcsec.active

    @model_validator(mode="after")
    def _check(self) -> TransientSpec:
        if self.kind == "pendulation_kick":
            if self.line is None:
                raise ValueError("a pendulation_kick needs 'line': the name of the line in "
                                 "'lines' whose mode it kicks")
            if self.duration_s is not None:
                raise ValueError("'duration_s' is for a gust; a pendulation_kick decays "
                                 "('decay_s', or its line's Q)")
        else:
            if self.duration_s is None:
                raise ValueError("a gust needs 'duration_s' (s, the 1-cosine pulse length)")
            if self.line is not None or self.decay_s is not None:
                raise ValueError("'line' and 'decay_s' are for a pendulation_kick, not a gust")
        return self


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
    amplitude_scale: ranged(0.0, 100.0, "", "factor on the calibrated source (its target std "
                                          "is amplitude_scale x target_rms_arcsec)") = 1.0
    extra_lines: list[ExtraLine] = Field(default_factory=list)
    transients: list[TransientSpec] = Field(default_factory=list)

    def line_named(self, name: str) -> JitterLine:
        """The line of ``lines`` called ``name`` (KeyError when there is none)."""
        for ln in self.lines:
            if ln.name == name:
                return ln
        raise KeyError(name)

    @model_serializer(mode="wrap")
    def _omit_inactive(self, handler, info: SerializationInfo):
        # JSON (content digests, run keys): an inactive varied disturbance is no disturbance
        data = handler(self)
        if not info.mode_is_json() or not isinstance(data, dict):
            return data
        if self.amplitude_scale == 1.0:
            data.pop("amplitude_scale", None)
        for key, items in (("extra_lines", self.extra_lines), ("transients", self.transients)):
            if key not in data:
                continue
            kept = [d for d, item in zip(data[key], items, strict=True) if item.active]
            if kept:
                data[key] = kept
            else:
                data.pop(key)
        return data

    @property
    def calibration_elevation(self) -> float:
        """Elevation (deg) at which ``target_rms_arcsec`` holds."""
        if self.calibration_elevation_deg is None:
            return self.default_elevation_deg
        return self.calibration_elevation_deg

    @model_validator(mode="after")
    def _check(self) -> DisturbanceSpec:
        names = [ln.name for ln in self.lines] + [ln.name for ln in self.extra_lines]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"duplicate line name(s) {', '.join(dup)}; names of lines and "
                             "extra_lines must be unique")
        events = [t.name for t in self.transients]
        dup = sorted({n for n in events if events.count(n) > 1})
        if dup:
            raise ValueError(f"duplicate transient name(s) {', '.join(dup)}")
        known = [ln.name for ln in self.lines]
        for t in self.transients:
            if t.line is not None and t.line not in known:
                raise ValueError(f"transient {t.name!r} kicks line {t.line!r}, which is not in "
                                 f"'lines' (valid: {', '.join(known) or 'none'})")
        comps = [ln.weight for ln in self.lines]
        comps += [c.weight for c in (self.drift, self.broadband) if c is not None]
        if not any(w.pitch > 0 for w in comps):
            raise ValueError("no component has a pitch weight > 0, so the elevation axis cannot "
                             "be scaled to target_rms_arcsec; give one a pitch weight")
        if not any(w.yaw > 0 or w.roll > 0 for w in comps):
            raise ValueError("no component has a yaw or roll weight > 0, so the "
                             "cross-elevation axis cannot be scaled to target_rms_arcsec")
        return self


__all__ = ["BroadbandSpec", "DisturbanceSpec", "DriftSpec", "ExtraLine", "GondolaAmplitude",
           "GondolaWeights", "JitterLine", "TransientSpec"]
