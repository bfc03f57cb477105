"""Throughput (GB-OTA-070), coverage (GB-OTA-030), FOV (GB-OTA-020) and bad optical inputs."""

from __future__ import annotations

import re
from pathlib import Path

import astropy.units as u
import numpy as np
import pytest

from fgs_verify.errors import BuildError, SpecError
from fgs_verify.optics import performance as perf
from fgs_verify.optics.fov import plate_scale_arcsec_per_px
from fgs_verify.optics.throughput import (
    min_throughput_in_band,
    spectral_coverage,
    system_throughput,
    wavelength_coverage_nm,
)
from fgs_verify.spec import load_model
from fgs_verify.spec.telescope import TelescopeSpec


def hand_telescope(**over) -> TelescopeSpec:
    data = {
        "aperture_diameter_m": 1.0,
        "central_obscuration": {"value": 0.2},
        "static_wfe_rms_nm": 0.0,
        "wfe_correlation_length_m": 0.1,
        "elevation_range_deg": [20.0, 60.0],
        "focal_length_m": 10.0,
        "science_camera": {"pixel_pitch_um": 10.0, "format_px": {"x": 1000, "y": 500}},
        "design_band_nm": [300.0, 800.0],
        "coatings": {
            "a": {"wavelength_nm": [300.0, 800.0], "reflectance": [0.9, 0.8]},
            "b": {"wavelength_nm": [300.0, 550.0, 800.0], "reflectance": [0.5, 0.7, 0.6]},
        },
        "mirrors": [{"name": "M1", "coating": "a"}, {"name": "M2", "coating": "a"},
                    {"name": "M3", "coating": "b"}],
        "filter": {"wavelength_nm": [300.0, 800.0], "transmission": [0.95, 0.95]},
        "detector_qe": {"wavelength_nm": [300.0, 800.0], "qe": [0.2, 0.6]},
    }
    data.update(over)
    return TelescopeSpec.model_validate(data)


def test_throughput_product_by_hand():
    tel = hand_telescope()
    # at 425 nm: a = 0.9 - 0.1 * 125/500 = 0.875, b = 0.5 + 0.2 * 125/250 = 0.6, qe = 0.3
    t = system_throughput(tel, [425.0], include_detector_qe=False)[0]
    assert t == pytest.approx(0.875 * 0.875 * 0.6 * 0.95, rel=1e-12)
    tq = system_throughput(tel, [425.0], include_detector_qe=True)[0]
    assert tq == pytest.approx(0.875 * 0.875 * 0.6 * 0.95 * 0.3, rel=1e-12)


def test_band_minimum_by_hand():
    tel = hand_telescope()
    # no QE: 300 nm 0.81*0.5*0.95 = 0.38475, 550 nm 0.7225*0.7*0.95, 800 nm 0.64*0.6*0.95 = 0.3648
    t_min, wl = min_throughput_in_band(tel, (300.0, 800.0), False)
    assert (t_min, wl) == (pytest.approx(0.64 * 0.6 * 0.95), 800.0)
    # with QE 0.2 at 300 nm the blue edge is the minimum
    t_min, wl = min_throughput_in_band(tel, (300.0, 800.0), True)
    assert (t_min, wl) == (pytest.approx(0.81 * 0.5 * 0.95 * 0.2), 300.0)
    assert perf.min_throughput(tel, (550.0, 560.0), False) == pytest.approx(
        (0.9 - 0.1 * 260 / 500) ** 2 * (0.7 - 0.1 * 10 / 250) * 0.95)


def test_gigabit_throughput_against_domain_note_numbers(repo_root):
    tel = load_model("gigabit", repo_root).spec.telescope
    # five bare-Al surfaces (R_Al(800 nm) = 0.860) and a 0.98 window, no QE
    assert perf.min_throughput(tel, (300.0, 800.0), False) == pytest.approx(0.860**5 * 0.98)
    assert perf.min_throughput(tel, (300.0, 800.0), False) > 0.40
    # with QE the 300 nm edge (QE ~ 0.009) sets it and GB-OTA-070 fails under that reading
    assert perf.min_throughput(tel, (300.0, 800.0), True) == pytest.approx(
        0.926**5 * 0.98 * 0.009)
    assert perf.min_throughput(tel, (300.0, 800.0), True) < 0.40


def test_band_outside_table_is_an_error():
    tel = hand_telescope()
    with pytest.raises(BuildError, match=r"telescope\.coatings\.a.*300-800 nm"):
        perf.min_throughput(tel, (250.0, 400.0), False)
    no_qe = hand_telescope(detector_qe=None)
    with pytest.raises(BuildError, match="detector_qe"):
        perf.min_throughput(no_qe, (400.0, 500.0), True)


def test_coverage_from_tables():
    assert perf.wavelength_coverage_nm(hand_telescope()) == (300.0, 800.0)
    dead_blue = hand_telescope(detector_qe={"wavelength_nm": [300.0, 320.0, 800.0],
                                            "qe": [0.0, 0.0, 0.5]})
    lo, hi = wavelength_coverage_nm(dead_blue)
    assert 320.0 < lo < 400.0 and hi == 800.0   # QE rising from 0 at 320 nm


