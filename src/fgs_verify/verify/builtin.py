"""The shipped metrics: simulation metrics (``fgs_verify.sim.api``) and optics metrics
(``fgs_verify.optics.performance``), both imported lazily when a metric is computed.

While an API or a model section is missing the metric raises
:class:`~fgs_verify.verify.metrics.MetricUnavailable`, so the case is ``not_run`` with that
reason; no value is ever made up.
"""

from __future__ import annotations

import importlib
import itertools
from collections.abc import Callable
from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from .. import units
from ..spec.base import FiniteFloat, PositiveFloat, StrictModel
from .metrics import (Metric, MetricInconclusive, MetricInput, MetricRegistry,
                      MetricUnavailable, NoConditions)
from .schema import POINTING_METRIC

Axis = Literal["x", "y", "both-max"]
Band = Annotated[list[Annotated[float, Field(gt=0.0, allow_inf_nan=False)]],
                 Field(min_length=2, max_length=2)]


def _check_band(v: list[float]) -> list[float]:
    if v[0] >= v[1]:
        raise ValueError(f"band_nm must be [low, high] with low < high, got {v}")
    return v


class LosConditions(StrictModel):
    """``axis``: x, y, or both-max (the larger of the two axes; "in both axes").
    ``min_window_s``: the criterion needs an evaluation window at least this long, s."""

    axis: Axis = "both-max"
    min_window_s: PositiveFloat | None = None


class AxisConditions(StrictModel):
    """``axis``: x, y, or both-max (the larger of the two axes)."""

    axis: Axis = "both-max"


class JitterSource(StrictModel):
    """Where the LOS jitter (per-axis Gaussian sigma) comes from.

    ``allocation``: a stated budget value (``value``, e.g. ``"20 mas"``); ``simulation``: the
    run's FGS residual std (``axis``: x, y or both-max, the conservative choice).
    """

    source: Literal["allocation", "simulation"]
    value: str | None = None
    axis: Axis = "both-max"

    @model_validator(mode="after")
    def _value_for_allocation(self):
        if self.source == "allocation":
            if self.value is None:
                raise ValueError("jitter.source 'allocation' needs jitter.value, e.g. '20 mas'")
            try:
                units.convert(units.parse_quantity(self.value), "arcsec")
            except ValueError as exc:
                raise ValueError(f"jitter.value: {exc}") from None
        return self


class BandConditions(StrictModel):
    """``band_nm``: [low, high] wavelength band, nm."""

    band_nm: Band

    @field_validator("band_nm")
    @classmethod
    def _band(cls, v: list[float]) -> list[float]:
        return _check_band(v)


class PsfConditions(BandConditions):
    """PSF over ``band_nm``; ``statistic``: worst (largest FWHM in the band) or band_average
    (flux-weighted band PSF); ``jitter``: see :class:`JitterSource`."""

    statistic: Literal["worst", "band_average"] = "worst"
    jitter: JitterSource


class StrehlConditions(BandConditions):
    """Strehl ratio over ``band_nm``; ``include_jitter`` False: static WFE only (the OTA);
    True: times the LOS-jitter Strehl with ``jitter``."""

    statistic: Literal["worst", "band_average"] = "worst"
    include_jitter: bool
    jitter: JitterSource | None = None

    @model_validator(mode="after")
    def _jitter_when_included(self):
        if self.include_jitter and self.jitter is None:
            raise ValueError("include_jitter: true needs a 'jitter' source")
        return self


class ThroughputConditions(BandConditions):
    """Minimum throughput over ``band_nm``; ``include_detector_qe``: multiply by the science
    detector's QE (True) or mirrors/filters only (False). No default: the case must choose."""

    include_detector_qe: bool


class CoverageConditions(StrictModel):
    """Spectral coverage (GB-OTA-030): where the end-to-end response is at least
    ``min_relative_response`` x its peak; ``include_detector_qe``: the response counts the
    science detector's QE (True: the observatory's response to photo-electrons) or mirrors
    and filters only (False). See :func:`fgs_verify.optics.throughput.spectral_coverage`."""

    min_relative_response: Annotated[float, Field(gt=0.0, le=1.0)] = 0.1
    include_detector_qe: bool = True


