"""``fgs-verify run``: run the verification cases and write the five reports."""

from __future__ import annotations

import argparse
import sys

from ..api import project_trades  # noqa: F401 (commands/report.py takes it from here)
from .common import add_set_argument, overrides_of
from .executor_args import (add_cache_arguments, add_executor_arguments, cache_from_args,
                            cache_likely_serves, executor_from_args, progress_from_args)
from .verify_args import (add_format_argument, add_project_argument, check_out_dir,
                          in_project, prepare_out_dir)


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
    p.add_argument("--out", metavar="DIR", default=None,
                   help="output folder (default: <project>/reports/, i.e. reports/ of the "
                        "--project folder)")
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
    p.add_argument("--robust", action="store_true",
                   help="also run the robust cases (a case whose uncertainty: is a mapping: a "
                        "design over the model's uncertain parameters x seeds; with --only, "
                        "those selected). Without it their last results are shown with their "
                        "freshness")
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
    for rid, cids in not_selected(results).items():
        print(f"{'not selected':<13} {rid:<11} only part of its evidence ran "
              f"({', '.join(cids)}); 'fgs-verify run --only {rid}' gives its status",
              file=file)


def print_robust(entries: list[dict], file=None) -> None:
    """One line per robust case: its last verdict and freshness, and what decides it."""
    file = file or sys.stdout
    for e in entries:
        if e.get("never_run"):
            print(f"  {'robust':<13} {e['name']:<15} never run: {e['rerun']}", file=file)
            continue
        fresh = "stale" if e.get("stale") else "fresh"
        print(f"  {'robust':<13} {e['name']:<15} [{fresh}] {e.get('answer', '')}", file=file)
        if e.get("stale"):
            print(f"  {'':13} {'':15} {'; '.join(e.get('stale_reasons', []))}; re-run: "
                  f"{e['rerun']}", file=file)
        record = e.get("record") or {}
        line = (record.get("deciding") or {}).get("line")
        if line:
            print(f"  {'':13} {'':15} {line}", file=file)


def not_selected(results: dict) -> dict[str, list[str]]:
    """Requirements some run case checks but the run did not select (``--only``: not all
    of their cases ran), with those cases; not rolled up, not in the exit code."""
    rolled = {r["id"] for r in results["requirements"]}
    out: dict[str, list[str]] = {}
    for c in results["cases"]:
        for ch in c.get("checks", []):
            if ch["requirement"] not in rolled and c["id"] not in out.get(ch["requirement"], []):
                out.setdefault(ch["requirement"], []).append(c["id"])
    return dict(sorted(out.items()))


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
    from ..api import verify_and_report
    from ..errors import NO_PLACE, Issue, SpecError
    from ..verify import exit_code_for

    if (args.jobs is not None and args.jobs < 1) or (args.max_runs is not None
                                                     and args.max_runs < 1):
        raise SpecError(Issue("<command line>", *NO_PLACE, "--jobs and --max-runs must be >= 1"))
    cache = cache_from_args(args, args.project)
    # a rerun the cache serves never starts the pool's fork server (the campaign starts it
    # as soon as it finds runs to simulate)
    executor = executor_from_args(args, prestart=not cache_likely_serves(cache))
    if args.out is None:
        args.out = in_project(args, "reports")
    check_out_dir(args.out, args.formats)
    robust: list[dict] = []
    results, written, rendered = verify_and_report(
        args.project, args.out, args.formats, only=args.only,
        max_runs=2 if args.quick else args.max_runs, overrides=overrides_of(args),
        executor=executor, cache=cache,
        progress_mode=progress_from_args(args), prepare_out=prepare_out_dir,
        robust=args.robust, robust_out=robust)
    print_summary(results)
    print_robust(robust)
    return report_rendering(rendered, written) or exit_code_for(results)
