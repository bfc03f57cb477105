"""The example project shipped inside the package: the built-in models and GigaBIT's specs.

The repository's ``models/``, ``requirements/``, ``verification/`` and ``trades/`` are the
single source; ``src/fgs_verify/example_project/`` links to them and the wheel carries their
YAML files as package data. So after ``pip install fgs-verify`` a user has the ``superbit``
and ``gigabit`` models (``--model NAME`` falls back to them when the project has no
``models/NAME.yaml``) and ``fgs-verify init`` can write a ready project.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

#: The folders of a project, in the order ``init`` writes them.
PROJECT_FOLDERS = ("models", "requirements", "verification", "trades", "validation")


def example_project_dir() -> Path:
    """The folder of the shipped example project (a real directory of the installed package)."""
    return Path(str(resources.files("fgs_verify").joinpath("example_project")))


def builtin_models_dir() -> Path:
    """Where the built-in model files are."""
    return example_project_dir() / "models"


def builtin_model_names() -> list[str]:
    """Names of the built-in models (``gigabit``, ``superbit``), sorted."""
    folder = builtin_models_dir()
    return sorted(p.stem for p in folder.glob("*.yaml")) if folder.is_dir() else []


def builtin_model_path(name: str) -> Path | None:
    """The built-in model file called ``name``, or None."""
    p = builtin_models_dir() / f"{name}.yaml"
    return p if p.is_file() else None


def is_builtin(path: str | Path) -> bool:
    """True when ``path`` is one of the package's own files."""
    # absolute, not resolved: in a source checkout the example folders are links to the
    # repository's own folders, which are project files, not built-in ones
    try:
        Path(os.path.abspath(path)).relative_to(os.path.abspath(example_project_dir()))
    except ValueError:
        return False
    return True


def example_files() -> list[tuple[str, Path]]:
    """(project-relative path, source file) of every shipped example file, sorted."""
    root = example_project_dir()
    out = []
    for folder in PROJECT_FOLDERS:
        d = root / folder
        if d.is_dir():
            out.extend((f"{folder}/{p.name}", p) for p in sorted(d.glob("*.yaml")))
    return out
