"""JSON Schemas of the YAML specs, generated from their pydantic models, for editors.

``KINDS`` maps a spec kind to ``"module:Class"``; a kind whose module is not part of this
build (``trade`` until ``fgs_verify.trade.spec`` exists) is reported as not available.
Every property without a description whose name ends in a unit (``duration_s``,
``arw_deg_per_sqrt_h``) gets ``Unit: ...`` from the name. The generated files are shipped
in ``fgs_verify/schemas/<kind>.schema.json`` (a test keeps them equal to the generator).

Editors: a spec file starting with
``# yaml-language-server: $schema=../.fgs-verify/schemas/<kind>.schema.json`` is completed
and checked by the YAML language server (VS Code's YAML extension) offline; the path is
relative to the file, so the project keeps the schemas in ``.fgs-verify/schemas/``
(``fgs-verify schema --out .fgs-verify/schemas``, also done by ``fgs-verify new``).
"""

from __future__ import annotations

import importlib
import json
import re
from pathlib import Path

from ..errors import FgsVerifyError
from ..verify.scaffold import PROJECT_SCHEMA_DIR

KINDS = {
    "requirement": "fgs_verify.verify.schema:RequirementSpec",
    "case": "fgs_verify.verify.schema:CaseSpec",
    "objectives": "fgs_verify.verify.schema:ObjectivesFile",
    "model": "fgs_verify.spec.model:ModelSpec",
    "trade": "fgs_verify.trade.spec:TradeSpec",
    "results": "fgs_verify.trace.document:ResultsDocument",
}
#: Project folder of each kind's files (``objectives``: ``requirements/_*.yaml``).
FOLDERS = {"requirement": "requirements", "case": "verification", "objectives": "requirements",
           "model": "models", "trade": "trades", "results": "reports"}
#: The dialect pydantic generates (``$defs``, ``prefixItems``): JSON Schema 2020-12.
DRAFT = "https://json-schema.org/draft/2020-12/schema"

_UNITS = {"s": "s", "ms": "ms", "hz": "Hz", "deg": "deg", "rad": "rad", "mrad": "mrad",
          "urad": "µrad", "arcsec": "arcsec", "arcsec2": "arcsec²", "mas": "mas", "m": "m",
          "mm": "mm", "um": "µm", "nm": "nm", "px": "px", "h": "h", "s2": "s²"}


class SchemaUnavailable(FgsVerifyError):
    """A spec kind whose model is not part of this build."""

    exit_code = 2


def model_class(kind: str):
    """The pydantic class of ``kind``, or None when its module is not in this build."""
    module_name, _, cls_name = KINDS[kind].partition(":")
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name and module_name.startswith(exc.name):
            return None
        raise
    return getattr(module, cls_name, None)


def available_kinds() -> list[str]:
    """Kinds whose model exists in this build, in ``KINDS`` order."""
    return [k for k in KINDS if model_class(k) is not None]


def unit_from_name(name: str) -> str | None:
    """The unit a field name ends in: ``duration_s`` -> ``s``, ``arw_deg_per_sqrt_h`` ->
    ``deg/√h``, ``ki_per_s`` -> ``1/s``, ``natural_frequency_rad_s`` -> ``rad/s`` (two
    units in a row divide, the project's naming convention)."""
    parts = name.lower().split("_")
    tail: list[str] = []
    for p in reversed(parts[1:]):
        if p in _UNITS or p in ("per", "sqrt"):
            tail.insert(0, p)
        else:
            break
    while tail and tail[-1] in ("per", "sqrt"):
        tail.pop()
    if not tail:
        return None
    text, pending, after_unit = "", "", False
    for p in tail:
        if p == "per":
            text, pending, after_unit = (text or "1") + "/", "", False
        elif p == "sqrt":
            pending = "√"
        else:
            text += ("/" if after_unit else "") + pending + _UNITS[p]
            pending, after_unit = "", True
    return text


def _annotate(node) -> None:
    if isinstance(node, dict):
        for name, prop in (node.get("properties") or {}).items():
            unit = unit_from_name(name)
            if unit and isinstance(prop, dict):
                desc = prop.get("description", "").rstrip()
                if not re.search(rf"(?<!\w){re.escape(unit)}(?!\w)", desc):
                    sep = "" if not desc else (" " if desc.endswith((".", ";", ":")) else ". ")
                    prop["description"] = f"{desc}{sep}Unit: {unit}."
        for value in node.values():
            _annotate(value)
    elif isinstance(node, list):
        for value in node:
            _annotate(value)


def json_schema(kind: str) -> dict:
    """The JSON Schema (2020-12) of ``kind``'s YAML files."""
    if kind not in KINDS:
        raise SchemaUnavailable(f"unknown spec kind {kind!r} (known: {', '.join(KINDS)})")
    cls = model_class(kind)
    if cls is None:
        raise SchemaUnavailable(f"the {kind} schema is not available in this build "
                                f"({KINDS[kind]} is missing)")
    schema = cls.model_json_schema(mode="validation")
    _annotate(schema)
    return {"$schema": DRAFT, **schema}


def schema_text(kind: str) -> str:
    """``json_schema(kind)`` as the text that is shipped and written."""
    return json.dumps(json_schema(kind), indent=2, ensure_ascii=False) + "\n"


def shipped_schema(kind: str) -> str | None:
    """The schema file shipped in the package for ``kind`` (None when not shipped)."""
    from importlib import resources

    f = resources.files("fgs_verify").joinpath("schemas", f"{kind}.schema.json")
    return f.read_text(encoding="utf-8") if f.is_file() else None


def write_schemas(out_dir: str | Path, kinds: list[str] | None = None) -> list[Path]:
    """Write ``<kind>.schema.json`` for each kind (default: every available one) into
    ``out_dir``; files already equal are left alone. Return the paths written."""
    from .files import write_atomic

    out = Path(out_dir)
    written = []
    for kind in kinds or available_kinds():
        path = out / f"{kind}.schema.json"
        text = schema_text(kind)
        if not (path.is_file() and path.read_text(encoding="utf-8") == text):
            write_atomic(path, text)
            written.append(path)
    return written


def ensure_project_schemas(project_root: str | Path) -> list[Path]:
    """Keep ``<project>/.fgs-verify/schemas/`` current (what the ``$schema`` lines use)."""
    return write_schemas(Path(project_root) / PROJECT_SCHEMA_DIR)
