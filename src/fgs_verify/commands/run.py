"""``fgs-verify run``: run the verification cases and write the five reports."""

from __future__ import annotations

import argparse
import sys

from .verify_args import add_format_argument, add_project_argument, check_out_dir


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
    p.add_argument("--jobs", metavar="N", type=int, default=1,
                   help="worker processes for the Monte Carlo simulations (default 1; results "
                        "do not depend on N)")
    runs = p.add_mutually_exclusive_group()
    runs.add_argument("--max-runs", metavar="N", type=int,
                      help="cap the Monte Carlo seeds per case at N (statistics such as p95 "
                           "then become inconclusive; recorded in the provenance)")
    runs.add_argument("--quick", action="store_true",
                      help="CI smoke run: same as --max-runs 2")
    add_format_argument(p)
    p.add_argument("--no-progress", action="store_true",
                   help="no progress bar (it is shown only when stderr is a terminal)")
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


def _run(args: argparse.Namespace) -> int:
    from ..errors import NO_PLACE, Issue, SpecError
    from ..report import write_reports
    from ..verify import exit_code_for, load_project, run_verification

    if args.jobs < 1 or (args.max_runs is not None and args.max_runs < 1):
        raise SpecError(Issue("<command line>", *NO_PLACE, "--jobs and --max-runs must be >= 1"))
    check_out_dir(args.out)
    project = load_project(args.project)
    project.raise_for_errors()
    for issue in project.warnings:
        print(issue.format(), file=sys.stderr)
    max_runs = 2 if args.quick else args.max_runs
    results = run_verification(project, only=args.only, jobs=args.jobs, max_runs=max_runs,
                               progress=sys.stderr.isatty() and not args.no_progress)
    written = write_reports(results, args.out, args.formats)
    print_summary(results)
    print(f"fgs-verify: wrote {', '.join(str(p) for p in written)}", file=sys.stderr)
    return exit_code_for(results)