@pytest.mark.parametrize("fraction", [0.1, 0.5, 0.9])
def test_coverage_edges_are_where_the_response_crosses_the_threshold(fraction):
    """Oracle: the crossing of the continuous response found by brentq (independent of the
    grid) on a telescope whose response rises, peaks and falls inside its tables."""
    from scipy.optimize import brentq

    tel = hand_telescope(detector_qe={"wavelength_nm": [300.0, 500.0, 800.0],
                                      "qe": [0.02, 0.9, 0.05]})
    c = spectral_coverage(tel, min_relative_response=fraction, include_detector_qe=True)
    wl = np.linspace(300.0, 800.0, 50_001)
    r = system_throughput(tel, wl, include_detector_qe=True)
    assert c.peak == pytest.approx(r.max(), rel=1e-6)
    level = fraction * c.peak

    def f(x):
        return float(system_throughput(tel, [x], include_detector_qe=True)[0]) - level

    assert c.low_nm == pytest.approx(brentq(f, 300.0, c.peak_nm), abs=0.05)
    assert c.high_nm == pytest.approx(brentq(f, c.peak_nm, 800.0), abs=0.05)
    assert c.low_nm > 300.0 and c.high_nm < 800.0 and c.gaps_nm == ()


def test_a_vanishing_response_at_the_band_edges_is_not_coverage():
    """QE 1e-9 at both ends used to pass (any response > 0 counted)."""
    tel = hand_telescope(detector_qe={"wavelength_nm": [300.0, 310.0, 790.0, 800.0],
                                      "qe": [1e-9, 0.5, 0.5, 1e-9]})
    lo, hi = wavelength_coverage_nm(tel)
    assert 300.0 < lo < 310.0 and 790.0 < hi < 800.0


def test_a_table_short_of_the_band_is_valid_design_data_whose_coverage_misses_it():
    tel = hand_telescope(detector_qe={"wavelength_nm": [320.0, 800.0], "qe": [0.5, 0.5]})
    c = spectral_coverage(tel)
    assert c.span_nm == (320.0, 800.0) and c.low_nm == 320.0
    with pytest.raises(BuildError, match=r"detector_qe.*320-800 nm"):
        perf.min_throughput(tel, (300.0, 800.0), True)


def test_a_dip_inside_the_coverage_is_reported_as_a_gap():
    tel = hand_telescope(detector_qe={"wavelength_nm": [300.0, 500.0, 550.0, 600.0, 800.0],
                                      "qe": [0.5, 0.5, 0.01, 0.5, 0.5]})
    c = spectral_coverage(tel, min_relative_response=0.5)
    assert len(c.gaps_nm) == 1
    a, b = c.gaps_nm[0]
    assert 500.0 < a < 550.0 < b < 600.0


def test_coverage_threshold_must_be_a_fraction():
    with pytest.raises(ValueError, match="min_relative_response"):
        spectral_coverage(hand_telescope(), min_relative_response=0.0)
    with pytest.raises(BuildError, match="detector_qe"):
        spectral_coverage(hand_telescope(detector_qe=None), include_detector_qe=True)


@pytest.mark.parametrize("fraction, with_qe, low_range, high_range", [
    (0.1, True, (305.0, 312.0), (800.0, 800.0)),     # the shipped reading: short edge fails
    (0.5, True, (330.0, 345.0), (700.0, 760.0)),     # half-power passband: both edges fail
    (0.1, False, (300.0, 300.0), (800.0, 800.0)),    # optics alone: the tables' whole span
])
def test_gigabit_coverage_under_each_reading(repo_root, fraction, with_qe, low_range,
                                             high_range):
    """Al^5 x window x KAI QE (0.009 at 300 nm, peak ~0.284 at 500 nm; domain notes §5.5)."""
    tel = load_model("gigabit", repo_root).spec.telescope
    lo, hi = wavelength_coverage_nm(tel, min_relative_response=fraction,
                                    include_detector_qe=with_qe)
    assert low_range[0] <= lo <= low_range[1] and high_range[0] <= hi <= high_range[1]


def test_fov_and_plate_scale_by_hand(repo_root):
    tel = hand_telescope()
    # 10 um / 10 m = 1 urad per pixel; 1000 x 500 urad
    expected = (1000e-6 * u.rad).to_value(u.deg) * (500e-6 * u.rad).to_value(u.deg)
    assert perf.field_of_view_deg2(tel) == pytest.approx(expected, rel=1e-12)
    sb = load_model("superbit", repo_root).spec.telescope
    assert perf.field_of_view_deg2(sb) == pytest.approx(0.0936, rel=1e-3)   # domain notes §5.4
    assert plate_scale_arcsec_per_px(sb) == pytest.approx(0.141, rel=1e-3)
    gb = load_model("gigabit", repo_root).spec.telescope
    side = (9568 * 3.76e-6 / 15.511 * u.rad).to_value(u.deg), (6380 * 3.76e-6 / 15.511 * u.rad)
    assert perf.field_of_view_deg2(gb) == pytest.approx(
        16 * side[0] * side[1].to_value(u.deg), rel=1e-12)


