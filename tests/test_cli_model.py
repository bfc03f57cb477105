"""`fgs-verify model show` and the CLI's help, through main(argv)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fgs_verify.cli import build_parser, main


def _json(capsys, argv):
    code = main(argv)
    out = capsys.readouterr().out
    assert code == 0
    return json.loads(out)


def test_model_show_json_keys(capsys, repo_root):
    data = _json(capsys, ["--project", str(repo_root), "model", "show", "gigabit", "--json"])
    jm = np.array(data["los_jacobian_m_per_rad"])
    ja = np.array(data["los_jacobian_arcsec_per_rad"])
    assert jm.shape == ja.shape == (2, 2)
    np.testing.assert_allclose(ja, jm * data["plate_scale_arcsec_per_m"])
    assert set(data["settling_time_ms"]) == {"2%", "5%"}
    assert data["settling_time_ms"]["5%"] < data["settling_time_ms"]["2%"]
    assert data["bandwidth_hz"] > 100.0
    assert 0 < data["nonlinearity_max_um"] < 5


def test_gigabit_is_faster_than_superbit_under_literal_reading(capsys, repo_root):
    sb = _json(capsys, ["--project", str(repo_root), "model", "show", "superbit", "--json"])
    gb = _json(capsys, ["--project", str(repo_root), "model", "show", "gigabit", "--json"])
    ratio = sb["settling_time_ms"]["2%"] / gb["settling_time_ms"]["2%"]
    assert ratio == pytest.approx(1.5, rel=2e-3)
    assert gb["bandwidth_hz"] / sb["bandwidth_hz"] == pytest.approx(1.5, rel=2e-3)
    assert any("contradicts" in w for w in gb["warnings"])


def test_model_show_by_path_text(capsys, superbit_path):
    assert main(["model", "show", str(superbit_path)]) == 0
    out = capsys.readouterr().out
    for needle in ("m/rad", "arcsec/rad", "ms (2 %)", "ms (5 %)", "Hz", "µm", "overshoot"):
        assert needle in out


def _all_subparsers(parser, prefix=()):
    import argparse

    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield prefix + (name,), sub
                yield from _all_subparsers(sub, prefix + (name,))


def test_every_help_explains_itself(capsys):
    assert main.__doc__
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    top = capsys.readouterr().out
    assert "Exit codes" in top
    for path, sub in _all_subparsers(build_parser()):
        with pytest.raises(SystemExit) as exc:
            main(list(path) + ["--help"])
        assert exc.value.code == 0
        text = capsys.readouterr().out
        assert sub.description, f"'{' '.join(path)}' has no description"
        assert len(text) > 80


def test_unknown_subcommand_exits_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["frobnicate"])
    assert exc.value.code == 2
    assert "--help" in capsys.readouterr().err


def test_no_command_prints_help_and_exits_2(capsys):
    assert main([]) == 2
    assert "COMMAND" in capsys.readouterr().out


def test_model_show_lists_the_named_readings(capsys, repo_root, gigabit_path, tmp_path):
    data = _json(capsys, ["--project", str(repo_root), "model", "show", "gigabit", "--json"])
    settings = {c["setting"]: c["value"] for c in data["choices"]}
    assert settings["fsm.natural_frequency_scale"] == "multiply 1.5"
    assert settings["fsm.range_reading"].startswith("plus_minus")
    # the other reading of the frequency scaling is reported as such
    text = gigabit_path.read_text().replace("direction: multiply", "direction: divide", 1)
    other = tmp_path / "gigabit_divide.yaml"
    other.write_text(text)
    data = _json(capsys, ["model", "show", str(other), "--json"])
    settings = {c["setting"]: c["value"] for c in data["choices"]}
    assert settings["fsm.natural_frequency_scale"] == "divide 1.5"
    assert data["natural_frequency_rad_s"][0] == pytest.approx(700.0 / 1.5)
