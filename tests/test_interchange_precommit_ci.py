"""The pre-commit hook (run for real by ``pre-commit try-repo`` on a repository with a
broken spec) and the CI recipes (parsed: the commands parse with fgs-verify's own CLI, the
artifact paths are the files ``run`` writes, the README carries them verbatim)."""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest
import yaml

from fgs_verify.cli import build_parser
from fgs_verify.report.writer import OUTPUTS

from verify_builders import REPO

HOOKS = REPO / ".pre-commit-hooks.yaml"
GITHUB = REPO / "docs" / "ci" / "github-actions.yml"
GITLAB = REPO / "docs" / "ci" / "gitlab-ci.yml"
REPORTS = {f"reports/{OUTPUTS[k]}" for k in ("junit", "html", "pdf", "json")}


def test_hook_definition():
    (hook,) = yaml.safe_load(HOOKS.read_text())
    assert hook["id"] == "fgs-verify-validate"
    assert hook["entry"] == "fgs-verify validate" and hook["language"] == "python"
    assert hook["pass_filenames"] is False
    files = re.compile(hook["files"])
    for path in ("requirements/GB-FGS-010.yaml", "verification/VC-FGS-010-01.yaml",
                 "models/gigabit.yaml", "trades/gyro.yml", "requirements/_science_objectives.yaml"):
        assert files.search(path), path
    for path in ("README.md", "src/fgs_verify/cli.py", "docs/requirements/x.yaml"):
        assert not files.search(path), path


def _git(cwd: Path, *args: str) -> None:
    env = {**os.environ, "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@example.org",
           "GIT_COMMITTER_NAME": "t", "GIT_COMMITTER_EMAIL": "t@example.org",
           "GIT_CONFIG_GLOBAL": os.devnull, "GIT_CONFIG_SYSTEM": os.devnull}
    subprocess.run(["git", *args], cwd=cwd, env=env, check=True, capture_output=True)


def _dependencies_without_fgs_verify(tmp: Path) -> Path:
    """The test venv's installed packages minus fgs-verify itself, as one folder."""
    deps = tmp / "deps"
    deps.mkdir()
    seen = set()
    for key in ("purelib", "platlib"):
        site = Path(sysconfig.get_paths()[key])
        for entry in site.iterdir():
            name = entry.name.lower()
            if name in seen or "fgs_verify" in name or name.startswith("__editable__"):
                continue
            seen.add(name)
            (deps / entry.name).symlink_to(entry)
    return deps


