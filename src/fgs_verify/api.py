"""The public API of fgs-verify (also importable lazily from ``fgs_verify``)::

    from fgs_verify import load_project, run_verification, write_reports, simulate_scenario

    project = load_project("path/to/project")               # every issue, one pass
    results = run_verification(project, executor=ExecutorSpec("processes", 2),
                               cache=ResultCache(".fgs-verify/cache"))  # results document
    write_reports(results, "reports")                        # html, pdf, junit, json, csv

    sc = Scenario(controller="lqr", sensors="fsc+gyro", duration_s=310.0)
    one = simulate_scenario(model, sc, seed=1)                # SimResult with signals
    many = simulate_batch(model, sc, seeds=range(1, 101))     # RunRecords, executor + cache

This module only joins the rooms (verify plans and judges, campaign executes and caches,
trace records, report renders); ``fgs-verify run`` is :func:`verify_and_report` behind an
argument parser.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from typing import TYPE_CHECKING

from ._lazy import lazy_exports
from datetime import UTC

#: Names this module hands on from the rooms below, imported on first use (the simulation
#: and the renderers are heavy; loading a project needs neither).
_EXPORTS = {"Scenario": "sim.scenario", "load_project": "verify.project",
            "simulate_batch": "campaign.montecarlo", "simulate_scenario": "sim.api",
            "write_reports": "report.writer"}

__all__ = sorted([*_EXPORTS, "project_robust", "project_trades", "run_robust", "run_verification",
                  "verify_and_report"])

__getattr__, __dir__ = lazy_exports("fgs_verify", _EXPORTS, globals())


if TYPE_CHECKING:
    from .campaign.montecarlo import simulate_batch  # noqa: F401
    from .report.writer import write_reports  # noqa: F401
    from .sim.api import simulate_scenario  # noqa: F401
    from .sim.scenario import Scenario  # noqa: F401
    from .verify.project import Project, load_project  # noqa: F401


def run_verification(project: Project, registry=None, *, only: Sequence[str] | None = None,
                     jobs: int = 1, max_runs: int | None = None,
                     progress: bool | str | Any = False, executor=None, cache=None,
                     log=None) -> dict:
    """Run the selected cases of a valid ``project``; return the results document.

    ``only``: requirement or case ids (default all); ``max_runs`` caps the Monte Carlo
    seeds per case (recorded in the provenance options, as are the project's ``--set``
    overrides). ``executor`` (``ExecutorSpec`` or an open ``Executor``, e.g. a
    ``MockExecutor``; default serial, or ``jobs`` processes), ``cache`` (``ResultCache``;
    default None: no caching) and ``progress`` (True/"bar", "lines", False, or a
    ``Progress``) change how the simulations are obtained, never the document; ``log``
    (``CampaignLog``) receives what ran. A corrupt cache entry met on the way is noted in
    ``provenance.cache_notes``. Raises :class:`~fgs_verify.errors.SpecError` if the project
    has errors.
    """
    from concurrent.futures import ThreadPoolExecutor

    from .verify.builtin import default_registry
    from .verify.consistency import requirement_consistency
    from .verify.results import build_results
    from .verify.run import select_ids
    from .verify.runner import run_cases
    from .campaign.memo import RecordMemo, sharing
    from .validation.prefetch import validation_requests
    from .verify.sim_runs import CampaignLog

    project.raise_for_errors()
    registry = registry if registry is not None else default_registry()
    req_ids, case_ids = select_ids(project, only)
    # robust cases run only under run --robust (:func:`run_robust`)
    cases = [project.cases[c] for c in case_ids if not project.cases[c].is_robust]
    log = log if log is not None else CampaignLog()
    # the validation cases' runs join the cases' campaign (one pool): the validation then
    # finds them in the memo instead of simulating them one after the other
    validation = validation_requests(project.root, getattr(cache, "root", None))
    # the optics' requirement-consistency analysis needs no simulation (~0.3 s): on a
    # thread while the cases run, not after them; so is importing the validation
    with ThreadPoolExecutor(max_workers=1) as pool, sharing(RecordMemo()):
        consistency = pool.submit(requirement_consistency, project)
        if validation:
            pool.submit(_import_validation)
        outcomes, scenarios = run_cases(project, registry, cases, jobs=jobs,
                                        max_runs=max_runs, progress=progress,
                                        executor=executor, cache=cache, log=log,
                                        extra_requests=validation)
        options = {"only": sorted(only) if only else None, "max_runs": max_runs,
                   "overrides": [ov.to_json() for ov in project.overrides]}
        doc = build_results(project, outcomes, scenarios, requirement_ids=req_ids,
                            options=options, consistency=consistency.result())
        from .credibility.attach import attach_credibility
        from .trace.document import check_results

        check_results(attach_credibility(doc, project, cache))   # validation, credibility
    if log.corrupt:
        doc["provenance"]["cache_notes"] = [f"corrupt cache entry recomputed: {line}"
                                            for line in log.corrupt]
    return doc


def run_robust(project: Project, *, only: Sequence[str] | None = None, executor=None,
               cache=None, progress: bool | str | Any = False) -> list[dict]:
    """Run the robust cases ``only`` selects (all without it), write each one's
    ``reports/robust/<CASE>/robust.json``; returns their records. Raises
    :class:`~fgs_verify.errors.SpecError` if the project has errors."""
    from datetime import datetime

    from .robust.run import run_robust_case
    from .robust.store import write_result
    from .verify.runner import select_cases

    project.raise_for_errors()
    out = []
    for case in select_cases(project, only):
        if not case.is_robust:
            continue
        record = run_robust_case(project, case, executor=executor, cache=cache,
                                 progress=progress)
        now = datetime.now(UTC).replace(microsecond=0).isoformat()
        write_result(project, case, record, now)
        out.append(record)
    return out


def _robust_entries(project: Project) -> list[dict]:
    """The robust cases' last results and freshness; nothing is imported without one."""
    if not any(c.is_robust for c in project.cases.values()):
        return []
    from .robust.store import robust_entries

    return robust_entries(project)


