"""Safe YAML loading that remembers where every value came from.

``load_yaml(path)`` returns a :class:`YamlDocument`: the plain Python data (as
``yaml.safe_load`` would give, so no ``!!python/...`` tags) and a map from each value's
path (a tuple of keys and indices) to its ``(line, col)``, 1-based. Schema errors found
later by pydantic are located with :meth:`YamlDocument.locate`.

Syntax errors, unsafe tags and duplicate keys raise :class:`~fgs_verify.errors.SpecError`
with the file, line and column.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from ..errors import NO_PLACE, Issue, SpecError

Location = tuple[int, int]
KeyPath = tuple[Any, ...]


@dataclass(frozen=True)
class YamlDocument:
    """Parsed YAML data plus the source location of every node."""

    path: str
    data: Any
    locations: dict[KeyPath, Location] = field(default_factory=dict)
    key_locations: dict[KeyPath, Location] = field(default_factory=dict)
    text: str = ""

    def locate(self, key_path: KeyPath, at_key: bool = False) -> Location:
        """Location of the value at ``key_path`` (or of its key when ``at_key``), falling back
        to the nearest existing ancestor's key (for a missing field: where its parent is)."""
        kp = tuple(key_path)
        table = self.key_locations if at_key else self.locations
        if kp in table:
            return table[kp]
        while kp:
            kp = kp[:-1]
            if kp in self.key_locations:
                return self.key_locations[kp]
        return self.locations.get((), (1, 1))

    def issue(self, key_path: KeyPath, message: str, severity: str = "error",
              at_key: bool = False) -> Issue:
        """An :class:`Issue` located at ``key_path``."""
        line, col = self.locate(key_path, at_key)
        return Issue(self.path, line, col, message, severity)


def _mark(node_or_mark) -> Location:
    mark = getattr(node_or_mark, "start_mark", node_or_mark)
    return (mark.line + 1, mark.column + 1)


def _walk(node: yaml.Node, kp: KeyPath, locs: dict[KeyPath, Location],
          key_locs: dict[KeyPath, Location], path: str, issues: list[Issue]) -> None:
    locs.setdefault(kp, _mark(node))
    if isinstance(node, yaml.MappingNode):
        seen: dict[Any, Location] = {}
        for key_node, value_node in node.value:
            key = (key_node.value if isinstance(key_node, yaml.ScalarNode)
                   else str(key_node.value))
            if key in seen:
                line, col = _mark(key_node)
                first = seen[key][0]
                issues.append(Issue(path, line, col,
                                    f"duplicate key {key!r} (first defined at line {first})"))
                continue
            seen[key] = _mark(key_node)
            locs[kp + (key,)] = _mark(value_node)
            key_locs[kp + (key,)] = _mark(key_node)
            _walk(value_node, kp + (key,), locs, key_locs, path, issues)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            key_locs[kp + (i,)] = _mark(item)
            _walk(item, kp + (i,), locs, key_locs, path, issues)


def _yaml_error_issue(path: str, exc: yaml.YAMLError) -> Issue:
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    line, col = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
    problem = getattr(exc, "problem", None) or str(exc)
    if isinstance(exc, yaml.constructor.ConstructorError):
        tag = problem.split("tag", 1)[-1].strip() if "tag" in problem else problem
        msg = (f"unsafe or unknown YAML tag {tag}; only plain YAML (mappings, lists, strings, "
               "numbers, booleans) is accepted")
    else:
        context = getattr(exc, "context", None)
        msg = f"YAML syntax error: {problem}" + (f" ({context})" if context else "")
    return Issue(path, line, col, msg)


def parse_yaml_text(text: str, path: str) -> YamlDocument:
    """Parse YAML ``text`` (reported as coming from ``path``) safely, with locations."""
    issues: list[Issue] = []
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.load(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as exc:
        raise SpecError(_yaml_error_issue(path, exc)) from None
    locs: dict[KeyPath, Location] = {}
    key_locs: dict[KeyPath, Location] = {}
    if node is not None:
        _walk(node, (), locs, key_locs, path, issues)
    if issues:
        raise SpecError(issues)
    return YamlDocument(path=path, data=data, locations=locs, key_locations=key_locs, text=text)


def load_yaml(path: str | Path) -> YamlDocument:
    """Read and parse a YAML file; unreadable files become a located :class:`SpecError`."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SpecError(Issue(str(p), *NO_PLACE, "file not found")) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(Issue(str(p), *NO_PLACE, f"cannot read file: {exc}")) from None
    return parse_yaml_text(text, str(p))
