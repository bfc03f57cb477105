"""Turn pydantic validation errors into located, readable :class:`Issue` records."""

from __future__ import annotations

from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from ..errors import Issue, SpecError
from .yaml_source import YamlDocument

M = TypeVar("M", bound=BaseModel)


def _dotted(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "<document>"


def _describe(err: dict[str, Any]) -> str:
    kind = err.get("type", "")
    field = _dotted(tuple(p for p in err["loc"] if not _is_union_tag(p)))
    msg = err.get("msg", "invalid value")
    if kind == "missing":
        return f"missing required field '{field}'"
    if kind == "extra_forbidden":
        return f"unknown field '{field}' (not part of the schema; check the spelling)"
    got = err.get("input")
    got_txt = f" (got {got!r})" if not isinstance(got, (dict, list)) else ""
    return f"field '{field}': {msg}{got_txt}"


def _is_union_tag(part: Any) -> bool:
    # pydantic inserts the union member / function name into loc for some validators
    return isinstance(part, str) and (part.startswith("function-") or "[" in part)


def validation_issues(doc: YamlDocument, exc: ValidationError,
                      prefix: tuple[Any, ...] = ()) -> list[Issue]:
    """One :class:`Issue` per pydantic error, located in ``doc``."""
    issues = []
    for err in exc.errors(include_url=False):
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