def project_robust(root: str | Path, formats: Sequence[str]) -> list[dict]:
    """The robust cases' last results for ``fgs-verify report`` (none when no HTML/PDF is
    asked, or when the project does not load: the report then has no robust section)."""
    if not ({"html", "pdf"} & set(formats)):
        return []
    from .errors import FgsVerifyError
    from .verify.project import load_project

    try:
        project = load_project(root)
    except FgsVerifyError:
        return []
    return _robust_entries(project) if not project.errors else []


def _import_validation() -> None:
    """Import what the validation cases run (scipy.signal, scipy.stats: ~0.5 s) while the
    workers simulate; a failure is the validation's to report."""
    try:
        from .credibility import table  # noqa: F401
        from .validation import compare  # noqa: F401
    except Exception:
        pass


def project_trades(root: str | Path, formats: Sequence[str]) -> list[dict]:
    """The project's trade-study results for the report (none when no HTML/PDF is asked)."""
    if not ({"html", "pdf"} & set(formats)):
        return []
    from .trade.report import load_trade_results

    return load_trade_results(root, include_never_run=True)


def verify_and_report(project_dir: str | Path, out: str | Path, formats: Sequence[str], *,
                      only: Sequence[str] | None = None, max_runs: int | None = None,
                      overrides: Sequence = (), executor=None, cache=None,
                      progress_mode: bool | str | None = False, warn=None,
                      prepare_out=None, robust: bool = False,
                      robust_out: list | None = None):
    """What ``fgs-verify run`` does once its arguments are parsed: load and validate the
    project (``SpecError``, nothing written, on bad input), check ``only``, then
    ``prepare_out(out)`` (create and probe the folder, recover a crashed write; returns
    lines to show), run the verification (the report's drawing process starts as soon as
    something is simulated) and publish the reports as one set.

    Returns ``(results, written paths, RenderedReports)``; ``warn(line)`` gets the
    project's warnings and the output folder's notes (default: stderr). ``robust``: also run
    the selected robust cases (:func:`run_robust`); either way the robust cases' last
    results with their freshness (:func:`fgs_verify.robust.store.robust_entries`) go to the
    report and are appended to ``robust_out`` when given.
    """
    import sys

    from .campaign.progress import Progress
    from .report.render_worker import render_worker_for
    from .report.writer import publish_reports
    from .verify.run import select_ids

    def _stderr(line: str) -> None:
        print(line, file=sys.stderr)

    warn = warn or _stderr
    from .verify.project import load_project

    project = load_project(project_dir, overrides=tuple(overrides))
    project.raise_for_errors()
    from .report.document import load_document_settings

    document = load_document_settings(project.root)   # the cover's settings: checked first
    for issue in project.warnings:
        warn(issue.format())
    select_ids(project, only)   # an unknown --only id is an input error: nothing written
    for line in (prepare_out(out) if prepare_out is not None else ()):
        warn(f"fgs-verify: {out}: {line}")
    trades = project_trades(project.root, formats)
    # the report's second process imports the renderers while the cases run: from the
    # start without a cache, else once something is to be simulated
    with render_worker_for(formats, now=cache is None) as slot:
        progress = Progress(progress_mode, on_start=slot.start)
        results = run_verification(project, only=only, jobs=getattr(executor, "jobs", 1),
                                   max_runs=max_runs, progress=progress,
                                   executor=executor, cache=cache)
        if robust:
            run_robust(project, only=only, executor=executor, cache=cache, progress=progress)
        entries = _robust_entries(project)
        if robust_out is not None:
            robust_out.extend(entries)
        if {"html", "pdf"} & set(formats):
            trades = [*trades, *entries]
        written, rendered = publish_reports(
            results, out, formats, figure_cache_dir=cache.figures_dir if cache else None,
            trades=trades, worker=slot.worker, document=document)
    return results, written, rendered
