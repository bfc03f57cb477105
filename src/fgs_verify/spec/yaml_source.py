"""Safe, bounded YAML loading that remembers where every value came from.

``load_yaml(path)`` returns a :class:`YamlDocument`: the plain Python data (as
``yaml.safe_load`` would give, so no ``!!python/...`` tags) and a map from each value's
path (a tuple of keys and indices) to its ``(line, col)``, 1-based. Schema errors found
later by pydantic are located with :meth:`YamlDocument.locate`.

Every problem is a :class:`~fgs_verify.errors.SpecError` of one located line each, never
another exception: syntax errors, unsafe tags, duplicate keys, control characters, values
whose tag does not construct (``!!int x``, a 5000-digit integer, ``2020-13-45``), and the
limits of :mod:`fgs_verify.spec.limits`, enforced while the document is composed so that no
input takes unbounded time or memory: file size (checked before reading), string length,
nesting depth, and the size of the document with its aliases expanded (a recursive alias
``&x [*x]`` is refused). Whole-file problems (missing, a directory, binary, not UTF-8) are
reported without a line and column.
"""

from __future__ import annotations

import stat
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from ..errors import NO_PLACE, Issue, SpecError
from .limits import (MAX_SPEC_BYTES, MAX_STRING_CHARS, MAX_YAML_DEPTH, MAX_YAML_NODES,
                     size_text)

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


# ----------------------------------------------------------------------------- composing

class _Located(Exception):
    """A problem at a YAML mark, turned into one :class:`Issue` by :func:`parse_yaml_text`."""

    def __init__(self, mark, message: str):
        super().__init__(message)
        self.mark = mark
        self.message = message


def _short_tag(tag: str) -> str:
    return "!!" + tag[len("tag:yaml.org,2002:"):] if tag.startswith("tag:yaml.org,2002:") \
        else tag


#: What a value of each standard tag must look like (for constructor failures).
_TAG_EXPECTS = {
    "tag:yaml.org,2002:int": "an integer",
    "tag:yaml.org,2002:float": "a number",
    "tag:yaml.org,2002:bool": "a boolean (true or false)",
    "tag:yaml.org,2002:timestamp": "a date or date-time (YYYY-MM-DD[ HH:MM:SS])",
    "tag:yaml.org,2002:binary": "base64 data",
}


def _construct_failure(node: yaml.Node, exc: Exception) -> _Located:
    value = node.value if isinstance(node, yaml.ScalarNode) else None
    tag = _short_tag(node.tag)
    if node.tag == "tag:yaml.org,2002:int" and "limit" in str(exc) and value is not None:
        digits = sum(ch.isdigit() for ch in value)
        limit = sys.get_int_max_str_digits()
        return _Located(node.start_mark, f"integer too large: {digits} digits (at most {limit}"
                                         " can be read; no spec value needs more than 17)")
    expects = _TAG_EXPECTS.get(node.tag, f"a valid {tag} value")
    shown = repr(value if len(value) <= 40 else value[:40] + "...") if value is not None \
        else "this node"
    # Python's own words help only for dates ("month must be in 1..12") and base64
    why = (f" ({_one_line(exc)})" if isinstance(exc, ValueError) and str(exc)
           and node.tag not in ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float") else "")
    return _Located(node.start_mark, f"{shown} read as {tag} is not {expects}{why}; "
                                     "fix the value, or quote it to keep it as text")


class _Limits:
    """What a spec loader adds to PyYAML: the spec limits enforced while composing, and
    every constructor failure located at its node (mixed into :class:`_BoundedLoader`).

    Composition is the only recursive stage of PyYAML, so depth is capped there. The
    expanded size of each complete node (1 + its children's) is kept so that an alias adds
    the whole size of the node it names to a running total, checked at every node: the
    total is the document's size with its aliases expanded, and an alias bomb (or a file of
    tiny values) stops as soon as it passes the cap, after at most that many real nodes.
    """

    def _init_limits(self) -> None:
        self._depth = 0
        self._expanded: dict[int, int] = {}  # id(node) -> expanded size (complete nodes only)
        self._total = 0  # values so far, aliases expanded

    def _count(self, n: int, mark) -> None:
        self._total += n
        if self._total > MAX_YAML_NODES:
            raise _Located(mark, f"document too large: more than {MAX_YAML_NODES} values once "
                                 "aliases are expanded (an alias 'bomb'?); no spec needs that "
                                 "many")

    def compose_node(self, parent, index):
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            target = self.anchors.get(event.anchor)
            if target is not None and id(target) not in self._expanded:
                raise _Located(event.start_mark, f"alias *{event.anchor} refers to a node that "
                                                 "contains it (a recursive structure); specs "
                                                 "cannot be recursive")
            node = super().compose_node(parent, index)  # an undefined alias: ComposerError
            self._count(self._expanded[id(node)], event.start_mark)
            return node
        if self._depth >= MAX_YAML_DEPTH:
            raise _Located(event.start_mark, f"nesting deeper than {MAX_YAML_DEPTH} levels of "
                                             "mappings and lists; no spec needs that")
        self._count(1, event.start_mark)
        self._depth += 1
        try:
            node = super().compose_node(parent, index)
        finally:
            self._depth -= 1
        if isinstance(node, yaml.ScalarNode):
            if len(node.value) > MAX_STRING_CHARS:
                raise _Located(node.start_mark, f"value of {len(node.value)} characters is "
                                                f"longer than the limit of {MAX_STRING_CHARS} "
                                                "characters for one string")
            size = 1
        elif isinstance(node, yaml.SequenceNode):
            size = 1 + sum(self._expanded[id(item)] for item in node.value)
        else:
            size = 1 + sum(self._expanded[id(k)] + self._expanded[id(v)] for k, v in node.value)
        self._expanded[id(node)] = size
        return node

    def construct_object(self, node, deep=False):
        try:
            return super().construct_object(node, deep)
        except (_Located, yaml.YAMLError):
            raise
        except (ValueError, TypeError, KeyError, IndexError, AttributeError,
                OverflowError) as exc:
            raise _construct_failure(node, exc) from None


if getattr(yaml, "__with_libyaml__", False):
    from yaml._yaml import CParser as _CParser

    class _BoundedLoader(_Limits, yaml.composer.Composer, _CParser,
                         yaml.constructor.SafeConstructor, yaml.resolver.Resolver):
        """libyaml scans and parses (about 6x faster than PyYAML's Python scanner: most of
        ``validate``'s time); composition and construction stay in Python, so the limits
        and locations are the same as with the pure-Python loader below."""

        def __init__(self, text: str):
            _CParser.__init__(self, text)
            yaml.composer.Composer.__init__(self)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)
            self._init_limits()
