"""Turn pydantic validation errors into located, readable :class:`Issue` records."""

from __future__ import annotations

from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from ..errors import Issue, SpecError
from .yaml_source import YamlDocument

M = TypeVar("M", bound=BaseModel)

#: Longest echo of a rejected value in a message, characters.
_MAX_ECHO = 60


def _dotted(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "<document>"


def _echo(value: Any) -> str:
    """``repr(value)``, shortened (a 4000-digit integer, a 60 kB string)."""
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10 ** 30:
        return f"an integer of {len(str(abs(value)))} digits"
    text = repr(value)
    return text if len(text) <= _MAX_ECHO else text[:_MAX_ECHO - 3] + "..."


def _describe(err: dict[str, Any]) -> str:
    kind = err.get("type", "")
    field = _dotted(tuple(p for p in err["loc"] if not _is_union_tag(p)))
    msg = err.get("msg", "invalid value")
    if kind == "missing":
        return f"missing required field '{field}'"
    if kind == "extra_forbidden":
        return f"unknown field '{field}' (not part of the schema; check the spelling)"
    got = err.get("input")
    got_txt = f" (got {_echo(got)})" if not isinstance(got, (dict, list)) else ""
    return f"field '{field}': {msg}{got_txt}"


def _is_union_tag(part: Any) -> bool:
    # pydantic inserts the union member / function name into loc for some validators
    return isinstance(part, str) and (part.startswith("function-") or "[" in part)


def _first_tag(loc: tuple[Any, ...]) -> tuple[tuple[Any, ...], str] | None:
    for i, part in enumerate(loc):
        if _is_union_tag(part):
            return tuple(loc[:i]), part
    return None


def _prune_union_errors(errors: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """A value that fails every member of a union gives one error per member; keep the
    ones that say what is wrong (a range, a missing field), not that the value is not of
    the other members' types. When every member only rejects the type, merge them into one
    message (``expected a valid number or a valid list``)."""
    groups: dict[tuple[Any, ...], list[int]] = {}
    members: dict[tuple[Any, ...], set[str]] = {}
    for i, err in enumerate(errors):
        found = _first_tag(tuple(err["loc"]))
        if found is not None:
            groups.setdefault(found[0], []).append(i)
            members.setdefault(found[0], set()).add(found[1])
    drop: set[int] = set()
    merged: dict[int, dict[str, Any]] = {}
    for prefix, idx in groups.items():
        if len(members[prefix]) < 2:  # one validator wrapping a value, not a union
            continue
        type_only = [i for i in idx if str(errors[i].get("type", "")).endswith("_type")]
        if len(type_only) < len(idx):
            drop.update(type_only)
            continue
        wants = dict.fromkeys(str(errors[i].get("msg", "")).replace("Input should be ", "")
                              for i in idx)
        merged[idx[0]] = {**errors[idx[0]], "loc": prefix,
                          "msg": "expected " + " or ".join(wants)}
        drop.update(idx[1:])
    return [merged.get(i, err) for i, err in enumerate(errors) if i not in drop]


def validation_issues(doc: YamlDocument, exc: ValidationError,
                      prefix: tuple[Any, ...] = ()) -> list[Issue]:
    """One :class:`Issue` per pydantic error, located in ``doc``."""
    issues = []
    for err in _prune_union_errors(exc.errors(include_url=False)):
        loc = prefix + tuple(p for p in err["loc"] if not _is_union_tag(p))
        # unknown keys point at the key itself; missing ones at the parent's key
        at_key = err.get("type") == "extra_forbidden"
        issues.append(doc.issue(loc, _describe({**err, "loc": loc}), at_key=at_key))
    return issues


def validate_document(doc: YamlDocument, model: type[M], context: dict | None = None) -> M:
    """Validate ``doc.data`` against ``model``; raise :class:`SpecError` with every problem."""
    if not isinstance(doc.data, dict):
        raise SpecError(doc.issue((), f"expected a mapping at the top level, got "
                                      f"{type(doc.data).__name__}"))
    try:
        return model.model_validate(doc.data, context=context)
    except ValidationError as exc:
        raise SpecError(validation_issues(doc, exc)) from None
