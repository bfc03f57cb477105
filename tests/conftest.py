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
