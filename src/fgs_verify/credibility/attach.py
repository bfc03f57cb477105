"""The one hook into results building: run the project's validation cases and add the
``validation_cases`` and ``credibility`` sections to a results document."""

from __future__ import annotations


def attach_credibility(doc: dict, project) -> dict:
    """Add ``validation_cases`` (each case's comparisons and verdict) and ``credibility``
    (:func:`.table.credibility_section`) to ``doc`` in place; returns ``doc``."""
    from ..validation.cases import load_validation_cases, run_validation_case
    from .table import credibility_section

    vals = [run_validation_case(c, project.root)
            for c in load_validation_cases(project.root)]
    doc["validation_cases"] = vals
    doc["credibility"] = credibility_section(doc, project, vals)
    return doc


__all__ = ["attach_credibility"]