class ThermalConditions(StrictModel):
    """``night_duration_h``: length of the night at float to cover, h."""

    night_duration_h: PositiveFloat = 10.0
    ambient_swing_k: FiniteFloat | None = None


# --- access to the other packages' APIs ------------------------------------------------------

def _telescope(inp: MetricInput):
    spec = inp.model.spec
    tel = getattr(spec, "telescope", None)
    if tel is None:
        raise MetricUnavailable(f"model {spec.name!r} has no 'telescope' section "
                                "(optical design not specified yet)")
    return tel


def _optics_function(name: str):
    try:
        module = importlib.import_module("fgs_verify.optics.performance")
        return getattr(module, name)
    except (ImportError, AttributeError) as exc:
        raise MetricUnavailable(f"optics API fgs_verify.optics.performance.{name} is not "
                                f"available ({type(exc).__name__}: {exc})") from None


def _sim_metric(inp: MetricInput, key: str) -> float:
    if inp.sim is None:
        raise MetricUnavailable("no simulation result for this run")
    metrics = getattr(inp.sim, "metrics", None) or {}
    if key not in metrics:
        raise MetricUnavailable(f"the simulation does not report metric {key!r} "
                                f"(reported: {', '.join(sorted(metrics)) or 'none'})")
    return float(metrics[key])


def _axis_metric(inp: MetricInput, stem: str, axis: str) -> float:
    if axis == "both-max":
        return max(_sim_metric(inp, f"{stem}_x"), _sim_metric(inp, f"{stem}_y"))
    return _sim_metric(inp, f"{stem}_{axis}")


def _check_window(inp: MetricInput, conditions) -> None:
    need = getattr(conditions, "min_window_s", None)
    if need is not None:
        got = _sim_metric(inp, "exposure_window_s")
        if got + 1e-9 < need:
            raise MetricInconclusive(f"evaluation window {got:g} s is shorter than the "
                                     f"{need:g} s the criterion requires")


def _jitter_arcsec(inp: MetricInput, jitter: JitterSource | None) -> float:
    if jitter is None:
        return 0.0
    if jitter.source == "allocation":
        return units.convert(units.parse_quantity(jitter.value), "arcsec")
    return units.mas_to_arcsec(_axis_metric(inp, "residual_std_mas", jitter.axis))


def _elevation(inp: MetricInput) -> dict:
    """``elevation_deg`` keyword for the optics API when the run has an elevation."""
    return {} if inp.elevation_deg is None else {"elevation_deg": float(inp.elevation_deg)}


def _jitter_needs_sim(jitter: JitterSource | None) -> bool:
    return jitter is not None and jitter.source == "simulation"


# --- metric functions -----------------------------------------------------------------------

def _los_std(inp: MetricInput) -> float:
    _check_window(inp, inp.conditions)
    return _axis_metric(inp, "residual_std_mas", inp.conditions.axis)


def _los_rms(inp: MetricInput) -> float:
    _check_window(inp, inp.conditions)
    return _axis_metric(inp, "residual_rms_mas", inp.conditions.axis)


def _los_p2v(inp: MetricInput) -> float:
    _check_window(inp, inp.conditions)
    return _axis_metric(inp, "residual_p2v_mas", inp.conditions.axis)


def _pointing_worst(inp: MetricInput) -> float:
    """The run's worst window of the criterion's pointing index, mas."""
    if inp.windows is None:
        raise MetricUnavailable("no pointing index values for this run (the criterion needs "
                                "index and window_s)")
    if len(inp.windows) == 0:
        raise MetricInconclusive("no complete window of the index in this run")
    return units.arcsec_to_mas(float(max(inp.windows)))


def _max_command(inp: MetricInput) -> float:
    return _axis_metric(inp, "max_command_mrad", inp.conditions.axis)


