"""``fgs-verify flight synth`` / ``flight analyze`` through ``cli.main``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fgs_verify.cli import main

ROOT = Path(__file__).resolve().parents[1]


def _synth(tmp_path, name="f.csv", seed=1, duration=60, *extra) -> Path:
    out = tmp_path / name
    rc = main(["--project", str(ROOT), "flight", "synth", "--out", str(out), "--duration",
               str(duration), "--seed", str(seed), *extra])
    assert rc == 0
    return out


def test_synth_writes_labelled_reproducible_files(tmp_path, capsys):
    a = _synth(tmp_path, "a.csv", 1)
    b = _synth(tmp_path, "b.csv", 1)
    c = _synth(tmp_path, "c.csv", 2)
    assert a.read_bytes() == b.read_bytes()
    assert a.read_bytes() != c.read_bytes()
    lines = a.read_text().splitlines()
    assert lines[0] == "# fgs-verify telemetry v1" and lines[1] == "# synthetic: true"
    assert "# meta fgs: off" in lines
    assert "synthetic, FGS off" in capsys.readouterr().out


def test_synth_elevation_and_npz(tmp_path):
    p = _synth(tmp_path, "e.npz", 3, 30, "--elevation", "20")
    from fgs_verify.disturbance.telemetry import read_telemetry
    assert read_telemetry(p).telemetry.metadata["elevation_deg"] == "20.0"


def test_analyze_json_keys(tmp_path, capsys):
    p = _synth(tmp_path, "j.npz", 4, 120)
    capsys.readouterr()
    assert main(["flight", "analyze", str(p), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["duration_s"] == pytest.approx(120.0, abs=0.1)
    for name in ("FSC1", "FSC2", "GYRO"):
        s = d["sensors"][name]
        assert s["samples"] > 0 and s["mean_rate_hz"] > 0
        assert set(s["std_arcsec"]) == {"x", "y"}
    assert d["peaks_hz"]["x"] and d["peaks_hz"]["y"]
    assert 0.06 < d["fsc_gyro_lag_s"] < 0.11 and d["repairs"] == [] and d["synthetic"] is True


def test_analyze_text_and_plots(tmp_path, capsys):
    p = _synth(tmp_path, "t.csv", 5, 60)
    capsys.readouterr()
    assert main(["flight", "analyze", str(p), "--plot", str(tmp_path / "figs")]) == 0
    out = capsys.readouterr().out
    assert "SYNTHETIC" in out and "FSC-gyro lag" in out and "peaks y" in out
    assert (tmp_path / "figs" / "centroid_scatter.svg").is_file()
    assert (tmp_path / "figs" / "amplitude_spectrum.png").is_file()


def test_analyze_reports_repairs(tmp_path, capsys):
    p = _synth(tmp_path, "n.csv", 6, 60)
    lines = p.read_text().splitlines()
    i = next(k for k, ln in enumerate(lines) if ln.startswith("FSC1,"))
    parts = lines[i + 3].split(",")
    lines[i + 3] = ",".join([parts[0], parts[1], "nan", parts[3]])
    p.write_text("\n".join(lines) + "\n")
    capsys.readouterr()
    assert main(["flight", "analyze", str(p)]) == 0
    err = capsys.readouterr().err
    assert "repair" in err and f"line {i + 4}" in err and "FSC1" in err


def test_bad_telemetry_exit_code_and_location(tmp_path, capsys):
    p = _synth(tmp_path, "b.csv", 7, 30)
    lines = p.read_text().splitlines()
    i = next(k for k, ln in enumerate(lines) if ln.startswith("GYRO,"))
    lines[i + 5] = lines[i + 3]  # a time stamp that goes backwards
    p.write_text("\n".join(lines) + "\n")
    capsys.readouterr()
    assert main(["flight", "analyze", str(p)]) == 2
    err = capsys.readouterr().err
    assert f"b.csv:{i + 6}: column 't_s':" in err and "Traceback" not in err
    assert main(["flight", "analyze", str(tmp_path / "missing.csv")]) == 2
    assert "file not found" in capsys.readouterr().err


def test_synth_bad_arguments(tmp_path, capsys):
    assert main(["flight", "synth", "--out", str(tmp_path / "x.txt")]) == 2
    assert ".csv or .npz" in capsys.readouterr().err
    assert main(["--project", str(ROOT), "flight", "synth", "--out", str(tmp_path / "x.csv"),
                 "--model", "nonexistent"]) == 2
    assert "not found" in capsys.readouterr().err


@pytest.mark.parametrize("action", ["synth", "analyze"])
def test_help_explains_options_with_units(action, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["flight", action, "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    if action == "synth":
        assert "seconds" in out and "degrees" in out and "--seed" in out
    else:
        assert "Hz" in out and "--plot" in out and "--json" in out


def test_synth_rejects_non_finite_duration_and_creates_the_output_folder(tmp_path, capsys):
    assert main(["--project", str(ROOT), "flight", "synth", "--out", str(tmp_path / "a.csv"),
                 "--duration", "inf"]) == 2
    assert "finite" in capsys.readouterr().err
    out = _synth(tmp_path, "new/sub/f.csv", 1, 5)
    assert out.is_file()


def test_analyze_short_record_reports_lag_not_estimated(tmp_path, capsys):
    p = _synth(tmp_path, "short.csv", 2, 4)
    capsys.readouterr()
    assert main(["flight", "analyze", str(p), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["fsc_gyro_lag_s"] is None and "not estimated" in d["fsc_gyro_lag_note"]
    assert d["sensors"]["FSC1"]["samples"] > 16


def test_analyze_too_few_samples_is_an_input_error(tmp_path, capsys):
    p = tmp_path / "tiny.csv"
    p.write_text("# fgs-verify telemetry v1\n# synthetic: false\n"
                 "# pixel_scale_arcsec_per_px: 0.1703\n# sensor FSC1: kind=fsc, unit=px\n"
                 "sensor,t_s,x,y\nFSC1,0.1,1.0,2.0\nFSC1,0.2,1.1,2.1\nFSC1,0.3,1.2,2.2\n")
    assert main(["flight", "analyze", str(p)]) == 2
    err = capsys.readouterr().err
    assert "FSC1 has 3 samples" in err and "at least 16" in err and "Traceback" not in err
