"""The one hook into results building: run the project's validation cases and add the
``validation_cases`` and ``credibility`` sections to a results document."""

from __future__ import annotations


def attach_credibility(doc: dict, project, cache=None) -> dict:
    """Add ``validation_cases`` (each case's comparisons and verdict) and ``credibility``
    (:func:`.table.credibility_section`) to ``doc`` in place; returns ``doc``.

    ``cache``: the run's result cache (``campaign.cache.ResultCache``, its ``root``); the
    validation entries are kept beside its runs (:mod:`fgs_verify.validation.cache`), so a
    rerun with nothing changed does not simulate them again. None (``--no-cache``): run."""
    from ..validation.cache import cached_validation_case
    from ..validation.cases import load_validation_cases
    from .table import credibility_section

    root = getattr(cache, "root", None)
    vals = [cached_validation_case(c, project.root, root)[0]
            for c in load_validation_cases(project.root)]
    doc["validation_cases"] = vals
    doc["credibility"] = credibility_section(doc, project, vals, cache=cache)
    return doc


__all__ = ["attach_credibility"]
