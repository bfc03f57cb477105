"""Find and load model files: ``models/NAME.yaml`` in the project, a built-in model, or a path."""

from __future__ import annotations

import re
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


#: A model NAME (as opposed to a path): letters, digits, ``_ . -``; at most 100 characters.
MODEL_NAME_PATTERN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,99}$")


def is_model_path(ref: str) -> bool:
    """True when ``ref`` names a file (has a folder part or a .yaml/.yml suffix), False when
    it is a model name to look up."""
    return ("/" in ref or "\\" in ref or ref.endswith((".yaml", ".yml"))
            or ref.startswith("."))


def _is_file(p: Path, ref: str) -> bool:
    try:
        return p.is_file()
    except OSError as exc:   # e.g. ENAMETOOLONG
        raise SpecError(Issue(_short(ref), *NO_PLACE, f"model path cannot be used: "
                                                      f"{exc.strerror or exc}")) from None


def _short(ref: str, limit: int = 160) -> str:
    """``ref`` for a message: a very long one keeps its end (the file name) and its length."""
    return ref if len(ref) <= limit else f"...{ref[-limit:]} ({len(ref)} characters)"


def resolve_model_path(name_or_path: str, project_dir: str | Path = ".", *,
                       relative_to: str | Path | None = None) -> Path:
    """The model file that ``name_or_path`` means.

    A **name** (``gigabit``) is looked up in ``<project>/models/NAME.yaml`` (or ``.yml``),
    then among the built-in models shipped with the package — never in the current folder,
    so a stray file called ``gigabit`` there changes nothing. A **path** (it has a folder
    part or a ``.yaml`` suffix) is taken relative to ``relative_to`` (the folder of the file
    that names it) or, without one (the command line), to the current folder.

    Raises :class:`SpecError` naming what was searched and what is available.
    """
    from ..builtin_project import builtin_model_names, builtin_model_path

    ref = str(name_or_path)
    if not ref.strip():
        raise SpecError(Issue("<model>", *NO_PLACE, "empty model name; give a name such as "
                                                    "gigabit or a path to a YAML file"))
    if is_model_path(ref):
        p = Path(ref)
        if not p.is_absolute() and relative_to is not None:
            p = Path(relative_to) / p
        if _is_file(p, ref):
            return p
        raise SpecError(Issue(_short(ref), *NO_PLACE, f"model file not found (looked for "
                                                      f"{_short(str(p))})"))
    if not MODEL_NAME_PATTERN.match(ref):
        raise SpecError(Issue(_short(ref), *NO_PLACE, "not a model name (letters, digits, "
                                                      "'_', '.', '-'; at most 100 characters) "
                                                      "nor a path to a .yaml file"))
    models_dir = Path(project_dir) / "models"
    for candidate in (models_dir / f"{ref}.yaml", models_dir / f"{ref}.yml"):
        if _is_file(candidate, ref):
            return candidate
    builtin = builtin_model_path(ref)
    if builtin is not None:
        return builtin
    local = sorted(q.stem for q in models_dir.glob("*.y*ml")) if models_dir.is_dir() else []
    where = (f"in {models_dir}: {', '.join(local)}; " if local
             else f"no models in {models_dir.resolve()}; ")
    raise SpecError(Issue(ref, *NO_PLACE, f"model {ref!r} not found ({where}built-in: "
                                          f"{', '.join(builtin_model_names()) or 'none'})"))


def describe_model_file(path: str | Path) -> str:
    """How to name a model file to the user: ``built-in gigabit`` or the path."""
    from ..builtin_project import is_builtin

    return f"built-in {Path(path).stem} ({path})" if is_builtin(path) else str(path)


def load_model(name_or_path: str | Path, project_dir: str | Path = ".", *,
               overrides=()) -> LoadedModel:
    """Resolve, parse and validate a model file; :class:`SpecError` lists every problem.

    ``overrides``: :class:`~fgs_verify.spec.overrides.Override` values (``--set``) applied
    before validation; their problems are located at ``--set PATH``.
    """
    path = resolve_model_path(str(name_or_path), project_dir)
    doc = load_yaml(path)
    if overrides:
        from .overrides import apply_overrides
        doc = apply_overrides(doc, overrides)
    spec = validate_document(doc, ModelSpec)
    if spec.uncertainty is not None:
        from .uncertainty_check import check_uncertainty
        issues = check_uncertainty(spec, doc)
        if issues:
            raise SpecError(issues)
    return LoadedModel(spec=spec, document=doc)