else:   # PyYAML built without libyaml
    class _BoundedLoader(_Limits, yaml.SafeLoader):
        """``yaml.SafeLoader`` with the spec limits (see :class:`_Limits`)."""

        def __init__(self, text: str):
            yaml.SafeLoader.__init__(self, text)
            self._init_limits()


# ----------------------------------------------------------------------------- locations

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
                   else "<key at line {}, column {}>".format(*_mark(key_node)))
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


# ----------------------------------------------------------------------------- errors

def _one_line(text: str) -> str:
    return "; ".join(part.strip() for part in str(text).splitlines() if part.strip())


def _position_to_location(text: str, position: int) -> Location:
    line = text.count("\n", 0, position) + 1
    return line, position - (text.rfind("\n", 0, position) + 1) + 1


def _yaml_error_issue(path: str, text: str, exc: yaml.YAMLError) -> Issue:
    if isinstance(exc, yaml.reader.ReaderError):
        line, col = _position_to_location(text, exc.position)
        char = exc.character
        code = f"U+{char:04X}" if isinstance(char, int) else repr(char)
        return Issue(path, line, col, f"control character {code} is not allowed in YAML text "
                                      "(only tab, newline and printable characters); remove "
                                      "it, or write it as an escape in a double-quoted string")
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    line, col = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
    problem = _one_line(getattr(exc, "problem", None) or str(exc))
    if isinstance(exc, yaml.constructor.ConstructorError):
        if "could not determine a constructor" in problem:
            tag = problem.split("tag", 1)[-1].strip()
            msg = (f"unsafe or unknown YAML tag {tag}; only plain YAML (mappings, lists, "
                   "strings, numbers, booleans) is accepted")
        else:
            msg = f"YAML error: {problem}"
    elif "nesting depth" in problem or "max depth" in problem:   # libyaml's own cap
        msg = (f"nesting deeper than {MAX_YAML_DEPTH} levels of mappings and lists; no spec "
               "needs that")
    else:
        context = _one_line(getattr(exc, "context", None) or "")
        first = getattr(exc, "context_mark", None)
        if context.startswith("found duplicate anchor") and first is not None:
            anchor = context.split("anchor", 1)[1].split(";")[0].strip()
            msg = f"duplicate anchor {anchor} (first defined at line {first.line + 1})"
        else:
            msg = f"YAML syntax error: {problem}" + (f" ({context})" if context else "")
    return Issue(path, line, col, msg)


