"""Selection and the trace matrix without running (``--only``, ``fgs-verify trace``); the
run itself is :func:`fgs_verify.api.run_verification`."""

from __future__ import annotations

import difflib
from collections.abc import Sequence

from ..errors import BuildError
from .project import Project


def select_ids(project: Project, only: Sequence[str] | None) -> tuple[list[str], list[str]]:
    """(requirement ids, case ids) selected by ``--only`` (requirement or case ids).

    Raises :class:`BuildError` (exit 2) for an id that is neither, naming close matches.
    """
    if not only:
        return sorted(project.requirements), sorted(project.cases)
    known = set(project.requirements) | set(project.cases)
    bad = []
    for ident in only:
        if ident not in known:
            close = difflib.get_close_matches(ident, sorted(known), n=3, cutoff=0.6)
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            bad.append(f"{ident!r}{hint}")
    if bad:
        raise BuildError(f"--only: unknown requirement or case id {'; '.join(bad)} "
                         "('fgs-verify list' and 'fgs-verify list cases' show the ids)")
    from .runner import select_cases

    cases = [c.spec.id for c in select_cases(project, only)]
    reqs = {i for i in only if i in project.requirements}
    for cid in cases:
        reqs.update(project.cases[cid].requirement_ids)
    return sorted(reqs), cases


def trace_rows(project: Project) -> list[dict]:
    """Requirement criterion <-> case links without running anything."""
    rows = []
    for rid, r in sorted(project.requirements.items()):
        for crit in r.spec.criteria:
            linked = [c.spec.id for c in project.cases_for(rid)
                      if any(link.requirement_id == rid and link.criterion_id == crit.id
                             for link in c.links)]
            rows.append({"requirement": rid, "criterion": crit.id, "metric": crit.metric,
                         "operator": crit.operator, "threshold": crit.threshold,
                         "cases": linked})
    return rows
