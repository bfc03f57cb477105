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
    return sorted(complete_requirements(project, only, cases)), cases


def complete_requirements(project: Project, only: Sequence[str], case_ids: Sequence[str]
                          ) -> set[str]:
    """The requirements ``--only`` selects: those named, and those every case of which is
    among ``case_ids``. A requirement only some of whose cases run (GB-FGS-020 under
    ``--only GB-FGS-010``: one case verifies both) is not selected: a roll-up of part of
    its evidence would show it partial, which says nothing about the requirement."""
    selected = set(case_ids)
    reqs = {i for i in only if i in project.requirements}
    for cid in case_ids:
        for rid in project.cases[cid].requirement_ids:
            if rid in project.requirements and all(   # robust cases: run --robust
                    c.spec.id in selected or c.is_robust for c in project.cases_for(rid)):
                reqs.add(rid)
    return reqs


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
