"""PSF, FWHM and Strehl of the optics performance model against independent references.

Oracles: the closed-form annular Airy intensity (scipy.special.j1 + brentq, computed here),
the analytic Gaussian (x) Gaussian convolution, a 2-D spatial-domain convolution of the
closed-form image (scipy.ndimage), and the extended Marechal approximation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.ndimage import gaussian_filter
from scipy.optimize import brentq
from scipy.special import j1

from fgs_verify.optics import performance as perf
from fgs_verify.optics.psf import (
    GAUSS_FWHM_PER_SIGMA,
    gaussian_jitter_otf,
    monochromatic_psf,
    psf_from_radial_otf,
    psf_image,
)
from fgs_verify.optics.strehl import extended_marechal_strehl, marechal_strehl
from fgs_verify.spec.telescope import TelescopeSpec

ARCSEC_PER_RAD = 180.0 * 3600.0 / math.pi  # independent of fgs_verify.units on purpose


def lambda_over_d_arcsec(wavelength_nm: float, aperture_m: float) -> float:
    return wavelength_nm * 1e-9 / aperture_m * ARCSEC_PER_RAD


def annular_airy(v, eps):
    """Peak-normalised annular Airy intensity, v = pi D theta / lambda (Born & Wolf)."""
    v = np.asarray(v, dtype=float)
    a = 2.0 * j1(v) / v
    b = eps**2 * 2.0 * j1(eps * v) / (eps * v) if eps > 0 else 0.0
    return ((a - b) / (1.0 - eps**2)) ** 2


def airy_fwhm_factor(eps: float) -> float:
    """FWHM / (lambda/D) = 2 v_half / pi, v_half the first root of I(v) = 1/2."""
    v_half = brentq(lambda v: float(annular_airy(v, eps)) - 0.5, 0.05, 2.5)
    return 2.0 * v_half / math.pi


def make_telescope(**over) -> TelescopeSpec:
    """A small valid telescope spec; keyword arguments override top-level fields."""
    data = {
        "aperture_diameter_m": 1.35,
        "central_obscuration": {"value": 0.3, "reading": "linear"},
        "static_wfe_rms_nm": 0.0,
        "wfe_correlation_length_m": 0.135,
        "elevation_range_deg": [20.0, 60.0],
        "focal_length_m": 15.511,
        "science_camera": {"pixel_pitch_um": 3.76, "format_px": {"x": 9568, "y": 6380},
                           "detector_count": 16},
        "design_band_nm": [300.0, 800.0],
        "coatings": {"al": {"wavelength_nm": [300.0, 800.0], "reflectance": [0.92, 0.86]}},
        "mirrors": [{"name": "M1", "coating": "al"}, {"name": "M2", "coating": "al"}],
        "fwhm_benchmarks": [{"band_nm": [300, 350], "fwhm_max_arcsec": 0.075},
                            {"band_nm": [600, 800], "fwhm_max_arcsec": 0.13}],
    }
    data.update(over)
    return TelescopeSpec.model_validate(data)


# ------------------------------------------------------------------ diffraction vs closed form

@pytest.mark.parametrize("wavelength_nm", [300.0, 550.0, 800.0])
def test_unobscured_fwhm_is_1_029_lambda_over_d(wavelength_nm):
    tel = make_telescope(central_obscuration={"value": 0.0})
    fwhm = perf.band_fwhm_arcsec(tel, (wavelength_nm, wavelength_nm), 0.0, "worst")
    lod = lambda_over_d_arcsec(wavelength_nm, 1.35)
    assert fwhm / lod == pytest.approx(1.029, rel=5e-4)   # the textbook factor (4 digits)
    assert fwhm / lod == pytest.approx(airy_fwhm_factor(0.0), rel=1e-6)


@pytest.mark.parametrize("eps", [0.1, 0.2, 0.3, 0.38, 0.5, 0.6, 0.8])
@pytest.mark.parametrize("wavelength_nm", [300.0, 800.0])
def test_annular_fwhm_matches_closed_form(eps, wavelength_nm):
    psf = monochromatic_psf(1.35, eps, wavelength_nm)
    ref = airy_fwhm_factor(eps) * lambda_over_d_arcsec(wavelength_nm, 1.35)
    assert psf.fwhm_arcsec() == pytest.approx(ref, rel=5e-3)   # the tolerance
    assert psf.fwhm_arcsec() == pytest.approx(ref, rel=1e-6)   # what the quadrature achieves


@pytest.mark.parametrize("eps", [0.0, 0.3, 0.6])
def test_profile_and_peak_match_annular_airy(eps):
    lam, d = 500.0, 1.35
    psf = monochromatic_psf(d, eps, lam)
    lod = lambda_over_d_arcsec(lam, d)
    theta = np.array([0.05, 0.3, 0.61, 1.0, 1.7, 2.9]) * lod
    v = math.pi * theta / lod
    np.testing.assert_allclose(psf.profile(theta) / psf.peak, annular_airy(v, eps), atol=1e-8)
    # unit-energy peak: pi (1 - eps^2) / 4 * (D / lambda)^2, per arcsec^2
    assert psf.peak == pytest.approx(math.pi * (1 - eps**2) / 4 / lod**2, rel=1e-8)


def test_obscuration_area_reading_equals_linear_sqrt():
    lin = make_telescope(central_obscuration={"value": 0.3, "reading": "linear"})
    area = make_telescope(central_obscuration={"value": 0.09, "reading": "area"})
    assert area.obscuration_ratio == pytest.approx(0.3)
    for band in [(300.0, 350.0), (600.0, 800.0)]:
        assert perf.band_fwhm_arcsec(area, band, 0.01, "band_average") == pytest.approx(
            perf.band_fwhm_arcsec(lin, band, 0.01, "band_average"), rel=1e-12)
    wide = make_telescope(central_obscuration={"value": 0.3, "reading": "area"})
    assert wide.obscuration_ratio == pytest.approx(math.sqrt(0.3))
    # a larger linear obscuration narrows the core (closed-form factors decrease with eps)
    assert (perf.band_fwhm_arcsec(wide, (500.0, 500.0), 0.0)
            < perf.band_fwhm_arcsec(lin, (500.0, 500.0), 0.0))


def test_fwhm_scales_inversely_with_aperture():
    tel = make_telescope()
    small = perf.with_aperture(tel, 1.30)
    a = perf.band_fwhm_arcsec(tel, (600.0, 800.0), 0.0, "worst")
    b = perf.band_fwhm_arcsec(small, (600.0, 800.0), 0.0, "worst")
    assert b / a == pytest.approx(1.35 / 1.30, rel=1e-9)


# ------------------------------------------------------------------ jitter convolution

@pytest.mark.parametrize("sigma0, sigma_j", [(0.03, 0.0), (0.03, 0.02), (0.01, 0.05)])
def test_gaussian_convolved_with_gaussian_is_analytic(sigma0, sigma_j):
    f_max = math.sqrt(25.0) / (math.pi * sigma0)  # OTF = exp(-50) there
    x, w = np.polynomial.legendre.leggauss(400)
    f = 0.5 * f_max * (x + 1.0)
    otf = np.exp(-2 * math.pi**2 * sigma0**2 * f**2) * gaussian_jitter_otf(f, sigma_j)
    psf = psf_from_radial_otf(f, 0.5 * f_max * w, otf, scale_arcsec=sigma0)
    s = math.hypot(sigma0, sigma_j)
    assert psf.fwhm_arcsec() == pytest.approx(2 * math.sqrt(2 * math.log(2)) * s, rel=1e-7)
    theta = np.array([0.0, 0.5, 1.0, 2.0]) * s
    analytic = np.exp(-theta**2 / (2 * s**2)) / (2 * math.pi * s**2)  # unit energy
    np.testing.assert_allclose(psf.profile(theta), analytic, rtol=1e-7)


@pytest.mark.parametrize("eps, jitter_in_lod", [(0.0, 0.5), (0.3, 0.3), (0.5, 0.8)])
def test_jitter_psf_matches_2d_spatial_convolution(eps, jitter_in_lod):
    """Independent oracle: closed-form image on a grid convolved with a sampled Gaussian."""
    lam, d = 400.0, 1.35
    lod = lambda_over_d_arcsec(lam, d)
    h = lod / 25.0
    n = 501
    ax = (np.arange(n) - n // 2) * h
    r = np.hypot(ax[:, None], ax[None, :])
    v = np.where(r == 0, 1e-12, math.pi * r / lod)
    img = annular_airy(v, eps)
    sigma = jitter_in_lod * lod
    conv = gaussian_filter(img, sigma / h, mode="constant", truncate=7.0)
    row = conv[n // 2, n // 2:]
    half = 0.5 * row[0]
    k = int(np.flatnonzero(row <= half)[0])
    x_half = (k - 1 + (row[k - 1] - half) / (row[k - 1] - row[k])) * h
    fwhm_oracle = 2 * x_half
    strehl_oracle = conv[n // 2, n // 2] / img[n // 2, n // 2]

    psf = monochromatic_psf(d, eps, lam, jitter_rms_arcsec=sigma)
    ref = monochromatic_psf(d, eps, lam)
    assert psf.fwhm_arcsec() == pytest.approx(fwhm_oracle, rel=3e-3)
    assert psf.peak / ref.peak == pytest.approx(strehl_oracle, rel=3e-3)


def test_large_jitter_fwhm_tends_to_gaussian():
    ratios = [monochromatic_psf(1.35, 0.3, 300.0, jitter_rms_arcsec=s).fwhm_arcsec()
              / (2 * math.sqrt(2 * math.log(2)) * s) for s in (0.3, 1.0, 3.0)]
    assert ratios[0] > ratios[1] > ratios[2] > 1.0   # diffraction always adds a little
    assert ratios[2] == pytest.approx(1.0, abs=2e-3)
    assert GAUSS_FWHM_PER_SIGMA == pytest.approx(2.35482, rel=1e-6)


# ------------------------------------------------------------------ Strehl

@pytest.mark.parametrize("wfe_nm", [5.0, 10.0, 15.0, 20.0])
def test_strehl_matches_extended_marechal_for_small_wfe(wfe_nm):
    # short correlation length: all the scattered light leaves the core (Marechal regime)
    tel = make_telescope(static_wfe_rms_nm=wfe_nm, wfe_correlation_length_m=0.01)
    s = perf.strehl_ratio(tel, (300.0, 300.0), 0.0, include_jitter=False)
    assert s == pytest.approx(extended_marechal_strehl(wfe_nm, 300.0), rel=2e-3)
    assert s == pytest.approx(marechal_strehl(wfe_nm, 300.0), abs=0.02)
    # longer correlation lengths keep more light in the core: Strehl only grows
    tel_long = make_telescope(static_wfe_rms_nm=wfe_nm, wfe_correlation_length_m=0.5)
    assert perf.strehl_ratio(tel_long, (300.0, 300.0), 0.0, False) > s


def test_include_jitter_reading():
    tel = make_telescope(static_wfe_rms_nm=15.0)
    static = perf.strehl_ratio(tel, (300.0, 350.0), 0.03, include_jitter=False)
    with_j = perf.strehl_ratio(tel, (300.0, 350.0), 0.03, include_jitter=True)
    assert static == pytest.approx(perf.strehl_ratio(tel, (300.0, 350.0), 0.0, True))
    assert with_j < static
    # S_tot ~ S_wfe * S_jitter (product rule, exact here for l << D)
    tel0 = make_telescope(static_wfe_rms_nm=15.0, wfe_correlation_length_m=0.005)
    s_w = perf.strehl_ratio(tel0, (300.0, 300.0), 0.0, False)
    s_j = perf.strehl_ratio(make_telescope(), (300.0, 300.0), 0.03, True)
    assert perf.strehl_ratio(tel0, (300.0, 300.0), 0.03, True) == pytest.approx(
        s_w * s_j, rel=2e-3)


@settings(max_examples=25, deadline=None)
@given(sigma=st.floats(0.0, 0.1), dsig=st.floats(0.001, 0.05), wfe=st.floats(0.0, 40.0),
       eps=st.floats(0.0, 0.7))
def test_fwhm_and_strehl_monotonic_in_jitter(sigma, dsig, wfe, eps):
    tel = make_telescope(static_wfe_rms_nm=wfe, central_obscuration={"value": eps})
    band = (350.0, 400.0)
    f1 = perf.band_fwhm_arcsec(tel, band, sigma, "worst")
    f2 = perf.band_fwhm_arcsec(tel, band, sigma + dsig, "worst")
    s1 = perf.strehl_ratio(tel, band, sigma, True)
    s2 = perf.strehl_ratio(tel, band, sigma + dsig, True)
    assert f2 > f1 > 0.0
    assert 0.0 < s2 < s1 <= 1.0 + 1e-12


# ------------------------------------------------------------------ band statistics

def test_band_statistics():
    tel = make_telescope()
    band = (400.0, 600.0)
    lo = perf.band_fwhm_arcsec(tel, (400.0, 400.0), 0.01)
    hi = perf.band_fwhm_arcsec(tel, (600.0, 600.0), 0.01)
    worst = perf.band_fwhm_arcsec(tel, band, 0.01, "worst")
    avg = perf.band_fwhm_arcsec(tel, band, 0.01, "band_average")
    assert worst == hi                      # FWHM grows with wavelength
    assert lo < avg < hi
    s_worst = perf.strehl_ratio(make_telescope(static_wfe_rms_nm=20.0), band, 0.01, True)
    s_avg = perf.strehl_ratio(make_telescope(static_wfe_rms_nm=20.0), band, 0.01, True,
                              "band_average")
    assert s_worst < s_avg < 1.0


def test_throughput_weighting_shifts_band_average_to_bright_end():
    flat = make_telescope()
    weighted = make_telescope(psf={"spectral_weighting": "throughput"})
    # reflectance falls with wavelength, so weighting by it favours the short (narrow) end
    assert (perf.band_fwhm_arcsec(weighted, (300.0, 800.0), 0.0, "band_average")
            < perf.band_fwhm_arcsec(flat, (300.0, 800.0), 0.0, "band_average"))


def test_results_are_deterministic():
    tel = make_telescope(static_wfe_rms_nm=12.0)
    a = perf.band_fwhm_arcsec(tel, (350.0, 400.0), 0.02, "band_average")
    perf._band_fwhm.cache_clear()
    perf._band.cache_clear()
    perf._mono.cache_clear()
    assert perf.band_fwhm_arcsec(tel, (350.0, 400.0), 0.02, "band_average") == a


def test_bad_arguments_raise():
    tel = make_telescope()
    with pytest.raises(ValueError, match="band_nm"):
        perf.band_fwhm_arcsec(tel, (500.0, 400.0), 0.0)
    with pytest.raises(ValueError, match="jitter"):
        perf.band_fwhm_arcsec(tel, (400.0, 500.0), -0.1)
    with pytest.raises(ValueError, match="statistic"):
        perf.strehl_ratio(tel, (400.0, 500.0), 0.0, True, "median")
    with pytest.raises(ValueError, match="obscuration"):
        monochromatic_psf(1.35, 1.0, 500.0)


# ------------------------------------------------------------------ elevation (GB-OTA-010)

def test_elevation_gravity_sag_placeholder():
    tel = make_telescope(static_wfe_rms_nm=10.0)
    q = [perf.image_quality_at_elevation(tel, (300.0, 350.0), 0.02, e) for e in (20, 40, 60)]
    assert q[0].fwhm_arcsec == q[1].fwhm_arcsec == q[2].fwhm_arcsec   # sag 0 by default
    assert "thermal" in q[0].not_covered
    sag = make_telescope(static_wfe_rms_nm=10.0,
                         gravity_sag={"wfe_rms_nm_per_unit_cos": 30.0,
                                      "reference_elevation_deg": 40.0})
    w20 = perf.total_wfe_rms_nm(sag, 20.0)
    expected = math.hypot(10.0, 30.0 * abs(math.cos(math.radians(20)) - math.cos(math.radians(40))))
    assert w20 == pytest.approx(expected, rel=1e-12)
    assert perf.total_wfe_rms_nm(sag, 40.0) == pytest.approx(10.0)
    s20 = perf.image_quality_at_elevation(sag, (300.0, 350.0), 0.0, 20.0).strehl_static
    s40 = perf.image_quality_at_elevation(sag, (300.0, 350.0), 0.0, 40.0).strehl_static
    assert s20 < s40


def test_psf_image_is_centred_and_symmetric():
    psf = monochromatic_psf(1.35, 0.3, 500.0, jitter_rms_arcsec=0.01)
    _, img = psf_image(psf, 0.3, 61)
    assert img.shape == (61, 61)
    assert np.unravel_index(np.argmax(img), img.shape) == (30, 30)
    np.testing.assert_allclose(img, img.T, rtol=1e-12)
    np.testing.assert_allclose(img, img[::-1, :], rtol=1e-12)


@pytest.mark.parametrize("corr_len_m, wfe_nm", [(0.135, 15.0), (0.45, 30.0)])
def test_wfe_model_matches_phase_screen_monte_carlo(corr_len_m, wfe_nm):
    """Independent oracle for the WFE model: seeded Gaussian-correlated phase screens on a
    pupil grid; the on-axis Strehl of one screen is |<exp(i phi)>_pupil|^2, averaged here."""
    d, eps, lam = 1.35, 0.3, 300.0
    n_pupil, n_field = 128, 256
    px_m = d / n_pupil
    y, x = (np.mgrid[:n_pupil, :n_pupil] - (n_pupil - 1) / 2) * px_m
    r = np.hypot(x, y)
    pupil = (r <= d / 2) & (r >= eps * d / 2)
    sigma_k_px = corr_len_m / 2 / px_m       # c(r) = exp(-(r/l)^2) <=> kernel std l/2
    f = np.fft.fftfreq(n_field)
    transfer = np.exp(-2 * math.pi**2 * sigma_k_px**2 * (f[:, None] ** 2 + f[None, :] ** 2))
    kernel_rms = math.sqrt(np.mean(transfer**2))   # Parseval: RMS of the filtered unit noise
    sigma_phi = 2 * math.pi * wfe_nm / lam
    rng = np.random.default_rng(20260613)
    strehls = []
    for _ in range(200):
        noise = rng.standard_normal((n_field, n_field))
        screen = np.fft.ifft2(np.fft.fft2(noise) * transfer).real / kernel_rms * sigma_phi
        phi = screen[:n_pupil, :n_pupil][pupil]
        strehls.append(abs(np.mean(np.exp(1j * phi))) ** 2)
    mc = float(np.mean(strehls))
    mc_err = float(np.std(strehls) / math.sqrt(len(strehls)))
    tel = make_telescope(static_wfe_rms_nm=wfe_nm, wfe_correlation_length_m=corr_len_m)
    model = perf.strehl_ratio(tel, (lam, lam), 0.0, include_jitter=False)
    assert abs(model - mc) < 4 * mc_err + 3e-3
