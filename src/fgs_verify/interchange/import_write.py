"""Turn imported records into file writes: new, changed (with a field-level diff) or
unchanged; nothing existing is overwritten unless asked (``update``).

Requirements go to ``requirements/<ID>.yaml``, objectives into
``requirements/_science_objectives.yaml`` (merged by id with the objectives already there).
Updating an existing requirement replaces what the source owns (id, title, statement,
rationale, source, notes, parents, tags, attributes) and keeps what it does not give:
criteria and status stay unless the source has criteria; a method that came from the
profile's default does not replace one in the file. Files are written atomically.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import yaml
from pydantic import ValidationError

from ..spec.yaml_source import load_yaml
from ..verify.scaffold import schema_modeline
from ..verify.schema import CaseSpec, Objective, RequirementSpec
from .files import write_atomic
from .reqif_import import ImportResult, Record

OBJECTIVES_FILE = "_science_objectives.yaml"
#: Keys an import owns: absent from the source means removed.
_OWNED = ("id", "title", "statement", "rationale", "source", "notes", "parents", "tags",
          "attributes")


class _Dumper(yaml.SafeDumper):
    """Block style; multi-line strings as ``|`` literals."""


def _str(dumper, value: str):
    style = "|" if "\n" in value else None
    return dumper.represent_scalar("tag:yaml.org,2002:str", value, style=style)


_Dumper.add_representer(str, _str)


def dump_yaml(data) -> str:
    """YAML text of plain data (keys in order, unicode kept)."""
    return yaml.dump(data, Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=92,
                     default_flow_style=False)


@dataclass
class FileChange:
    """One planned write."""

    path: Path
    status: str                        # "new" | "changed" | "unchanged"
    text: str                          # the full new content
    diff: list[str] = field(default_factory=list)


def _fmt(value) -> str:
    text = yaml.safe_dump(value, default_flow_style=True, allow_unicode=True,
                          width=10**6).strip()
    text = text[:-4].strip() if text.endswith("\n...") or text.endswith(" ...") else text
    return text if len(text) <= 100 else text[:97] + "..."


def field_diff(old, new, prefix: str = "") -> list[str]:
    """``+ key: value`` / ``- key: value`` / ``~ key: old -> new`` per changed leaf field
    (mappings by key, lists by position: ``criteria[0].threshold``)."""
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for key in list(old) + [k for k in new if k not in old]:
            name = f"{prefix}.{key}" if prefix else str(key)
            if key not in new:
                out.append(f"- {name}: {_fmt(old[key])}")
            elif key not in old:
                out.append(f"+ {name}: {_fmt(new[key])}")
            else:
                out += field_diff(old[key], new[key], name)
        return out
    if isinstance(old, list) and isinstance(new, list) and old != new:
        out = []
        for i in range(max(len(old), len(new))):
            name = f"{prefix}[{i}]"
            if i >= len(new):
                out.append(f"- {name}: {_fmt(old[i])}")
            elif i >= len(old):
                out.append(f"+ {name}: {_fmt(new[i])}")
            else:
                out += field_diff(old[i], new[i], name)
        return out
    return [] if old == new else [f"~ {prefix}: {_fmt(old)} -> {_fmt(new)}"]


def _normal(data, model):
    """``data`` as the loader reads it (``0.7`` and ``'0.7'`` thresholds are one value), so
    that only real changes count; ``data`` itself when it does not validate."""
    try:
        return model.model_validate(data).model_dump(mode="json", exclude_defaults=True)
    except (ValidationError, TypeError, ValueError):
        return data


def _header(source: str, rec: Record, command: str) -> str:
    note = ("# No machine-readable criteria yet: add `criteria:` (see `fgs-verify new "
            "requirement`)\n# and cases, then change the status.\n"
            if "criteria" not in rec.data else "")
    return (schema_modeline("requirement")
            + f"# Imported by `fgs-verify {command}` from {Path(source).name}.\n" + note)


def _merge(old: dict, new: Record) -> dict:
    keep_source = "criteria" in new.data
    merged = {k: v for k, v in old.items() if k not in _OWNED or k in new.data}
    for key, value in new.data.items():
        if key in ("criteria", "status") and not keep_source and key in old:
            continue
        if key in new.defaulted and key in old:
            continue
        merged[key] = value
    return merged


def _existing(path: Path) -> dict | None:
    if not path.exists():
        return None
    data = load_yaml(path).data     # a broken file stops the import (located)
    return data if isinstance(data, dict) else {}


def _requirement_change(root: Path, rec: Record, source: str, command: str) -> FileChange:
    path = root / "requirements" / f"{rec.id}.yaml"
    old = _existing(path)
    if old is None:
        return FileChange(path, "new", _header(source, rec, command) + dump_yaml(rec.data))
    merged = _merge(old, rec)
    diff = field_diff(_normal(old, RequirementSpec), _normal(merged, RequirementSpec))
    status = "changed" if diff else "unchanged"
    return FileChange(path, status, schema_modeline("requirement") + dump_yaml(merged),
                      diff)


def _objectives_change(root: Path, recs: list[Record], source: str, command: str
                       ) -> FileChange | None:
    if not recs:
        return None
    path = root / "requirements" / OBJECTIVES_FILE
    old = _existing(path)
    old_list = [o for o in (old or {}).get("objectives", []) or [] if isinstance(o, dict)]
    by_id = {r.id: {**r.data, **({"parents": r.parents} if r.parents else {})} for r in recs}
    merged = [by_id.pop(o.get("id"), o) for o in old_list] + list(by_id.values())
    header = (schema_modeline("objectives")
              + f"# Science objectives (imported by `fgs-verify {command}` from "
                f"{Path(source).name}).\n")
    text = header + dump_yaml({"objectives": merged})
    if old is None:
        return FileChange(path, "new", text)
    diff = field_diff({o.get("id"): _normal(o, Objective) for o in old_list},
                      {o.get("id"): _normal(o, Objective) for o in merged})
    return FileChange(path, "changed" if diff else "unchanged", text,
                      [d[:2] + "objectives." + d[2:] for d in diff])


def plan(result: ImportResult, root: Path, source: str, command: str = "import reqif"
         ) -> list[FileChange]:
    """Every write an import would make into project folder ``root``."""
    changes = [_requirement_change(root, r, source, command) for r in result.requirements]
    obj = _objectives_change(root, result.objectives, source, command)
    return changes + ([obj] if obj else [])


def case_change(root: Path, ident: str, text: str, data: dict) -> FileChange:
    """The write of ``verification/<ident>.yaml`` (``text``; ``data`` what it holds)."""
    path = root / "verification" / f"{ident}.yaml"
    old = _existing(path)
    if old is None:
        return FileChange(path, "new", text)
    diff = field_diff(_normal(old, CaseSpec), _normal(data, CaseSpec))
    return FileChange(path, "changed" if diff else "unchanged", text, diff)


def apply(changes: list[FileChange], *, update: bool) -> list[FileChange]:
    """Write the new files and, with ``update``, the changed ones; return those written."""
    written = []
    for ch in changes:
        if ch.status == "new" or (ch.status == "changed" and update):
            write_atomic(ch.path, ch.text)
            written.append(ch)
    return written


