"""Find and load model files: ``models/NAME.yaml`` in the project, or a path."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..errors import NO_PLACE, Issue, SpecError
from .model import ModelSpec
from .validation import validate_document
from .yaml_source import YamlDocument, load_yaml


@dataclass(frozen=True)
class LoadedModel:
    """A validated model spec together with the document it came from."""

    spec: ModelSpec
    document: YamlDocument

    @property
    def path(self) -> str:
        return self.document.path


def resolve_model_path(name_or_path: str, project_dir: str | Path = ".") -> Path:
    """``name_or_path`` if it is a file, else ``<project>/models/<name>.yaml``.

    Raises :class:`SpecError` listing the available models when neither exists.
    """
    p = Path(name_or_path)
    if p.is_file():
        return p
    models_dir = Path(project_dir) / "models"
    for candidate in (models_dir / name_or_path, models_dir / f"{name_or_path}.yaml",
                      models_dir / f"{name_or_path}.yml"):
        if candidate.is_file():
            return candidate
    available = sorted(q.stem for q in models_dir.glob("*.yaml")) if models_dir.is_dir() else []
    hint = f"; available in {models_dir}: {', '.join(available)}" if available else (
        f"; no models found in {models_dir.resolve()} (use --project DIR or give a path)")
    raise SpecError(Issue(str(name_or_path), *NO_PLACE, f"model {name_or_path!r} not found{hint}"))


def load_model(name_or_path: str | Path, project_dir: str | Path = ".") -> LoadedModel:
    """Resolve, parse and validate a model file; :class:`SpecError` lists every problem."""
    path = resolve_model_path(str(name_or_path), project_dir)
    doc = load_yaml(path)
    spec = validate_document(doc, ModelSpec)
    return LoadedModel(spec=spec, document=doc)