def _too_large(path: str, size: int, what: str = "file") -> SpecError:
    return SpecError(Issue(path, *NO_PLACE, f"{what} is {size_text(size)}, larger than the "
                                            f"{size_text(MAX_SPEC_BYTES)} ({MAX_SPEC_BYTES} "
                                            "bytes) limit for a spec file; no requirement, "
                                            "case or model needs that much"))


# ----------------------------------------------------------------------------- public API

def parse_yaml_text(text: str, path: str) -> YamlDocument:
    """Parse YAML ``text`` (reported as coming from ``path``) safely, with locations.

    Raises :class:`SpecError` (one located issue per problem) and nothing else.
    """
    if len(text) > MAX_SPEC_BYTES:
        raise _too_large(path, len(text.encode("utf-8", "surrogatepass")), "text")
    loader = None
    try:
        loader = _BoundedLoader(text)
        node = loader.get_single_node()
        issues: list[Issue] = []
        locs: dict[KeyPath, Location] = {}
        key_locs: dict[KeyPath, Location] = {}
        if node is not None:
            # before construction: merge keys ('<<') are still as written
            _walk(node, (), locs, key_locs, path, issues)
        if issues:
            raise SpecError(issues)
        data = loader.construct_document(node) if node is not None else None
    except yaml.YAMLError as exc:
        raise SpecError(_yaml_error_issue(path, text, exc)) from None
    except UnicodeEncodeError as exc:   # a lone surrogate (e.g. from a command line)
        line, col = _position_to_location(text, exc.start)
        raise SpecError(Issue(path, line, col, "text is not valid Unicode (a lone surrogate "
                                               "character); write it as UTF-8")) from None
    except _Located as exc:
        raise SpecError(Issue(path, *_mark(exc.mark), exc.message)) from None
    finally:
        if loader is not None:
            loader.dispose()
    return YamlDocument(path=path, data=data, locations=locs, key_locations=key_locs, text=text)


def parse_yaml_value(text: str, where: str) -> Any:
    """One YAML value written outside a file (``--set PATH=VALUE``), read like a spec file
    (same tags, limits and errors); a problem is a :class:`SpecError` located at ``where``
    (no line and column): ``value '...' is not valid YAML: ...``."""
    try:
        return parse_yaml_text(text, where).data
    except SpecError as exc:
        shown = text if len(text) <= 40 else text[:40] + "..."
        raise SpecError(Issue(where, *NO_PLACE, f"value {shown!r} is not valid YAML: "
                                                f"{exc.issues[0].message}")) from None


def _decode(raw: bytes, path: str) -> str:
    """UTF-8 text of a spec file; whole-file :class:`SpecError` for anything else."""
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise SpecError(Issue(path, *NO_PLACE, "file is UTF-16 or UTF-32 text (it starts with "
                                               "a byte-order mark); save it as UTF-8"))
    if b"\x00" in raw:
        raise SpecError(Issue(path, *NO_PLACE, "binary file (it contains NUL bytes; or UTF-16 "
                                               "text without a byte-order mark), not YAML "
                                               "text; spec files are UTF-8 text"))
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise SpecError(Issue(path, *NO_PLACE, f"not UTF-8 text: byte 0x{raw[exc.start]:02x} "
                                               f"on line {line} cannot be decoded; save the "
                                               "file as UTF-8")) from None


def load_yaml(path: str | Path) -> YamlDocument:
    """Read and parse a YAML file; unreadable files become a whole-file :class:`SpecError`.

    The size is checked before reading (:data:`~fgs_verify.spec.limits.MAX_SPEC_BYTES`), and
    only regular files are read (a directory, a device or a pipe is an error).
    """
    p = Path(path)
    name = str(p)
    try:
        st = p.stat()
        if stat.S_ISDIR(st.st_mode):
            raise SpecError(Issue(name, *NO_PLACE, "is a directory, not a YAML file"))
        if not stat.S_ISREG(st.st_mode):
            raise SpecError(Issue(name, *NO_PLACE, "not a regular file (a device, pipe or "
                                                   "socket); give a YAML file"))
        if st.st_size > MAX_SPEC_BYTES:
            raise _too_large(name, st.st_size)
        with p.open("rb") as fh:
            raw = fh.read(MAX_SPEC_BYTES + 1)
    except FileNotFoundError:
        raise SpecError(Issue(name, *NO_PLACE, "file not found")) from None
    except OSError as exc:
        raise SpecError(Issue(name, *NO_PLACE, f"cannot read file: "
                                               f"{exc.strerror or exc}")) from None
    if len(raw) > MAX_SPEC_BYTES:  # grew after stat
        raise _too_large(name, len(raw))
    return parse_yaml_text(_decode(raw, name), name)