@pytest.mark.skipif(shutil.which("git") is None, reason="needs git")
def test_pre_commit_try_repo_refuses_a_broken_spec(tmp_path):
    """The real hook: pre-commit clones the hook repository, builds a virtualenv, pip-installs
    fgs-verify from it and runs the entry point.

    A full install pulls numpy, scipy, numba, astropy, WeasyPrint ... from the index (~2 min
    measured here, network-bound), so by default pip installs only fgs-verify itself
    (PIP_NO_DEPS) and the hook finds the test environment's packages on PYTHONPATH, fgs-verify
    excluded (~10 s). FGS_VERIFY_PRECOMMIT_FULL=1 runs the full install instead.
    """
    pytest.importorskip("pre_commit")
    hook_repo = tmp_path / "hook-repo"
    hook_repo.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE", "MANIFEST.in",
                 ".pre-commit-hooks.yaml"):
        if (REPO / name).exists():
            shutil.copy(REPO / name, hook_repo / name)
    shutil.copytree(REPO / "build_backend", hook_repo / "build_backend",   # backend-path
                    ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(REPO / "src", hook_repo / "src", symlinks=True, ignore=shutil.ignore_patterns(
        "__pycache__", "*.egg-info", "*.nbi", "*.nbc"))
    for folder in ("models", "requirements", "verification", "trades"):   # example_project links
        if (REPO / folder).is_dir():
            shutil.copytree(REPO / folder, hook_repo / folder)
    _git(hook_repo, "init", "-q")
    _git(hook_repo, "add", "-A")
    _git(hook_repo, "commit", "-q", "-m", "hook")

    project = tmp_path / "project"
    for folder in ("models", "requirements", "verification"):
        shutil.copytree(REPO / folder, project / folder)
    broken = project / "requirements" / "GB-FGS-020.yaml"
    broken.write_text(broken.read_text().replace("\ntitle:", "\ntitel:", 1))
    _git(project, "init", "-q")
    _git(project, "add", "-A")
    _git(project, "commit", "-q", "-m", "broken spec")

    env = {**os.environ, "PRE_COMMIT_HOME": str(tmp_path / "pre-commit-home")}
    if not os.environ.get("FGS_VERIFY_PRECOMMIT_FULL"):
        # (nor the numba kernels of the wheel and their build dependencies: validate runs none)
        env.update(PIP_NO_DEPS="1", PYTHONPATH=str(_dependencies_without_fgs_verify(tmp_path)),
                   FGS_VERIFY_PRECOMPILE="0")
    run = subprocess.run([sys.executable, "-m", "pre_commit", "try-repo", str(hook_repo),
                          "fgs-verify-validate", "--all-files"], cwd=project, env=env,
                         capture_output=True, text=True, timeout=900, check=False)
    output = run.stdout + run.stderr
    assert run.returncode != 0, output
    line = broken.read_text().splitlines().index(
        next(x for x in broken.read_text().splitlines() if x.startswith("titel:"))) + 1
    assert f"requirements/GB-FGS-020.yaml:{line}:1: error: unknown field 'titel'" in output
    assert "fgs-verify validate" in output and "Failed" in output


def _commands(text: str) -> list[str]:
    return [m.strip() for m in re.findall(r"fgs-verify (?:validate|run|diff|export|import)"
                                           r"[^|>&;\n]*", text)]


def _parses(cmd: str) -> None:
    args = shlex.split(cmd.replace("$", "X"))[1:]
    build_parser().parse_args(args)


def test_github_actions_recipe():
    text = GITHUB.read_text()
    doc = yaml.safe_load(text)
    assert doc.get("on", doc.get(True))          # YAML 1.1 reads the key `on` as True
    steps = doc["jobs"]["verify"]["steps"]
    runs = "\n".join(s.get("run", "") for s in steps)
    assert "fgs-verify validate" in runs and "fgs-verify run --out reports" in runs
    assert ('fgs-verify diff base/results.json reports/results.json --format markdown '
            '>> "$GITHUB_STEP_SUMMARY"') in runs
    upload = next(s for s in steps if s.get("uses", "").startswith("actions/upload-artifact"))
    assert upload["if"] == "always()"
    assert REPORTS <= set(upload["with"]["path"].split())
    verify = next(s for s in steps if s.get("id") == "verify")
    assert verify["continue-on-error"] is True
    assert steps[-1]["if"] == "steps.verify.outcome == 'failure'"
    for cmd in _commands(runs):
        _parses(cmd)


def test_gitlab_ci_recipe():
    doc = yaml.safe_load(GITLAB.read_text())
    job = doc["fgs-verify"]
    script = "\n".join(job["script"])
    assert script.index("fgs-verify validate") < script.index("fgs-verify run --out reports")
    assert "fgs-verify diff base.json reports/results.json --format markdown" in script
    assert job["script"][-1] == "exit $status"
    art = job["artifacts"]
    assert art["when"] == "always" and art["reports"]["junit"] == "reports/junit.xml"
    assert REPORTS <= set(art["paths"])
    for cmd in _commands(script):
        _parses(cmd)


def test_readme_carries_the_recipes_verbatim():
    readme = (REPO / "README.md").read_text()
    for path in (GITHUB, GITLAB):
        assert f"```yaml\n{path.read_text()}```" in readme, path.name
    assert "id: fgs-verify-validate" in readme
