"""Command-line overrides of model fields: ``--set PATH=VALUE``.

``PATH`` is a dotted path of field names (list items by index:
``sensors.fsc.cameras.0.centroid_noise_arcsec``); ``VALUE`` is read as YAML (a scalar or a
flow collection: ``0.0005``, ``true``, ``[1, 2]``, ``{x: 1, y: 2}``), with the YAML 1.2
reading of numbers such as ``5e-4`` (PyYAML's YAML 1.1 would keep them as text).

::

    ov = parse_set("sensors.gyro.arw_deg_per_sqrt_h=0.0005")      # -> Override
    doc2 = apply_overrides(doc, [ov])                             # -> YamlDocument
    spec = validate_document(doc2, ModelSpec)                     # errors located at --set

A path is checked against the schema (the pydantic fields at each level, so an optional
section absent from the file can still be set) before anything is replaced; an unknown name
lists the close matches. The new document's problems inside an overridden value are located
at ``--set PATH`` instead of a file line, with the same message a file would get.
"""

from __future__ import annotations

import copy
import difflib
import re
import types
import typing
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from pydantic import BaseModel

from ..errors import NO_PLACE, Issue, SpecError
from .yaml_source import KeyPath, YamlDocument, parse_yaml_value

#: Text YAML 1.1 reads as a string but any reader of "5e-4" means as a number.
_FLOAT_RE = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+$")
_EXAMPLE = "e.g. --set sensors.gyro.arw_deg_per_sqrt_h=0.0005"


@dataclass(frozen=True)
class Override:
    """One ``--set``: the key path (str keys, int list indices) and the parsed value."""

    path: tuple[str | int, ...]
    value: Any
    text: str = ""

    @property
    def path_text(self) -> str:
        """The dotted path as written (``sensors.fsc.cameras.0.latency_s``)."""
        return ".".join(str(p) for p in self.path)

    @property
    def label(self) -> str:
        """Where problems with this override are reported: ``--set PATH``."""
        return f"--set {self.path_text}"

    def to_json(self) -> dict:
        """``{"path": dotted path, "value": value}`` for provenance records."""
        return {"path": self.path_text, "value": self.value}


def _yaml12_numbers(value: Any) -> Any:
    if isinstance(value, str) and _FLOAT_RE.match(value.strip()):
        return float(value)
    if isinstance(value, list):
        return [_yaml12_numbers(v) for v in value]
    if isinstance(value, dict):
        return {k: _yaml12_numbers(v) for k, v in value.items()}
    return value


def parse_path(text: str, where: str = "--set") -> tuple[str | int, ...]:
    """``"a.b.0.c"`` -> ``("a", "b", 0, "c")``; :class:`SpecError` for an empty part."""
    parts = text.strip().split(".")
    if not text.strip() or any(not p.strip() for p in parts):
        raise SpecError(Issue(where, *NO_PLACE, f"invalid path {text!r}: dotted field names, "
                                                f"list items by index ({_EXAMPLE})"))
    return tuple(int(p) if p.strip().isdigit() else p.strip() for p in parts)


def parse_value(text: str, where: str) -> Any:
    """A YAML scalar or flow collection (``0.5``, ``true``, ``[1, 2]``, ``{x: 1}``), read
    with the spec files' loader (same tags, alias and size limits, located errors)."""
    return _yaml12_numbers(parse_yaml_value(text, where))


def parse_set(text: str) -> Override:
    """Parse ``PATH=VALUE``; :class:`SpecError` (exit 2) when it is not of that form."""
    path_text, sep, value_text = text.partition("=")
    if not sep:
        raise SpecError(Issue("--set", *NO_PLACE, f"expected PATH=VALUE, got {text!r} "
                                                  f"({_EXAMPLE})"))
    path = parse_path(path_text)
    value = parse_value(value_text.strip(), f"--set {path_text.strip()}")
    return Override(path=path, value=value, text=text)


# --- the schema at a path ---------------------------------------------------------------------

def _members(ann: Any) -> list[Any]:
    """The alternatives an annotation allows, ``Annotated``/``Optional`` unwrapped."""
    origin = typing.get_origin(ann)
    if origin is typing.Annotated:
        return _members(typing.get_args(ann)[0])
    if origin in (typing.Union, types.UnionType):
        return [m for a in typing.get_args(ann) for m in _members(a)]
    return [] if ann is type(None) else [ann]


def _where(prefix: Sequence[str | int]) -> str:
    return ".".join(str(p) for p in prefix) if prefix else "the top level"


def check_path(schema: type[BaseModel], path: Sequence[str | int]) -> None:
    """Raise :class:`SpecError` (located at ``--set PATH``) when ``path`` names no field of
    ``schema``; an unknown name lists the close matches among the fields at its level."""
    label = "--set " + ".".join(str(p) for p in path)
    current: list[Any] = [schema]
    for i, part in enumerate(path):
        prefix = path[:i]
        nxt: list[Any] = []
        names: list[str] = []
        kinds: set[str] = set()
        for ann in (m for a in current for m in _members(a)):
            if ann is Any:
                return
            origin = typing.get_origin(ann)
            if isinstance(ann, type) and issubclass(ann, BaseModel):
                kinds.add("section")
                names += [n for n in ann.model_fields if n not in names]
                if isinstance(part, str) and part in ann.model_fields:
                    nxt.append(ann.model_fields[part].annotation)
            elif origin in (list, tuple):
                kinds.add("list")
                if isinstance(part, int):
                    args = typing.get_args(ann)
                    nxt.append(args[0] if args else Any)
            elif origin is dict:
                kinds.add("mapping")
                args = typing.get_args(ann)
                nxt.append(args[1] if len(args) == 2 else Any)
            else:
                kinds.add("value")
        if nxt:
            current = nxt
            continue
        if "section" in kinds and isinstance(part, str):
            close = difflib.get_close_matches(part, names, n=3, cutoff=0.6)
            close += [n for n in names if n.startswith(part) and n not in close][:3 - len(close)]
            hint = (f"did you mean {', '.join(repr(c) for c in close)}?" if close else
                    f"fields there: {', '.join(names)}")
            msg = f"unknown field {part!r} in {_where(prefix)}; {hint}"
        elif "list" in kinds:
            msg = (f"{_where(prefix)} is a list: name an item by its index, e.g. "
                   f"{'.'.join(str(p) for p in prefix)}.0")
        elif "section" in kinds:
            msg = f"{_where(prefix)} is a section, not a list; name a field: {', '.join(names)}"
        else:
            msg = f"{_where(prefix)} is a single value: it has no field {part!r}"
        raise SpecError(Issue(label, *NO_PLACE, msg))


