"""Top-level verification entry points used by the CLI (run, trace, selection)."""

from __future__ import annotations

import difflib
from collections.abc import Callable, Sequence

from ..errors import BuildError
from .metrics import MetricRegistry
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


def run_verification(project: Project, registry: MetricRegistry | None = None, *,
                     only: Sequence[str] | None = None, jobs: int = 1,
                     max_runs: int | None = None, progress: bool | str | None = False,
                     simulator: Callable | None = None, executor=None, cache=None,
                     log=None) -> dict:
    """Run the selected cases of a valid ``project``; return the results document.

    ``max_runs`` caps the Monte Carlo seeds per case (a quick smoke run; recorded in the
    provenance options, as are the ``overrides`` the project was loaded with). Raises
    :class:`SpecError` if the project has errors.

    ``executor`` (``campaign.executors.ExecutorSpec`` or an open ``Executor``; default serial,
    or ``jobs`` processes), ``cache`` (``campaign.cache.ResultCache``; default None: no
    caching) and ``progress`` (True/"bar", "lines", False, or a
    ``campaign.progress.Progress``) change how the simulations are obtained, never the
    document; ``log`` (``runner.CampaignLog``) receives what ran. A
    corrupt cache entry met on the way is noted in ``provenance.cache_notes``.
    """
    from concurrent.futures import ThreadPoolExecutor

    from .consistency import requirement_consistency
    from .results import build_results
    from .runner import run_cases

    project.raise_for_errors()
    if registry is None:
        from .builtin import default_registry
        registry = default_registry()
    req_ids, case_ids = select_ids(project, only)
    cases = [project.cases[c] for c in case_ids]
    if log is None:
        from .runner import CampaignLog
        log = CampaignLog()
    # the optics' requirement-consistency analysis needs no simulation (~0.3 s): on a
    # thread while the cases run, not after them
    with ThreadPoolExecutor(max_workers=1) as pool:
        consistency = pool.submit(requirement_consistency, project)
        outcomes, scenarios = run_cases(project, registry, cases, jobs=jobs,
                                        max_runs=max_runs, progress=progress,
                                        simulator=simulator, executor=executor, cache=cache,
                                        log=log)
        options = {"only": sorted(only) if only else None, "max_runs": max_runs,
                   "overrides": [ov.to_json() for ov in project.overrides]}
        doc = build_results(project, outcomes, scenarios, requirement_ids=req_ids,
                            options=options, consistency=consistency.result())
    from ..credibility.attach import attach_credibility   # issue 21 hook
    attach_credibility(doc, project, cache)
    if log.corrupt:
        doc["provenance"]["cache_notes"] = [f"corrupt cache entry recomputed: {line}"
                                            for line in log.corrupt]
    return doc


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
