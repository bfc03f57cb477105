"""Model names resolve in the project, then among the built-in models; paths resolve from
the file that names them; nothing is looked up in the current folder by name."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from fgs_verify.builtin_project import builtin_model_names, is_builtin
from fgs_verify.cli import main
from fgs_verify.errors import SpecError
from fgs_verify.spec.loader import resolve_model_path
from fgs_verify.verify import load_project

from verify_builders import copy_shipped_project


def test_builtin_models_exist():
    assert builtin_model_names() == ["gigabit", "superbit"]


def test_a_stray_file_in_the_current_folder_changes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "gigabit").write_text("name: not a model\n")
    path = resolve_model_path("gigabit", tmp_path / "no-project")
    assert is_builtin(path) and path.name == "gigabit.yaml"


def test_the_project_model_wins_over_the_builtin(tmp_path, repo_root, capsys):
    proj = tmp_path / "proj"
    (proj / "models").mkdir(parents=True)
    text = (repo_root / "models" / "superbit.yaml").read_text()
    (proj / "models" / "superbit.yaml").write_text(text)
    assert resolve_model_path("superbit", proj) == proj / "models" / "superbit.yaml"
    assert main(["--project", str(proj), "model", "show", "superbit", "--json"]) == 0
    err = capsys.readouterr().err
    assert f"model {proj / 'models' / 'superbit.yaml'}" in err and "built-in" not in err


def test_without_a_project_the_builtin_is_used_and_named(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["model", "show", "gigabit", "--json"]) == 0
    out = capsys.readouterr()
    assert "fgs-verify: model built-in gigabit" in out.err
    assert json.loads(out.out)["los_jacobian_m_per_rad"]


def test_unknown_model_lists_project_and_builtin(tmp_path, capsys):
    assert main(["--project", str(tmp_path), "model", "show", "gigabyte"]) == 2
    err = capsys.readouterr().err
    assert "gigabyte: error: model 'gigabyte' not found" in err
    assert "built-in: gigabit, superbit" in err and "Traceback" not in err


def test_a_300_character_name_is_a_clear_error(tmp_path, capsys):
    name = "g" * 300
    assert main(["--project", str(tmp_path), "model", "show", name]) == 2
    err = capsys.readouterr().err
    assert "not a model name" in err and "300 characters" in err
    assert main(["--project", str(tmp_path), "model", "show", "x" * 300 + ".yaml"]) == 2
    assert "Traceback" not in capsys.readouterr().err


@pytest.fixture
def proj(tmp_path) -> Path:
    return copy_shipped_project(tmp_path / "proj")


def _set_model(proj: Path, case: str, value: str) -> Path:
    p = proj / "verification" / f"{case}.yaml"
    p.write_text(p.read_text().replace("model: gigabit", f"model: {value}", 1))
    return p


def test_a_case_model_path_is_relative_to_the_case_file(proj):
    (proj / "design").mkdir()
    shutil.copy(proj / "models" / "gigabit.yaml", proj / "design" / "local.yaml")
    _set_model(proj, "VC-OTA-020-01", "../design/local.yaml")
    project = load_project(proj)
    assert not project.errors, [i.format() for i in project.errors]
    case = project.cases["VC-OTA-020-01"]
    assert Path(case.model_path).resolve() == (proj / "design" / "local.yaml").resolve()


def test_a_case_model_path_outside_the_project_is_refused_in_the_case(proj):
    case = _set_model(proj, "VC-OTA-020-01", "../../../../etc/hostname")
    errors = [i for i in load_project(proj).errors]
    assert any(i.path == str(case) and "leads outside the project" in i.message
               for i in errors), [i.format() for i in errors]
    assert not any("hostname" in i.path for i in errors)


def test_a_case_with_a_300_character_model_path_is_located(proj):
    case = _set_model(proj, "VC-OTA-020-01", "m" * 300 + ".yaml")
    errors = load_project(proj).errors
    assert errors and all(i.path == str(case) for i in errors)
    assert "model file not found" in errors[0].message or "cannot be used" in errors[0].message


def test_resolution_errors_are_spec_errors(tmp_path):
    with pytest.raises(SpecError, match="empty model name"):
        resolve_model_path("  ", tmp_path)