# --- applying ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class OverriddenDocument(YamlDocument):
    """A :class:`YamlDocument` whose values under ``sources`` came from the command line:
    problems there are located at the override (``--set PATH``), not at a file line."""

    sources: dict[KeyPath, str] = field(default_factory=dict)

    def _source(self, key_path: KeyPath) -> tuple[str, bool] | None:
        kp = tuple(key_path)
        for n in range(len(kp), -1, -1):      # inside an overridden value (or a new section)
            if kp[:n] in self.sources:
                return self.sources[kp[:n]], True
        below = [label for p, label in self.sources.items() if p[:len(kp)] == kp]
        return (below[0], False) if below else None   # a section holding an override

    def issue(self, key_path: KeyPath, message: str, severity: str = "error",
              at_key: bool = False) -> Issue:
        found = self._source(key_path)
        if found is None or (not found[1] and (at_key or message.startswith("missing"))):
            return super().issue(key_path, message, severity, at_key)
        label, inside = found
        if not inside:
            line, col = self.locate(key_path)
            message += f" (the section at {self.path}:{line}:{col}, with this override)"
        return Issue(label, *NO_PLACE, message, severity)


def _assign(data: Any, ov: Override, file: str, created: list[KeyPath]) -> Any:
    """``data`` with ``ov.value`` at ``ov.path`` (missing sections created, recorded)."""
    if not isinstance(data, dict):
        data = {}
    node = data
    for i, part in enumerate(ov.path[:-1]):
        nxt_key = ov.path[i + 1]
        child = node[part] if _has(node, part) else None
        if child is None:
            child = [] if isinstance(nxt_key, int) else {}
            created.append(ov.path[:i + 1])
            _put(node, part, child, ov, file)
        elif not isinstance(child, (dict, list)):
            raise SpecError(Issue(ov.label, *NO_PLACE, f"{_where(ov.path[:i + 1])} is "
                                                       f"{child!r} in {file}, not a section; "
                                                       "set it as a whole"))
        node = child
    _put(node, ov.path[-1], copy.deepcopy(ov.value), ov, file)
    return data


def _has(node: dict | list, key: str | int) -> bool:
    if isinstance(node, list):
        return isinstance(key, int) and key < len(node)
    return key in node


def _put(node: dict | list, key: str | int, value: Any, ov: Override, file: str) -> None:
    if isinstance(node, list):
        if not isinstance(key, int) or key >= len(node):
            n = len(node)
            raise SpecError(Issue(ov.label, *NO_PLACE,
                                  f"index {key} out of range: the list has {n} item(s) in "
                                  f"{file}" + (f" (indices 0..{n - 1})" if n else "")
                                  + "; set the whole list to add items"))
    node[key] = value


def override_data(data: Any, overrides: Iterable[Override], file: str = "") -> Any:
    """A deep copy of ``data`` with the overrides in place, without locations or path
    checks (the fast path for many variants of one document whose paths were checked)."""
    data = copy.deepcopy(data)
    for ov in overrides:
        data = _assign(data, ov, file, [])
    return data


def apply_overrides(doc: YamlDocument, overrides: Iterable[Override],
                    schema: type[BaseModel] | None = None) -> YamlDocument:
    """A new document with every override's value in place (later overrides win).

    ``schema`` (default :class:`~fgs_verify.spec.model.ModelSpec`) checks each path first.
    Locations of the replaced values (and of sections an override created) point at the
    command line. :class:`SpecError` for a bad path or a path through a plain value.
    """
    overrides = list(overrides)
    if not overrides:
        return doc
    if schema is None:
        from .model import ModelSpec
        schema = ModelSpec
    issues: list[Issue] = []
    for ov in overrides:
        try:
            check_path(schema, ov.path)
        except SpecError as exc:
            issues.extend(exc.issues)
    if issues:
        raise SpecError(issues)
    data = copy.deepcopy(doc.data)
    sources: dict[KeyPath, str] = {}
    for ov in overrides:
        created: list[KeyPath] = []
        data = _assign(data, ov, doc.path, created)
        for kp in [*created, ov.path]:
            sources[tuple(kp)] = ov.label

    def keep(kp: KeyPath) -> bool:
        return not any(kp[:len(p)] == p for p in sources)

    return OverriddenDocument(
        path=doc.path, data=data, text=doc.text, sources=sources,
        locations={k: v for k, v in doc.locations.items() if keep(k)},
        key_locations={k: v for k, v in doc.key_locations.items() if keep(k)})


__all__ = ["OverriddenDocument", "Override", "apply_overrides", "check_path",
           "override_data", "parse_path", "parse_set", "parse_value"]
