"""The GB-OTA-050 / GB-OTA-060 jitter budget and its conflicts with GB-FGS-010."""

from __future__ import annotations

import math

import pytest
from scipy.optimize import brentq
from scipy.special import j1

from fgs_verify.optics import performance as perf
from fgs_verify.optics.budget import jitter_budget
from fgs_verify.optics.psf import monochromatic_psf
from fgs_verify.spec import load_model
from fgs_verify.spec.telescope import TelescopeSpec

ARCSEC_PER_RAD = 180.0 * 3600.0 / math.pi


def airy_fwhm_factor(eps: float) -> float:
    def intensity(v):
        a = 2 * j1(v) / v
        b = eps**2 * 2 * j1(eps * v) / (eps * v) if eps > 0 else 0.0
        return ((a - b) / (1 - eps**2)) ** 2

    return 2 * brentq(lambda v: intensity(v) - 0.5, 0.05, 2.5) / math.pi


def telescope(eps=0.3, wfe_nm=0.0, benchmarks=None) -> TelescopeSpec:
    return TelescopeSpec.model_validate({
        "aperture_diameter_m": 1.35,
        "central_obscuration": {"value": eps},
        "static_wfe_rms_nm": wfe_nm,
        "wfe_correlation_length_m": 0.135,
        "elevation_range_deg": [20.0, 60.0],
        "focal_length_m": 15.511,
        "science_camera": {"pixel_pitch_um": 3.76, "format_px": {"x": 9568, "y": 6380}},
        "design_band_nm": [300.0, 800.0],
        "coatings": {"al": {"wavelength_nm": [300.0, 800.0], "reflectance": [0.92, 0.86]}},
        "mirrors": [{"name": "M1", "coating": "al"}],
        "fwhm_benchmarks": benchmarks or [
            {"band_nm": [300, 350], "fwhm_max_arcsec": 0.075},
            {"band_nm": [350, 400], "fwhm_max_arcsec": 0.08},
            {"band_nm": [400, 600], "fwhm_max_arcsec": 0.09},
            {"band_nm": [600, 800], "fwhm_max_arcsec": 0.13}],
    })


@pytest.fixture(scope="module")
def gigabit():
    from conftest import REPO_ROOT

    return load_model("gigabit", REPO_ROOT).spec.telescope


@pytest.fixture(scope="module")
def gigabit_budget(gigabit):
    return jitter_budget(gigabit, 0.03)


def test_budget_round_trip_lands_on_the_limits(gigabit, gigabit_budget):
    assert len(gigabit_budget.bands) == len(gigabit.fwhm_benchmarks) == 4
    for b in gigabit_budget.bands:
        assert b.max_jitter_rms_arcsec > 0.0
        fwhm = perf.band_fwhm_arcsec(gigabit, b.band_nm, b.max_jitter_rms_arcsec, "worst")
        assert fwhm == pytest.approx(b.limit_arcsec, rel=1e-2)     # the tolerance
        assert fwhm == pytest.approx(b.limit_arcsec, rel=1e-5)
        # independently of the band code: the worst wavelength is the red edge
        mono = monochromatic_psf(gigabit.aperture_diameter_m, gigabit.obscuration_ratio,
                                 b.band_nm[1], b.max_jitter_rms_arcsec,
                                 gigabit.static_wfe_rms_nm, gigabit.wfe_correlation_length_m)
        assert mono.fwhm_arcsec() == pytest.approx(b.limit_arcsec, rel=1e-2)
        s = perf.strehl_ratio(gigabit, b.band_nm, b.max_jitter_rms_arcsec_strehl, True)
        assert s == pytest.approx(gigabit.strehl_min, rel=1e-2)
        assert s == pytest.approx(gigabit.strehl_min, rel=1e-5)


def test_diffraction_fwhm_is_the_closed_form(gigabit_budget, gigabit):
    eps, d = gigabit.obscuration_ratio, gigabit.aperture_diameter_m
    for b in gigabit_budget.bands:
        lod = b.band_nm[1] * 1e-9 / d * ARCSEC_PER_RAD
        assert b.fwhm_diffraction_arcsec == pytest.approx(airy_fwhm_factor(eps) * lod, rel=1e-6)
        assert b.fwhm_static_arcsec >= b.fwhm_diffraction_arcsec


