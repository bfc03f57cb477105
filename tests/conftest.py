"""Shared test fixtures: paths of the repository and its shipped model files."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo_root() -> Path:
    """The repository root (holds models/, requirements/, verification/)."""
    return REPO_ROOT


@pytest.fixture(scope="session")
def superbit_path() -> Path:
    return REPO_ROOT / "models" / "superbit.yaml"


@pytest.fixture(scope="session")
def gigabit_path() -> Path:
    return REPO_ROOT / "models" / "gigabit.yaml"


@pytest.fixture(autouse=True)
def _report_in_one_process(monkeypatch):
    """The reports are rendered in the test's own process (tests monkeypatch the renderers);
    tests/test_render_worker.py checks that the second process gives the same outputs."""
    monkeypatch.setenv("FGS_VERIFY_RENDER_WORKER", "0")


@pytest.fixture(autouse=True)
def _every_note_shown(monkeypatch):
    """Design remarks shown once per project (``fgs_verify.notes_once``) are shown every time
    in the tests, whatever earlier tests recorded; tests/test_cli_small_defects.py checks the
    once-per-project behaviour."""
    monkeypatch.setenv("FGS_VERIFY_NOTES", "always")
