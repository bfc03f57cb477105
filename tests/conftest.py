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
