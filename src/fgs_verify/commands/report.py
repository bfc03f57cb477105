"""``fgs-verify report RESULTS.json``: re-render the reports without re-running."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .executor_args import add_cache_arguments, cache_from_args
from .verify_args import (add_format_argument, add_project_argument, check_out_dir,
                          prepare_out_dir)


def register(sub) -> None:
    p = sub.add_parser(
        "report", help="re-render the reports from a results.json",
        description="Render report.html, report.pdf, junit.xml, traceability.csv (and a copy "
                    "of results.json) from a results file of an earlier 'fgs-verify run', "
                    "without re-running. Input files whose sha256 changed since that run "
                    "(looked up in --project) are listed as stale in the report.")
    p.add_argument("results", metavar="RESULTS.json", help="results file of a run")
    p.add_argument("--out", metavar="DIR",
                   help="output folder (default: the folder holding RESULTS.json)")
    add_format_argument(p)
    add_project_argument(p)
    add_cache_arguments(p)   # the figures (and an unchanged PDF) come from the run's cache
    p.set_defaults(func=_report)


def read_results(*paths: str | Path) -> list:
    """The validated :class:`~fgs_verify.trace.document.ResultsDocument` of each path
    (:func:`fgs_verify.trace.reading.load_results`: a broken file is a located
    :class:`SpecError`, exit 2); one line on stderr when any of them was an older schema."""
    from ..trace.reading import load_results

    notes: list[str] = []
    docs = [load_results(p, notes) for p in paths]
    if notes:
        print("fgs-verify: note: " + "; ".join(notes), file=sys.stderr)
    return docs


def _report(args: argparse.Namespace) -> int:
    from ..report.document import load_document_settings
    from ..report.render_worker import render_worker_for
    from ..report.writer import publish_reports
    from ..trace.provenance import stale_files
    from ..api import project_robust
    from .run import project_trades, report_rendering

    (doc,) = read_results(args.results)
    results = doc.as_json()
    document = load_document_settings(args.project)
    out = args.out if args.out is not None else str(Path(args.results).parent)
    check_out_dir(out, args.formats)
    for line in prepare_out_dir(out):
        print(f"fgs-verify: {out}: {line}", file=sys.stderr)
    files = doc.provenance.files
    stale = stale_files(args.project, files)
    if files and len(stale) == len(files) and all(s.endswith("(missing)") for s in stale):
        # None of the inputs is here (e.g. re-rendering a CI artifact elsewhere): that says
        # nothing about staleness, so the report is not stamped STALE.
        print(f"fgs-verify: warning: none of the run's input files is under --project "
              f"{args.project!r}; staleness not checked", file=sys.stderr)
        stale = []
    for s in stale:
        print(f"fgs-verify: warning: stale result, input {s} since the run", file=sys.stderr)
    cache = cache_from_args(args, args.project)
    # a worker only pays when figures are to be drawn: with a cache, started only if one is
    with render_worker_for(args.formats, now=cache is None) as slot:
        written, rendered = publish_reports(
            results, out, args.formats, stale,
            figure_cache_dir=cache.figures_dir if cache else None,
            trades=[*project_trades(args.project, args.formats),
                    *project_robust(args.project, args.formats)],
            worker=slot.worker, document=document)
    return report_rendering(rendered, written)
