"""The simulate / compare subcommands: table, JSON keys, figures, errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fgs_verify.cli import main

ROOT = Path(__file__).resolve().parents[1]


def run(capsys, *argv):
    code = main(["--project", str(ROOT), *argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_simulate_json_keys(capsys):
    code, out, _ = run(capsys, "simulate", "--model", "superbit", "--controller", "pid",
                       "--sensors", "ideal", "--duration", "20", "--settle", "5", "--json")
    assert code == 0
    data = json.loads(out)
    for key in ("input_rms_mas", "residual_rms_mas", "max_command_mrad", "residual_std_mas"):
        assert set(data[key]) == {"x", "y"}
    assert 0.0 <= data["saturated_fraction"] <= 1.0
    assert data["controller"] == "pid" and data["sensors"] == "ideal"
    assert data["exposure_window_s"] == pytest.approx(15.0)
    assert data["residual_std_mas"]["y"] < data["input_std_mas"]["y"]


def test_compare_table_and_json(capsys):
    code, out, _ = run(capsys, "compare", "--model", "superbit", "--sensors", "ideal",
                       "--duration", "20", "--settle", "5")
    assert code == 0
    for label in ("input jitter (std)", "P residual std", "PID residual std",
                  "LQR residual std", "sign typo"):
        assert label in out
    code, out, _ = run(capsys, "compare", "--model", "superbit", "--sensors", "fsc",
                       "--duration", "10", "--settle", "2", "--json")
    data = json.loads(out)
    assert set(data["controllers"]) == {"p", "pid", "lqr"}
    inputs = {json.dumps(c["input_rms_mas"]) for c in data["controllers"].values()}
    assert len(inputs) == 1                       # same disturbance for every controller
    for c in data["controllers"].values():
        assert set(c["residual_rms_mas"]) == {"x", "y"}


def test_plot_writes_png_and_svg(capsys, tmp_path):
    code, _out, _ = run(capsys, "simulate", "--model", "superbit", "--controller", "lqr",
                       "--sensors", "fsc+gyro", "--duration", "8", "--settle", "2",
                       "--plot", str(tmp_path))
    assert code == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    for kind in ("residual", "spectrum", "command"):
        for ext in ("png", "svg"):
            assert f"simulate_superbit_lqr_{kind}.{ext}" in names
    assert (tmp_path / "simulate_superbit_lqr_residual.png").stat().st_size > 1000


def test_bad_input_exit_codes(capsys, tmp_path):
    code, _, err = run(capsys, "simulate", "--model", "nosuchmodel", "--duration", "5")
    assert code == 2 and "not found" in err
    # a missing model has no place inside a file: no made-up line:col
    assert err.startswith("nosuchmodel: error: model 'nosuchmodel' not found (in ")
    assert "built-in: gigabit, superbit" in err
    code, _, err = run(capsys, "simulate", "--model", "superbit", "--duration", "5",
                       "--settle", "9")
    assert code == 2 and "settle_s" in err
    bad = tmp_path / "bad.yaml"
    text = (ROOT / "models" / "superbit.yaml").read_text()
    bad.write_text(text.replace("controller_rate_hz: 1000", "controller_rate_hz: 300"))
    code, _, err = run(capsys, "simulate", "--model", str(bad), "--duration", "5")
    assert code == 2 and "controller_rate_hz" in err and ":" in err.split()[0]
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--model", "superbit", "--controller", "lqg"])
    assert exc.value.code == 2


def test_bad_elevation_and_unwritable_plot_folder_exit_2(capsys, tmp_path):
    code, _, err = run(capsys, "simulate", "--model", "superbit", "--duration", "12",
                       "--elevation", "95")
    assert code == 2 and "elevation_deg" in err and "internal" not in err
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    code, _, err = run(capsys, "simulate", "--model", "superbit", "--sensors", "ideal",
                       "--duration", "12", "--plot", str(blocker / "figs"))
    assert code == 2 and "cannot write the figures" in err