def _psf_fwhm(inp: MetricInput) -> float:
    c = inp.conditions
    tel = _telescope(inp)
    fn = _optics_function("band_fwhm_arcsec")
    return float(fn(tel, (c.band_nm[0], c.band_nm[1]), _jitter_arcsec(inp, c.jitter),
                    c.statistic, **_elevation(inp)))


def _strehl(inp: MetricInput) -> float:
    c = inp.conditions
    tel = _telescope(inp)
    fn = _optics_function("strehl_ratio")
    jitter = _jitter_arcsec(inp, c.jitter) if c.include_jitter else 0.0
    return float(fn(tel, (c.band_nm[0], c.band_nm[1]), jitter, c.include_jitter, c.statistic,
                    **_elevation(inp)))


def _fov(inp: MetricInput) -> float:
    return float(_optics_function("field_of_view_deg2")(_telescope(inp)))


def _coverage(inp: MetricInput) -> tuple[float, float]:
    c = inp.conditions
    return _optics_function("wavelength_coverage_nm")(
        _telescope(inp), min_relative_response=c.min_relative_response,
        include_detector_qe=c.include_detector_qe)


def _wl_min(inp: MetricInput) -> float:
    return float(_coverage(inp)[0])


def _wl_max(inp: MetricInput) -> float:
    return float(_coverage(inp)[1])


def _throughput(inp: MetricInput) -> float:
    c = inp.conditions
    fn = _optics_function("min_throughput")
    return float(fn(_telescope(inp), (c.band_nm[0], c.band_nm[1]), c.include_detector_qe))


def _thermal(inp: MetricInput) -> float:
    tel = _telescope(inp)
    model = getattr(tel, "thermal", None)
    if model is None:
        raise MetricUnavailable("no thermal model of the OTA over a night at float exists in "
                                f"model {inp.model.spec.name!r} (Phase A: not analysed); "
                                "this part of the requirement is not covered")
    fn = _optics_function("thermal_wfe_drift_nm")
    return float(fn(tel, inp.conditions.night_duration_h))


#: Sample points of the evidence curves across a band.
CURVE_POINTS = 16


def _band_curve(inp: MetricInput, value_at: Callable[[tuple[float, float]], float],
                title: str) -> dict:
    """``value_at`` on narrow sub-bands across the case's band: a curve versus wavelength."""
    lo, hi = inp.conditions.band_nm
    edges = [lo + (hi - lo) * k / CURVE_POINTS for k in range(CURVE_POINTS + 1)]
    x, y = [], []
    for a, b in itertools.pairwise(edges):
        x.append(0.5 * (a + b))
        y.append(float(value_at((a, b))))
    return {"title": title, "x_label": "wavelength, nm (sub-band centre)", "x": x, "y": y}


def _psf_curve(inp: MetricInput) -> dict:
    c, tel = inp.conditions, _telescope(inp)
    fn = _optics_function("band_fwhm_arcsec")
    jit = _jitter_arcsec(inp, c.jitter)
    curve = _band_curve(inp, lambda band: fn(tel, band, jit, "worst", **_elevation(inp)),
                        f"PSF FWHM across the band (jitter {jit * 1e3:.3g} mas per axis)")
    ref = _band_curve(inp, lambda band: fn(tel, band, 0.0, "worst", **_elevation(inp)), "")
    return {**curve, "y_ref": ref["y"], "ref_label": "same optics without jitter"}


def _strehl_curve(inp: MetricInput) -> dict:
    c, tel = inp.conditions, _telescope(inp)
    fn = _optics_function("strehl_ratio")
    jit = _jitter_arcsec(inp, c.jitter) if c.include_jitter else 0.0
    what = f"with {jit * 1e3:.3g} mas jitter" if c.include_jitter else "static WFE only"
    return _band_curve(inp, lambda band: fn(tel, band, jit, c.include_jitter, "worst",
                                            **_elevation(inp)),
                       f"Strehl ratio across the band ({what})")


def _throughput_curve(inp: MetricInput) -> dict:
    c, tel = inp.conditions, _telescope(inp)
    fn = _optics_function("min_throughput")
    what = "with detector QE" if c.include_detector_qe else "mirrors and filters"
    return _band_curve(inp, lambda band: fn(tel, band, c.include_detector_qe),
                       f"Throughput across the band ({what})")


