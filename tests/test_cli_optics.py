"""`fgs-verify optics psf|budget|summary` through main(argv)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from fgs_verify.cli import main
from fgs_verify.optics import performance as perf
from fgs_verify.optics.budget import jitter_budget
from fgs_verify.spec import load_model


def _run(capsys, argv):
    code = main(argv)
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def _json(capsys, repo_root, argv):
    code, out, err = _run(capsys, ["--project", str(repo_root), *argv, "--json"])
    assert code == 0, err
    return json.loads(out)


def test_psf_json_matches_the_api(capsys, repo_root):
    d = _json(capsys, repo_root, ["optics", "psf", "--model", "gigabit", "--wavelength-nm",
                                  "300", "--jitter-rms-arcsec", "0.03"])
    tel = load_model("gigabit", repo_root).spec.telescope
    assert {"fwhm_arcsec", "strehl", "obscuration", "aperture_m"} <= set(d)
    assert d["aperture_m"] == 1.35 and d["obscuration"] == pytest.approx(0.3)
    assert d["fwhm_arcsec"] == perf.band_fwhm_arcsec(tel, (300.0, 300.0), 0.03)
    assert d["strehl"] == perf.strehl_ratio(tel, (300.0, 300.0), 0.03, True)
    assert d["strehl_static"] == perf.strehl_ratio(tel, (300.0, 300.0), 0.03, False)
    assert d["fwhm_arcsec"] > d["fwhm_static_arcsec"] >= d["fwhm_diffraction_arcsec"]
    # the extended Marechal cross-check is printed beside the peak-ratio Strehl
    assert d["strehl_extended_marechal"] == pytest.approx(
        math.exp(-(2 * math.pi * 15.0 / 300.0) ** 2))
    assert d["strehl_static"] == pytest.approx(d["strehl_extended_marechal"], abs=0.02)


def test_psf_band_and_aperture_override(capsys, repo_root):
    d = _json(capsys, repo_root, ["optics", "psf", "--model", "gigabit", "--band-nm", "600",
                                  "800", "--statistic", "band_average", "--aperture-m", "1.3"])
    assert d["aperture_m"] == 1.3 and d["band_nm"] == [600.0, 800.0]
    tel = perf.with_aperture(load_model("gigabit", repo_root).spec.telescope, 1.3)
    assert d["fwhm_arcsec"] == perf.band_fwhm_arcsec(tel, (600.0, 800.0), 0.0, "band_average")


def test_psf_text_output(capsys, repo_root):
    code, out, _ = _run(capsys, ["--project", str(repo_root), "optics", "psf", "--model",
                                 "superbit", "--wavelength-nm", "500"])
    assert code == 0
    for key in ("fwhm_arcsec", "strehl", "obscuration", "aperture_m"):
        assert key in out


def test_budget_json(capsys, repo_root):
    d = _json(capsys, repo_root, ["optics", "budget", "--model", "gigabit"])
    tel = load_model("gigabit", repo_root).spec.telescope
    assert d["allocation_arcsec"] == 0.03
    assert [b["band_nm"] for b in d["bands"]] == [b.band_nm for b in tel.fwhm_benchmarks]
    for b in d["bands"]:
        assert {"band_nm", "limit_arcsec", "fwhm_diffraction_arcsec",
                "max_jitter_rms_arcsec"} <= set(b)
        assert b["fwhm_diffraction_arcsec"] == perf.band_fwhm_arcsec(
            tel, tuple(b["band_nm"]), 0.0, include_wfe=False)
    assert isinstance(d["conflicts"], list)
    api = jitter_budget(tel, 0.03)
    assert len(d["conflicts"]) == len(api.conflicts)


def test_budget_text_lists_conflicts(capsys, repo_root):
    code, out, _ = _run(capsys, ["--project", str(repo_root), "optics", "budget", "--model",
                                 "gigabit", "--allocation-arcsec", "0.05"])
    assert code == 0
    assert "CONFLICT [allocation_exceeds_fwhm_budget] GB-OTA-050 x GB-FGS-010" in out


def test_plots_are_written(capsys, repo_root, tmp_path):
    d = _json(capsys, repo_root, ["optics", "psf", "--model", "gigabit", "--band-nm", "300",
                                  "350", "--jitter-rms-arcsec", "0.02", "--plot",
                                  str(tmp_path)])
    b = _json(capsys, repo_root, ["optics", "budget", "--model", "gigabit", "--plot",
                                  str(tmp_path)])
    paths = [*d["plots"], *b["plots"]]
    assert sorted(p.rsplit(".", 1)[1] for p in paths) == ["png", "png", "svg", "svg"]
    for p in paths:
        data = Path(p).read_bytes()
        assert len(data) > 1000
        assert data.startswith(b"\x89PNG") if p.endswith(".png") else b"<svg" in data


def test_summary_json(capsys, repo_root):
    d = _json(capsys, repo_root, ["optics", "summary", "--model", "gigabit"])
    tel = load_model("gigabit", repo_root).spec.telescope
    assert d["field_of_view_deg2"] == perf.field_of_view_deg2(tel)
    assert d["wavelength_coverage_nm"] == list(perf.wavelength_coverage_nm(tel))
    assert 300.0 < d["wavelength_coverage_nm"][0] < 320.0    # QE 0.009 at 300 nm: < 10 % of peak
    assert d["coverage_min_relative_response"] == 0.1 and d["coverage_includes_qe"] is True
    assert d["min_throughput"] == perf.min_throughput(tel, (300.0, 800.0), False)
    assert d["min_throughput_with_qe"] == perf.min_throughput(tel, (300.0, 800.0), True)
    assert {a["id"] for a in d["assumptions"]} == {a.id for a in tel.assumptions}
    assert {e["elevation_deg"] for e in d["elevation_sweep"]} == {20.0, 40.0, 60.0}
    assert "thermal" in d["not_covered"]


@pytest.mark.parametrize("args", [
    ["--wavelength-nm", "-300"],
    ["--wavelength-nm", "300", "--jitter-rms-arcsec", "-0.1"],
    ["--wavelength-nm", "abc"],
    ["--wavelength-nm", "300", "--elevation-deg", "95"],
    [],  # neither --wavelength-nm nor --band-nm
])
def test_bad_arguments_exit_2(capsys, repo_root, args):
    with pytest.raises(SystemExit) as info:
        main(["--project", str(repo_root), "optics", "psf", "--model", "gigabit", *args])
    assert info.value.code == 2
    assert "error" in capsys.readouterr().err


def test_bad_model_file_gives_located_error(capsys, tmp_path, gigabit_path):
    bad = gigabit_path.read_text(encoding="utf-8").replace(
        "central_obscuration: {value: 0.30, reading: linear}",
        "central_obscuration: {value: 1.3, reading: linear}")
    path = tmp_path / "bad.yaml"
    path.write_text(bad, encoding="utf-8")
    code, _, err = _run(capsys, ["optics", "budget", "--model", str(path)])
    assert code == 2
    line = next(i for i, t in enumerate(bad.splitlines(), 1) if "value: 1.3" in t)
    assert f"{path}:{line}:" in err and "telescope.central_obscuration.value" in err
    assert "Traceback" not in err


def test_model_without_telescope_section(capsys, tmp_path, gigabit_path):
    text = gigabit_path.read_text(encoding="utf-8")
    path = tmp_path / "no_optics.yaml"
    path.write_text(text[:text.index("\ntelescope:")] + "\n", encoding="utf-8")
    code, _, err = _run(capsys, ["optics", "psf", "--model", str(path), "--wavelength-nm", "500"])
    assert code == 2
    assert "telescope" in err


def test_psf_reports_both_band_readings(capsys, repo_root):
    d = _json(capsys, repo_root, ["optics", "psf", "--model", "gigabit", "--band-nm", "400",
                                  "600", "--jitter-rms-arcsec", "0.02"])
    tel = load_model("gigabit", repo_root).spec.telescope
    assert d["fwhm_worst_arcsec"] == perf.band_fwhm_arcsec(tel, (400.0, 600.0), 0.02, "worst")
    assert d["fwhm_band_average_arcsec"] == perf.band_fwhm_arcsec(tel, (400.0, 600.0), 0.02,
                                                                  "band_average")
    assert d["fwhm_arcsec"] == d["fwhm_worst_arcsec"]  # --statistic worst (default)
    assert d["fwhm_band_average_arcsec"] < d["fwhm_worst_arcsec"]
    one = _json(capsys, repo_root, ["optics", "psf", "--model", "gigabit", "--wavelength-nm",
                                    "500"])
    assert one["fwhm_worst_arcsec"] == pytest.approx(one["fwhm_band_average_arcsec"],
                                                     rel=1e-12)
