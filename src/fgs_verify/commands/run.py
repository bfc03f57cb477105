"""``fgs-verify run``: run the verification cases and write the five reports."""

from __future__ import annotations

import argparse
import sys

from .common import add_set_argument, overrides_of
from .executor_args import (add_cache_arguments, add_executor_arguments, cache_from_args,
                            executor_from_args, progress_from_args)
from .verify_args import (add_format_argument, add_project_argument, check_out_dir,
                          prepare_out_dir)


def register(sub) -> None:
    p = sub.add_parser(
        "run", help="run the verification cases and write report.html/.pdf, junit.xml, "
                    "results.json, traceability.csv",
        description="Validate the project, run every verification case (or those selected "
                    "with --only), roll the verdicts up to the requirements and write the "
                    "reports into --out. Nothing is written when the input is invalid; the "
                    "files are moved into place only after all of them rendered.",
        epilog="Exit codes: 0 every selected requirement verified, 1 any requirement failed "
               "or not fully verified (partial / not verified), 2 invalid input, "
               "3 internal error.")
    p.add_argument("--out", metavar="DIR", default="reports",
                   help="output folder (default: reports/, relative to the current directory)")
    p.add_argument("--only", metavar="ID", nargs="+",
                   help="run only these requirements (their cases) and/or cases, by id")
    add_executor_arguments(p, what="Monte Carlo simulations")
    add_cache_arguments(p)
    runs = p.add_mutually_exclusive_group()
    runs.add_argument("--max-runs", metavar="N", type=int,
                      help="cap the Monte Carlo seeds per case at N (statistics such as p95 "
                           "then become inconclusive; recorded in the provenance)")
    runs.add_argument("--quick", action="store_true",
                      help="CI smoke run: same as --max-runs 2")
    add_set_argument(p)
    add_format_argument(p)
    p.add_argument("--no-progress", action="store_true",
                   help="no progress output (a bar when stderr is a terminal, else a line "
                        "per stage)")
    add_project_argument(p)
    p.set_defaults(func=_run)


def print_summary(results: dict, file=None) -> None:
    """One line per case and per requirement (on ``file``, default stdout)."""
    file = file or sys.stdout
    from ..report.view import STATUS_TEXT, VERDICT_TEXT, fmt, fmt_signed

    for c in results["cases"]:
        value = f"{fmt(c['value'])} {c['unit']}".strip() if c["value"] is not None else "—"
        unit = f" {c['unit']}" if c["unit"] else ""
        margin = (f"margin {fmt_signed(c['margin'])}{unit} "
                  f"({fmt_signed(c['margin_pct'])} %)" if c["margin"] is not None else "")
        role = " [informative]" if c["role"] == "informative" else ""
        print(f"  {VERDICT_TEXT[c['verdict']]:<13} {c['id']:<15} {value:<16} {margin}{role}",
              file=file)
        if c["reason"]:
            print(f"  {'':13} {'':15} {c['reason']}", file=file)
    for r in results["requirements"]:
        print(f"{STATUS_TEXT[r['status']]:<13} {r['id']:<11} {r['title']}", file=file)


def project_trades(root, formats) -> list[dict]:
    """The project's trade-study results for the report (none when no HTML/PDF is asked)."""
    if not ({"html", "pdf"} & set(formats)):
        return []
    from ..trade.report import load_trade_results

    return load_trade_results(root, include_never_run=True)


def report_rendering(rendered, written) -> int:
    """Print the renderers' notes (third-party warnings, e.g. a missing optional system
    library; they are in the report's provenance too), the outputs this machine could not
    make, and what was written. Returns 3 when a requested output is missing, else 0."""
    for note in rendered.notes:
        print(f"fgs-verify: note: {note}", file=sys.stderr)
    for name, why in rendered.missing.items():
        print(f"fgs-verify: error: {name} not written: {why}. The other reports were written; "
              f"'--format' without pdf skips it.", file=sys.stderr)
    if written:
        print(f"fgs-verify: wrote {', '.join(str(p) for p in written)}", file=sys.stderr)
    return 3 if rendered.missing else 0


def _run(args: argparse.Namespace) -> int:
    from ..errors import NO_PLACE, Issue, SpecError
    from ..campaign.progress import Progress
    from ..report.render_worker import render_worker_for
    from ..report.writer import publish_reports
    from ..verify import exit_code_for, load_project, run_verification, select_ids

    if (args.jobs is not None and args.jobs < 1) or (args.max_runs is not None
                                                     and args.max_runs < 1):
        raise SpecError(Issue("<command line>", *NO_PLACE, "--jobs and --max-runs must be >= 1"))
    executor = executor_from_args(args)
    check_out_dir(args.out, args.formats)
    project = load_project(args.project, overrides=overrides_of(args))
    project.raise_for_errors()
    from ..report.document import load_document_settings
    document = load_document_settings(project.root)   # the cover's settings: checked first
    for issue in project.warnings:
        print(issue.format(), file=sys.stderr)
    select_ids(project, args.only)   # an unknown --only id is an input error: nothing written
    for line in prepare_out_dir(args.out):
        print(f"fgs-verify: {args.out}: {line}", file=sys.stderr)
    max_runs = 2 if args.quick else args.max_runs
    cache = cache_from_args(args, args.project)
    # the report's second process imports matplotlib while the cases run:
    # from the start without a cache, else once something is to be simulated
    with render_worker_for(args.formats, now=cache is None) as slot:
        progress = Progress(progress_from_args(args), on_start=slot.start)
        results = run_verification(project, only=args.only, jobs=executor.jobs,
                                   max_runs=max_runs, progress=progress,
                                   executor=executor, cache=cache)
        written, rendered = publish_reports(
            results, args.out, args.formats,
            figure_cache_dir=cache.figures_dir if cache else None,
            trades=project_trades(project.root, args.formats), worker=slot.worker,
            document=document)
    print_summary(results)
    return report_rendering(rendered, written) or exit_code_for(results)
