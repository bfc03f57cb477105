"""Optical performance of a telescope model: the contract the verification layer calls.

Every function takes the model's :class:`~fgs_verify.spec.telescope.TelescopeSpec`.

PSF choices (see :mod:`fgs_verify.optics.psf` for the method):

- A band is sampled at ``telescope.psf.wavelength_samples`` evenly spaced wavelengths,
  edges included. ``statistic="worst"``: the worst monochromatic value over those
  wavelengths (largest FWHM, lowest Strehl). ``statistic="band_average"``: the value of the
  polychromatic band PSF, the flux-weighted mean of the *unit-energy* monochromatic PSFs
  (trapezoid weights x a flat photon spectrum, times the mirrors x filter throughput when
  ``telescope.psf.spectral_weighting == "throughput"``).
- The static WFE is ``telescope.static_wfe_rms_nm`` (worst field point: the PSF is taken
  as uniform over the FOV) combined in quadrature with the gravity-sag placeholder at the
  elevation (``elevation_deg=None``: the sag reference elevation, i.e. no sag).
- Strehl = PSF(0) / PSF_diffraction(0) (peak ratio, same band weights).
  ``include_jitter=False`` is the OTA reading of GB-OTA-060 (static WFE only);
  ``include_jitter=True`` includes the LOS jitter.
- GB-OTA-010's *thermal* behaviour through the night is **not covered** by this model:
  only the elevation dependence through the gravity-sag placeholder is.

Results are cached (:func:`functools.lru_cache`) on hashable primitives, so repeated calls
with the same inputs cost nothing and are bit-identical.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np

from ..spec.telescope import TelescopeSpec
from . import fov as _fov
from . import throughput as _tp
from .psf import RadialPsf, band_wavelengths_nm, monochromatic_psf, trapezoid_weights

Statistic = Literal["worst", "band_average"]
_STATISTICS = ("worst", "band_average")

#: What GB-OTA-010 needs but the model does not provide.
NOT_COVERED = ("thermal behaviour of the OTA through the night at float (no thermal model); "
               "gravity sag is a placeholder parameter (telescope.gravity_sag)")


# ----------------------------------------------------------------------------- cached core

@lru_cache(maxsize=8192)
def _mono(aperture_m: float, eps: float, wfe_nm: float, ell_m: float, wavelength_nm: float,
          jitter_arcsec: float) -> RadialPsf:
    return monochromatic_psf(aperture_m, eps, wavelength_nm, jitter_arcsec, wfe_nm, ell_m)


@lru_cache(maxsize=8192)
def _mono_fwhm(aperture_m: float, eps: float, wfe_nm: float, ell_m: float,
               wavelength_nm: float, jitter_arcsec: float) -> float:
    return _mono(aperture_m, eps, wfe_nm, ell_m, wavelength_nm, jitter_arcsec).fwhm_arcsec()


@lru_cache(maxsize=4096)
def _band(aperture_m: float, eps: float, wfe_nm: float, ell_m: float,
          wavelengths_nm: tuple[float, ...], weights: tuple[float, ...],
          jitter_arcsec: float) -> RadialPsf:
    psfs = [_mono(aperture_m, eps, wfe_nm, ell_m, w, jitter_arcsec) for w in wavelengths_nm]
    return RadialPsf.mix(psfs, np.asarray(weights))


@lru_cache(maxsize=4096)
def _band_fwhm(*key) -> float:
    return _band(*key).fwhm_arcsec()


# ----------------------------------------------------------------------------- helpers

def gravity_sag_wfe_rms_nm(telescope: TelescopeSpec, elevation_deg: float) -> float:
    """Placeholder gravity-sag WFE at ``elevation_deg`` (nm RMS), see ``GravitySag``."""
    g = telescope.gravity_sag
    return g.wfe_rms_nm_per_unit_cos * abs(math.cos(math.radians(elevation_deg))
                                           - math.cos(math.radians(g.reference_elevation_deg)))


def total_wfe_rms_nm(telescope: TelescopeSpec, elevation_deg: float | None = None) -> float:
    """Static WFE (+) gravity sag at ``elevation_deg`` (None: reference elevation), nm RMS."""
    if elevation_deg is None:
        return float(telescope.static_wfe_rms_nm)
    if not 0.0 <= elevation_deg <= 90.0:
        raise ValueError(f"elevation_deg must be within 0-90 deg, got {elevation_deg}")
    return math.hypot(telescope.static_wfe_rms_nm, gravity_sag_wfe_rms_nm(telescope, elevation_deg))


def with_aperture(telescope: TelescopeSpec, aperture_m: float) -> TelescopeSpec:
    """A copy of ``telescope`` with another aperture (e.g. the quoted 1.30 m alternative)."""
    if not aperture_m > 0.0:
        raise ValueError(f"aperture_m must be > 0, got {aperture_m}")
    return telescope.model_copy(update={"aperture_diameter_m": float(aperture_m)})


def _check(band_nm, jitter_rms_arcsec: float, statistic: str) -> tuple[float, float]:
    lo, hi = float(band_nm[0]), float(band_nm[1])
    if not (0.0 < lo <= hi):
        raise ValueError(f"band_nm must be (low_nm, high_nm) with 0 < low <= high, got {band_nm}")
    if not (jitter_rms_arcsec >= 0.0 and math.isfinite(jitter_rms_arcsec)):
        raise ValueError(f"jitter_rms_arcsec must be finite and >= 0, got {jitter_rms_arcsec}")
    if statistic not in _STATISTICS:
        raise ValueError(f"statistic must be one of {_STATISTICS}, got {statistic!r}")
    return lo, hi


def band_samples(telescope: TelescopeSpec, band_nm) -> tuple[tuple[float, ...],
                                                           tuple[float, ...]]:
    """(wavelengths_nm, normalised spectral weights) used for ``band_nm``."""
    wl = band_wavelengths_nm((float(band_nm[0]), float(band_nm[1])),
                             telescope.psf.wavelength_samples)
    w = trapezoid_weights(wl)
    if telescope.psf.spectral_weighting == "throughput":
        w = w * _tp.system_throughput(telescope, wl, include_detector_qe=False)
    w = w / w.sum()
    return tuple(float(x) for x in wl), tuple(float(x) for x in w)


def _optics_key(telescope: TelescopeSpec, elevation_deg: float | None, wfe: bool = True):
    return (float(telescope.aperture_diameter_m), float(telescope.obscuration_ratio),
            total_wfe_rms_nm(telescope, elevation_deg) if wfe else 0.0,
            float(telescope.wfe_correlation_length_m))


# ----------------------------------------------------------------------------- contract

def band_fwhm_arcsec(telescope: TelescopeSpec, band_nm: tuple[float, float],
                     jitter_rms_arcsec: float, statistic: Statistic = "worst", *,
                     elevation_deg: float | None = None, include_wfe: bool = True) -> float:
    """PSF FWHM over ``band_nm`` (nm) with per-axis Gaussian jitter ``jitter_rms_arcsec``, arcsec.

    ``statistic``: ``worst`` (largest monochromatic FWHM in the band) or ``band_average``
    (FWHM of the polychromatic band PSF). ``include_wfe=False`` gives diffraction (+ jitter)
    only. Measured on the PSF profile (half-maximum crossing).
    """
    _check(band_nm, jitter_rms_arcsec, statistic)
    key = _optics_key(telescope, elevation_deg, include_wfe)
    wl, w = band_samples(telescope, band_nm)
    if statistic == "worst":
        return max(_mono_fwhm(*key, x, float(jitter_rms_arcsec)) for x in wl)
    return _band_fwhm(*key, wl, w, float(jitter_rms_arcsec))


def strehl_ratio(telescope: TelescopeSpec, band_nm: tuple[float, float],
                 jitter_rms_arcsec: float, include_jitter: bool,
                 statistic: Statistic = "worst", *, elevation_deg: float | None = None) -> float:
    """Strehl ratio over ``band_nm`` from the PSF peak ratio (dimensionless, 0..1).

    ``include_jitter=False``: static WFE only (jitter ignored); ``True``: WFE and jitter.
    ``statistic``: ``worst`` (lowest monochromatic Strehl) or ``band_average`` (peak ratio of
    the polychromatic PSFs).
    """
    _check(band_nm, jitter_rms_arcsec, statistic)
    key = _optics_key(telescope, elevation_deg)
    ref_key = key[:2] + (0.0, key[3])
    sig = float(jitter_rms_arcsec) if include_jitter else 0.0
    wl, w = band_samples(telescope, band_nm)
    if statistic == "worst":
        return min(_mono(*key, x, sig).peak / _mono(*ref_key, x, 0.0).peak for x in wl)
    return _band(*key, wl, w, sig).peak / _band(*ref_key, wl, w, 0.0).peak


def field_of_view_deg2(telescope: TelescopeSpec) -> float:
    """Active science-camera FOV, deg^2 (GB-OTA-020); see :mod:`fgs_verify.optics.fov`."""
    return _fov.field_of_view_deg2(telescope)


def wavelength_coverage_nm(telescope: TelescopeSpec, *,
                           min_relative_response: float = _tp.DEFAULT_MIN_RELATIVE_RESPONSE,
                           include_detector_qe: bool | None = None) -> tuple[float, float]:
    """Spectral coverage (low_nm, high_nm), GB-OTA-030: where the end-to-end response is at
    least ``min_relative_response`` x its peak (see
    :func:`fgs_verify.optics.throughput.spectral_coverage`)."""
    return _tp.wavelength_coverage_nm(telescope, min_relative_response=min_relative_response,
                                      include_detector_qe=include_detector_qe)


def min_throughput(telescope: TelescopeSpec, band_nm: tuple[float, float],
                   include_detector_qe: bool) -> float:
    """Lowest end-to-end throughput over ``band_nm`` (GB-OTA-070); mirrors x filter [x QE]."""
    return _tp.min_throughput_in_band(telescope, band_nm, include_detector_qe)[0]


@dataclass(frozen=True)
class ElevationImageQuality:
    """Image quality at one elevation (GB-OTA-010); ``not_covered`` lists what is missing."""

    elevation_deg: float
    band_nm: tuple[float, float]
    wfe_rms_nm: float
    fwhm_arcsec: float
    strehl_static: float
    strehl_with_jitter: float
    not_covered: str = NOT_COVERED


def image_quality_at_elevation(telescope: TelescopeSpec, band_nm: tuple[float, float],
                               jitter_rms_arcsec: float, elevation_deg: float,
                               statistic: Statistic = "worst") -> ElevationImageQuality:
    """FWHM (arcsec) and Strehl (static and with jitter) at ``elevation_deg`` (deg).

    Only the gravity-sag placeholder depends on elevation here (0 nm by default); the
    thermal part of GB-OTA-010 is **not covered** and must be reported as such.
    """
    return ElevationImageQuality(
        elevation_deg=float(elevation_deg), band_nm=(float(band_nm[0]), float(band_nm[1])),
        wfe_rms_nm=total_wfe_rms_nm(telescope, elevation_deg),
        fwhm_arcsec=band_fwhm_arcsec(telescope, band_nm, jitter_rms_arcsec, statistic,
                                     elevation_deg=elevation_deg),
        strehl_static=strehl_ratio(telescope, band_nm, jitter_rms_arcsec, False, statistic,
                                   elevation_deg=elevation_deg),
        strehl_with_jitter=strehl_ratio(telescope, band_nm, jitter_rms_arcsec, True, statistic,
                                        elevation_deg=elevation_deg))


__all__ = [
    "NOT_COVERED",
    "ElevationImageQuality",
    "Statistic",
    "band_fwhm_arcsec",
    "band_samples",
    "field_of_view_deg2",
    "gravity_sag_wfe_rms_nm",
    "image_quality_at_elevation",
    "min_throughput",
    "strehl_ratio",
    "total_wfe_rms_nm",
    "wavelength_coverage_nm",
    "with_aperture",
]
