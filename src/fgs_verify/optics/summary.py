"""Flat dictionaries of the optics figures for the CLI and the report (JSON-ready)."""

from __future__ import annotations

import math

from ..spec.telescope import TelescopeSpec
from ..units import ARCSEC_PER_RAD, nm_to_m
from . import fov as _fov
from . import performance as perf
from . import throughput as _tp
from .psf import GAUSS_FWHM_PER_SIGMA
from .strehl import extended_marechal_strehl, jitter_strehl_approx


def psf_summary(telescope: TelescopeSpec, band_nm: tuple[float, float],
                jitter_rms_arcsec: float, statistic: perf.Statistic = "worst",
                elevation_deg: float | None = None) -> dict:
    """PSF figures for one band (or one wavelength when low == high).

    Keys (angles in arcsec): ``fwhm_arcsec`` (with WFE and jitter), ``fwhm_static_arcsec``
    (no jitter), ``fwhm_diffraction_arcsec``, ``fwhm_worst_arcsec`` and
    ``fwhm_band_average_arcsec`` (both band readings, with jitter), ``strehl`` (with
    jitter), ``strehl_static``,
    the cross-checks ``strehl_extended_marechal`` (WFE only, shortest wavelength) and
    ``strehl_approx_product`` (extended Marechal x the jitter approximation), and
    ``fwhm_quadrature_approx_arcsec`` (sqrt(FWHM_d^2 + (2.3548 sigma)^2), for reference only),
    ``lambda_over_d_arcsec`` at the band's long edge.
    """
    lo, hi = float(band_nm[0]), float(band_nm[1])
    j = float(jitter_rms_arcsec)
    wfe = perf.total_wfe_rms_nm(telescope, elevation_deg)
    fwhm_d = perf.band_fwhm_arcsec(telescope, (lo, hi), 0.0, statistic, include_wfe=False,
                                   elevation_deg=elevation_deg)
    s_wfe = extended_marechal_strehl(wfe, lo)
    return {
        "aperture_m": telescope.aperture_diameter_m,
        "obscuration": telescope.obscuration_ratio,
        "obscuration_reading": telescope.central_obscuration.reading,
        "band_nm": [lo, hi],
        "statistic": statistic,
        "jitter_rms_arcsec": j,
        "elevation_deg": elevation_deg,
        "wfe_rms_nm": wfe,
        "wfe_correlation_length_m": telescope.wfe_correlation_length_m,
        "lambda_over_d_arcsec": nm_to_m(hi) / telescope.aperture_diameter_m * ARCSEC_PER_RAD,
        "fwhm_arcsec": perf.band_fwhm_arcsec(telescope, (lo, hi), j, statistic,
                                             elevation_deg=elevation_deg),
        "fwhm_static_arcsec": perf.band_fwhm_arcsec(telescope, (lo, hi), 0.0, statistic,
                                                    elevation_deg=elevation_deg),
        "fwhm_diffraction_arcsec": fwhm_d,
        # both band readings of GB-OTA-050, whatever ``statistic`` selects (equal at one
        # wavelength): the worst monochromatic FWHM and the band PSF's FWHM
        "fwhm_worst_arcsec": perf.band_fwhm_arcsec(telescope, (lo, hi), j, "worst",
                                                   elevation_deg=elevation_deg),
        "fwhm_band_average_arcsec": perf.band_fwhm_arcsec(telescope, (lo, hi), j,
                                                          "band_average",
                                                          elevation_deg=elevation_deg),
        "fwhm_quadrature_approx_arcsec": math.hypot(fwhm_d, GAUSS_FWHM_PER_SIGMA * j),
        "strehl": perf.strehl_ratio(telescope, (lo, hi), j, True, statistic,
                                    elevation_deg=elevation_deg),
        "strehl_static": perf.strehl_ratio(telescope, (lo, hi), j, False, statistic,
                                           elevation_deg=elevation_deg),
        "strehl_extended_marechal": s_wfe,
        "strehl_approx_product": s_wfe * jitter_strehl_approx(j, telescope.aperture_diameter_m,
                                                              lo),
    }


def telescope_summary(telescope: TelescopeSpec, jitter_rms_arcsec: float = 0.03) -> dict:
    """FOV, plate scale, coverage, throughput minima and the elevation sweep (20/40/60 deg)."""
    band = tuple(float(x) for x in telescope.design_band_nm)
    t_no_qe, wl_no_qe = _tp.min_throughput_in_band(telescope, band, False)
    out = {
        "aperture_m": telescope.aperture_diameter_m,
        "aperture_alternatives_m": list(telescope.aperture_alternatives_m),
        "obscuration": telescope.obscuration_ratio,
        "mirror_count": telescope.mirror_count,
        "focal_length_m": telescope.focal_length_m,
        "plate_scale_arcsec_per_px": _fov.plate_scale_arcsec_per_px(telescope),
        "pixel_count": _fov.pixel_count(telescope),
        "field_of_view_deg2": perf.field_of_view_deg2(telescope),
        "wavelength_coverage_nm": list(perf.wavelength_coverage_nm(telescope)),
        "coverage_min_relative_response": _tp.DEFAULT_MIN_RELATIVE_RESPONSE,
        "coverage_includes_qe": telescope.detector_qe is not None,
        "design_band_nm": list(band),
        "min_throughput": t_no_qe,
        "min_throughput_wavelength_nm": wl_no_qe,
        "min_throughput_with_qe": None,
        "min_throughput_with_qe_wavelength_nm": None,
        "elevation_sweep": [],
        "not_covered": perf.NOT_COVERED,
        "assumptions": [a.model_dump() for a in telescope.assumptions],
    }
    if telescope.detector_qe is not None:
        t_qe, wl_qe = _tp.min_throughput_in_band(telescope, band, True)
        out["min_throughput_with_qe"], out["min_throughput_with_qe_wavelength_nm"] = t_qe, wl_qe
    lo_e, hi_e = telescope.elevation_range_deg
    for e in (lo_e, 0.5 * (lo_e + hi_e), hi_e):
        for b in telescope.fwhm_benchmarks:
            q = perf.image_quality_at_elevation(telescope, tuple(b.band_nm), jitter_rms_arcsec, e)
            out["elevation_sweep"].append({
                "elevation_deg": e, "band_nm": list(q.band_nm), "wfe_rms_nm": q.wfe_rms_nm,
                "fwhm_arcsec": q.fwhm_arcsec, "fwhm_limit_arcsec": b.fwhm_max_arcsec,
                "strehl_static": q.strehl_static, "strehl_with_jitter": q.strehl_with_jitter})
    return out


__all__ = ["psf_summary", "telescope_summary"]
