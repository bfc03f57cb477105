"""``fgs-verify pointing analyze`` on telemetry and on ``simulate --save`` files."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from fgs_verify.cli import main
from fgs_verify.disturbance.telemetry import read_telemetry

ROOT = Path(__file__).resolve().parents[1]
STATS = {"n_windows", "mean", "p50", "p95", "p99", "max"}


def run(capsys, *argv):
    code = main(["--project", str(ROOT), *argv])
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope="module")
def flight_csv(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("flight") / "f.csv"
    assert main(["--project", str(ROOT), "flight", "synth", "--out", str(out), "--duration",
                 "60", "--seed", "3"]) == 0
    return out


@pytest.fixture(scope="module")
def saved(tmp_path_factory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("sim") / "run.npz"
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(["--project", str(ROOT), "simulate", "--model", "superbit", "--controller",
                     "lqr", "--sensors", "fsc+gyro", "--duration", "20", "--settle", "5",
                     "--save", str(out), "--json"])
    assert code == 0
    return out, json.loads(buf.getvalue())


def test_telemetry_indices_json(flight_csv, capsys):
    code, out, _ = run(capsys, "pointing", "analyze", str(flight_csv), "--window-s", "10",
                       "--index", "APE", "MPE", "RPE", "PDE", "--json")
    assert code == 0
    d = json.loads(out)
    assert d["window_s"] == 10.0
    assert set(d["indices"]) == {"APE", "MPE", "RPE", "PDE"}
    for per_axis in d["indices"].values():
        assert set(per_axis) == {"x", "y", "radial"}
        for s in per_axis.values():
            assert set(s) == STATS
            assert s["p50"] <= s["p95"] <= s["p99"] <= s["max"]
    # an independent reference: the FSC1 samples in arcsec, windows by a time mask
    tel = read_telemetry(flight_csv).telemetry
    t = np.asarray(tel.sensor("FSC1").t_s)
    xy = np.asarray(tel.fsc_arcsec("FSC1"))
    assert d["indices"]["APE"]["x"]["n_windows"] == t.size
    e = xy - xy.mean(axis=0)
    assert d["indices"]["APE"]["radial"]["max"] == pytest.approx(np.hypot(*e.T).max())
    n_win = int(np.floor((t[-1] - t[0]) / 10.0 + 1e-9))
    assert d["indices"]["RPE"]["x"]["n_windows"] == n_win
    stds = [xy[(t >= t[0] + 10 * j) & (t <= t[0] + 10 * (j + 1))].std(axis=0)
            for j in range(n_win)]
    assert d["indices"]["RPE"]["y"]["max"] == pytest.approx(max(s[1] for s in stds))
    assert "mean over the file" in d["reference"]


def test_text_table_and_figures(flight_csv, capsys, tmp_path):
    code, out, _ = run(capsys, "pointing", "analyze", str(flight_csv), "--window-s", "5",
                       "--placement", "sliding", "--step-s", "1", "--plot", str(tmp_path))
    assert code == 0
    assert "RPE" in out and "radial" in out and "[mas]" in out
    names = {p.name for p in tmp_path.iterdir()}
    for index in ("APE", "MPE", "RPE"):
        assert {f"pointing_FSC1_{index}.png", f"pointing_FSC1_{index}.svg"} <= names


def test_single_fsc_without_gyro_is_valid_input(tmp_path, capsys):
    t = np.arange(0.0, 30.0, 0.07)
    lines = ["# fgs-verify telemetry v1", "# synthetic: false",
             "# pixel_scale_arcsec_per_px: 0.5", "# sensor CAM: kind=fsc, unit=px",
             "sensor,t_s,x,y"]
    lines += [f"CAM,{ti:.6f},{math.sin(ti):.6f},{0.25 * ti:.6f}" for ti in t.tolist()]
    p = tmp_path / "lab.csv"
    p.write_text("\n".join(lines) + "\n")
    code, out, err = run(capsys, "pointing", "analyze", str(p), "--window-s", "10",
                         "--index", "PDE", "--json")
    assert code == 0, err
    d = json.loads(out)
    # y is a ramp of 0.25 px/s * 0.5 arcsec/px: adjacent 10 s window means differ by ~1.25"
    assert d["indices"]["PDE"]["y"]["mean"] == pytest.approx(1.25, rel=0.01)


def test_saved_simulation_round_trip(saved):
    path, sim = saved
    with np.load(path) as z:
        for key in ("time_s", "residual_arcsec", "estimate_arcsec", "knowledge_error_arcsec",
                    "input_arcsec", "base_rate_hz", "settle_s", "metadata_json"):
            assert key in z.files
        np.testing.assert_array_equal(z["knowledge_error_arcsec"],
                                      z["estimate_arcsec"] - z["residual_arcsec"])
        assert z["time_s"].shape == (20_001,)
        meta = json.loads(str(z["metadata_json"]))
    assert (meta["model"], meta["controller"], meta["sensors"], meta["seed"]) == (
        "superbit", "lqr", "fsc+gyro", 1)
    assert sim["saved"] == str(path)
    assert not list(path.parent.glob("*.tmp"))             # atomic write left nothing behind


def test_whole_window_rpe_equals_the_simulator_std(saved, capsys):
    path, sim = saved
    code, out, _ = run(capsys, "pointing", "analyze", str(path), "--index", "RPE", "MPE",
                       "RKE", "--json")
    assert code == 0
    d = json.loads(out)
    assert d["window_s"] == pytest.approx(15.0) and d["samples"] == 15_001
    for ax in ("x", "y"):
        rpe = d["indices"]["RPE"][ax]
        assert rpe["n_windows"] == 1
        # the kernel accumulates its exposure-window statistics separately, tick by tick
        assert rpe["max"] * 1e3 == pytest.approx(sim["residual_std_mas"][ax], rel=1e-9)
        assert d["indices"]["MPE"][ax]["max"] * 1e3 == pytest.approx(
            abs(sim["residual_mean_mas"][ax]), rel=1e-9)
    assert d["indices"]["RKE"]["radial"]["max"] > 0


def test_ideal_sensors_have_zero_knowledge_error(tmp_path, capsys):
    out = tmp_path / "ideal.npz"
    code, _, err = run(capsys, "simulate", "--model", "superbit", "--controller", "pid",
                       "--sensors", "ideal", "--duration", "6", "--settle", "1",
                       "--save", str(out))
    assert code == 0, err
    code, txt, _ = run(capsys, "pointing", "analyze", str(out), "--window-s", "1",
                       "--index", "AKE", "RKE", "KDE", "--json")
    d = json.loads(txt)
    for index in ("AKE", "RKE", "KDE"):
        assert d["indices"][index]["radial"]["max"] == 0.0


@pytest.mark.parametrize("argv, message", [
    (["--window-s", "61"], "longer than the data"),
    (["--window-s", "10", "--step-s", "1"], "sliding windows only"),
    (["--index", "AKE"], "knowledge index"),
    (["--sensor", "GYRO"], "not an FSC"),
    (["--window-s", "30", "--index", "PDE", "--separation-s", "40"], "separation"),
])
def test_bad_arguments_exit_2(flight_csv, capsys, argv, message):
    code, _, err = run(capsys, "pointing", "analyze", str(flight_csv), *argv)
    assert code == 2 and message in err and str(flight_csv) in err
    assert "Traceback" not in err


def test_bad_files_exit_2_with_located_errors(tmp_path, saved, capsys):
    code, _, err = run(capsys, "pointing", "analyze", str(tmp_path / "missing.csv"))
    assert code == 2 and "file not found" in err
    bad = tmp_path / "bad.csv"
    bad.write_text("# fgs-verify telemetry v1\n# synthetic: true\n"
                   "# pixel_scale_arcsec_per_px: 0.1\n# sensor FSC1: kind=fsc, unit=px\n"
                   "sensor,t_s,x,y\nFSC1,0.0,1.0,2.0\nFSC1,0.1,abc,2.0\n")
    code, _, err = run(capsys, "pointing", "analyze", str(bad))
    assert code == 2 and f"{bad}:7: column 'x'" in err
    path, _ = saved
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files if k != "residual_arcsec"}
    broken = tmp_path / "broken.npz"
    np.savez(broken, **arrays)
    code, _, err = run(capsys, "pointing", "analyze", str(broken))
    assert code == 2 and "residual_arcsec" in err and str(broken) in err
    code, _, err = run(capsys, "simulate", "--model", "superbit", "--duration", "2",
                       "--save", str(tmp_path / "x.csv"))
    assert code == 2 and ".npz" in err
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    code, _, err = run(capsys, "simulate", "--model", "superbit", "--sensors", "ideal",
                       "--duration", "3", "--settle", "1", "--save", str(blocker / "r.npz"))
    assert code == 2 and "cannot write" in err and "internal" not in err