def test_conflicts_follow_the_allocation(gigabit):
    loose = jitter_budget(gigabit, 0.03)
    tight_alloc = 0.5 * min(b.max_jitter_rms_arcsec for b in loose.bands)
    tight = jitter_budget(gigabit, tight_alloc)
    assert not [c for c in tight.conflicts if c.kind == "allocation_exceeds_fwhm_budget"]
    # exactly the bands whose budget is below the allocation are flagged
    flagged = {c.band_nm for c in loose.conflicts if c.kind == "allocation_exceeds_fwhm_budget"}
    assert flagged == {b.band_nm for b in loose.bands
                       if 0.0 < b.max_jitter_rms_arcsec < 0.03}
    for c in loose.conflicts:
        if c.kind == "allocation_exceeds_fwhm_budget":
            assert c.requirements == ("GB-OTA-050", "GB-FGS-010")
    strehl_flags = {c.band_nm for c in loose.conflicts
                    if c.kind == "allocation_exceeds_strehl_budget"}
    assert strehl_flags == {b.band_nm for b in loose.bands
                            if 0.0 < b.max_jitter_rms_arcsec_strehl < 0.03}
    for b in loose.bands:  # at the allocation the FWHM sits on the right side of the limit
        assert (b.fwhm_at_allocation_arcsec > b.limit_arcsec) == (b.max_jitter_rms_arcsec < 0.03)


def test_unobscured_aperture_cannot_meet_400_600_on_diffraction_alone():
    # 1.029 * lambda/D at 600 nm = 0.0943" > 0.09": optics alone fail, zero jitter budget
    band = [{"band_nm": [400, 600], "fwhm_max_arcsec": 0.09}]
    assert airy_fwhm_factor(0.0) * 600e-9 / 1.35 * ARCSEC_PER_RAD > 0.09
    budget = jitter_budget(telescope(eps=0.0, benchmarks=band), 0.03)
    assert budget.bands[0].max_jitter_rms_arcsec == 0.0
    assert "optics_exceed_fwhm_limit" in {c.kind for c in budget.conflicts}
    # eps = 0.5: 0.9117 * 0.0917" = 0.0836" < 0.09": jitter budget opens up
    open_budget = jitter_budget(telescope(eps=0.5, benchmarks=band), 0.0)
    assert open_budget.bands[0].max_jitter_rms_arcsec > 0.01
    assert open_budget.conflicts == ()


def test_static_wfe_strehl_conflict():
    band = [{"band_nm": [300, 350], "fwhm_max_arcsec": 0.075}]
    # exp(-(2 pi 25/300)^2) = 0.76 < 0.85; exp(-(2 pi 10/300)^2) = 0.957
    bad = jitter_budget(telescope(wfe_nm=25.0, benchmarks=band), 0.0)
    good = jitter_budget(telescope(wfe_nm=10.0, benchmarks=band), 0.0)
    assert "static_strehl_below_limit" in {c.kind for c in bad.conflicts}
    assert "allocation_exceeds_strehl_budget" not in {c.kind for c in bad.conflicts}
    assert bad.bands[0].max_jitter_rms_arcsec_strehl == 0.0
    assert "static_strehl_below_limit" not in {c.kind for c in good.conflicts}


def test_band_average_budget_is_looser_than_worst(gigabit):
    worst = jitter_budget(gigabit, 0.03, statistic="worst")
    avg = jitter_budget(gigabit, 0.03, statistic="band_average")
    for w, a in zip(worst.bands, avg.bands, strict=True):
        assert a.max_jitter_rms_arcsec >= w.max_jitter_rms_arcsec


def test_larger_wfe_shrinks_the_jitter_budget():
    b0 = jitter_budget(telescope(wfe_nm=0.0), 0.03).bands
    b1 = jitter_budget(telescope(wfe_nm=18.0), 0.03).bands
    for x, y in zip(b0, b1, strict=True):
        assert y.max_jitter_rms_arcsec <= x.max_jitter_rms_arcsec
        assert y.max_jitter_rms_arcsec_strehl < x.max_jitter_rms_arcsec_strehl


def test_budget_json_view(gigabit_budget):
    d = gigabit_budget.to_dict()
    for b in d["bands"]:
        assert {"band_nm", "limit_arcsec", "fwhm_diffraction_arcsec",
                "max_jitter_rms_arcsec"} <= set(b)
        assert isinstance(b["band_nm"], list)
    assert isinstance(d["conflicts"], list)
    assert all({"kind", "requirements", "band_nm", "message"} <= set(c) for c in d["conflicts"])