def test_obscuration_reading_linear_vs_area():
    assert hand_telescope(central_obscuration={"value": 0.25, "reading": "area"}
                          ).obscuration_ratio == pytest.approx(0.5)
    assert hand_telescope(central_obscuration={"value": 0.25}).obscuration_ratio == 0.25


# ------------------------------------------------------------------ located errors via load_model

def _line_of(text: str, needle: str) -> int:
    for i, line in enumerate(text.splitlines(), start=1):
        if needle in line:
            return i
    raise AssertionError(f"{needle!r} not in the model file")


WL = "wavelength_nm: [300, 325, 350, 375, 400, 450, 500, 550, 600, 650, 700, 750, 800]\n"
BROKEN = [
    # (replace this, with this, field named in the message, unique text of the reported line)
    ("central_obscuration: {value: 0.30, reading: linear}",
     "central_obscuration: {value: -0.1, reading: linear}",
     "telescope.central_obscuration.value", "central_obscuration: {value: -0.1"),
    ("central_obscuration: {value: 0.30, reading: linear}",
     "central_obscuration: {value: 1.0, reading: linear}",
     "telescope.central_obscuration.value", "central_obscuration: {value: 1.0"),
    (WL + "      reflectance", WL.replace("750, 800]", "800, 750]") + "      reflectance",
     "telescope.coatings.al_mcpeak.wavelength_nm", "700, 800, 750]"),
    ("- {name: M3, coating: al_mcpeak}", "- {name: M3, coating: silver}",
     "telescope.mirrors", "- {name: M1"),
    ("transmission: [0.98, 0.98]", "transmission: [0.98, 1.2]",
     "telescope.filter.transmission[1]", "transmission: [0.98, 1.2]"),
    ("qe: [0.009, 0.120,", "qe: [0.120,", "telescope.detector_qe", "name: kai_ccd"),
    # a GB-OTA-050 band outside design_band_nm
    ("- {band_nm: [300, 350], fwhm_max_arcsec: 0.075}",
     "- {band_nm: [250, 350], fwhm_max_arcsec: 0.075}",
     "telescope.fwhm_benchmarks", "- {band_nm: [250, 350]"),
]


@pytest.mark.parametrize("old, new, field, line_text", BROKEN)
def test_bad_optical_inputs_are_located(tmp_path, gigabit_path, old, new, field, line_text):
    text = gigabit_path.read_text(encoding="utf-8")
    assert text.count(old) == 1
    bad = text.replace(old, new)
    path = tmp_path / "broken.yaml"
    path.write_text(bad, encoding="utf-8")
    with pytest.raises(SpecError) as info:
        load_model(str(path))
    issues = info.value.issues
    assert len(issues) == 1, [i.format() for i in issues]
    issue = issues[0]
    formatted = issue.format()
    assert re.match(rf"{re.escape(str(path))}:\d+:\d+: error: ", formatted)
    assert Path(issue.path) == path
    assert f"'{field}'" in issue.message, formatted
    assert issue.line == _line_of(bad, line_text), formatted


def test_messages_say_what_would_be_valid(tmp_path, gigabit_path):
    text = gigabit_path.read_text(encoding="utf-8")
    bad = text.replace("wavelength_nm: [300, 325, 350, 375, 400, 450, 500, 550, 600, 650, 700, "
                       "750, 800]\n      reflectance",
                       "wavelength_nm: [300, 325, 350, 375, 400, 450, 500, 550, 600, 650, 700, "
                       "800, 750]\n      reflectance")
    path = tmp_path / "nonmono.yaml"
    path.write_text(bad, encoding="utf-8")
    with pytest.raises(SpecError) as info:
        load_model(str(path))
    msg = info.value.issues[0].message
    assert "strictly increasing" in msg and "750 nm follows" in msg
    # a table narrower than the design band is design data, not an input error
    short = text.replace(WL + "      reflectance", WL.replace("[300", "[310") + "      reflectance")
    path.write_text(short, encoding="utf-8")
    assert load_model(str(path)).spec.telescope.coatings["al_mcpeak"].range_nm == (310, 800)
    bench = text.replace("- {band_nm: [600, 800], fwhm_max_arcsec: 0.13}",
                         "- {band_nm: [600, 850], fwhm_max_arcsec: 0.13}")
    path.write_text(bench, encoding="utf-8")
    with pytest.raises(SpecError) as info:
        load_model(str(path))
    msg = info.value.issues[0].message
    assert "fwhm_benchmarks[3] band 600-850 nm" in msg and "design_band_nm 300-800" in msg


@pytest.mark.parametrize("name", ["gigabit", "superbit"])
def test_telescope_spec_round_trips_and_lists_assumptions(repo_root, name):
    tel = load_model(name, repo_root).spec.telescope
    assert TelescopeSpec.model_validate(tel.model_dump()) == tel
    assert TelescopeSpec.model_validate_json(tel.model_dump_json()) == tel
    ids = [a.id for a in tel.assumptions]
    assert len(ids) == len(set(ids)) >= 5
    with pytest.raises(ValueError):   # frozen
        tel.aperture_diameter_m = 2.0