def _sim_always(_c) -> bool:
    return True


def _never_sim(_c) -> bool:
    return False


def default_registry() -> MetricRegistry:
    """The shipped metrics (a new registry object on every call)."""
    sim_std = "Simulation metric from fgs_verify.sim.api (SimResult.metrics)."
    return MetricRegistry([
        Metric("los_residual_std", "mas",
               "LOS residual std about its mean over the exposure window, per axis (the "
               "paper's figure of merit). " + sim_std, _los_std, LosConditions, _sim_always),
        Metric("los_residual_rms", "mas",
               "LOS residual RMS about the target over the exposure window. " + sim_std,
               _los_rms, LosConditions, _sim_always),
        Metric("los_residual_p2v", "mas",
               "LOS residual peak-to-valley over the exposure window. " + sim_std,
               _los_p2v, LosConditions, _sim_always),
        Metric(POINTING_METRIC, "mas",
               "ECSS pointing error index stated by the criterion (index, window_s, "
               "placement, axis): APE, MPE, RPE, PDE on the LOS residual, AKE, MKE, RKE, KDE "
               "on the estimation error, per window; a run's value is its worst window, and "
               "with probability/confidence the verdict counts windows and runs "
               "(ECSS-E-ST-60-10C). " + sim_std, _pointing_worst, NoConditions, _sim_always),
        Metric("exposure_window", "s",
               "Length of the evaluation (exposure) window after the settling time. " + sim_std,
               lambda inp: _sim_metric(inp, "exposure_window_s"), NoConditions, _sim_always),
        Metric("max_command", "mrad",
               "Largest |FSM command| over the run, per axis. " + sim_std,
               _max_command, AxisConditions, _sim_always),
        Metric("saturated_fraction", "",
               "Fraction (0..1) of controller updates with any axis saturated. " + sim_std,
               lambda inp: _sim_metric(inp, "saturated_fraction"), NoConditions, _sim_always),
        Metric("field_rotation_std", "arcsec",
               "Std of the field rotation about the boresight (not corrected by the FSM). "
               + sim_std, lambda inp: _sim_metric(inp, "field_rotation_std_arcsec"),
               NoConditions, _sim_always),
        Metric("psf_fwhm", "arcsec",
               "PSF FWHM over a band (diffraction of the telescope's aperture convolved with "
               "the LOS jitter), from fgs_verify.optics.performance.band_fwhm_arcsec.",
               _psf_fwhm, PsfConditions, lambda c: _jitter_needs_sim(c.jitter), _psf_curve),
        Metric("strehl_ratio", "",
               "Strehl ratio over a band (static WFE, optionally times the jitter Strehl), "
               "from fgs_verify.optics.performance.strehl_ratio.",
               _strehl, StrehlConditions,
               lambda c: c.include_jitter and _jitter_needs_sim(c.jitter), _strehl_curve),
        Metric("field_of_view", "deg2",
               "Science camera active field of view on the sky, from "
               "fgs_verify.optics.performance.field_of_view_deg2.", _fov),
        Metric("wavelength_min", "nm",
               "Short-wavelength end of the spectral coverage (the end-to-end response at "
               "least min_relative_response x its peak), from "
               "fgs_verify.optics.performance.wavelength_coverage_nm.", _wl_min,
               CoverageConditions),
        Metric("wavelength_max", "nm",
               "Long-wavelength end of the spectral coverage (the end-to-end response at "
               "least min_relative_response x its peak), from "
               "fgs_verify.optics.performance.wavelength_coverage_nm.", _wl_max,
               CoverageConditions),
        Metric("throughput_min", "",
               "Minimum optical throughput (0..1) over a band, from "
               "fgs_verify.optics.performance.min_throughput.", _throughput,
               ThroughputConditions, _never_sim, _throughput_curve),
        Metric("thermal_wfe_drift", "nm",
               "Wavefront-error drift of the OTA over a night at float (needs a thermal model "
               "in the telescope section).", _thermal, ThermalConditions),
    ])
