"""Checks of a model's ``uncertainty:`` section against the model itself (the loader runs
them after schema validation; each issue is located at the entry's ``path``)."""

from __future__ import annotations

from ..errors import SpecError
from .model import ModelSpec
from .overrides import check_path
from .uncertainty import value_at_path


def check_uncertainty(spec, doc) -> list:
    """Located issues of ``spec.uncertainty`` (a validated ModelSpec from ``doc``): each path
    names a field of the model schema (as ``--set`` checks it) that holds a number."""
    unc = spec.uncertainty
    if unc is None:
        return []
    data = spec.model_dump(mode="python")
    issues = []
    for i, p in enumerate(unc.parameters):
        where = ("uncertainty", "parameters", i, "path")
        try:
            check_path(ModelSpec, p.key_path)
        except SpecError as exc:
            issues.append(doc.issue(where, f"uncertain path {p.path!r}: "
                                           f"{exc.issues[0].message}"))
            continue
        try:
            nominal = value_at_path(data, p.key_path)
        except (KeyError, IndexError, TypeError):
            issues.append(doc.issue(where, f"uncertain path {p.path!r} has no value in this "
                                           "model (an optional section or list item that is "
                                           "absent): give the nominal value in its section"))
            continue
        if isinstance(nominal, bool) or not isinstance(nominal, (int, float)):
            issues.append(doc.issue(where, f"uncertain path {p.path!r} holds {nominal!r}, not "
                                           "a number: only numeric fields can be uncertain"))
    return issues


__all__ = ["check_uncertainty"]
