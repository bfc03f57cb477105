"""``fgs-verify trace``: the traceability matrix on the terminal."""

from __future__ import annotations

import argparse

from .common import print_json
from .verify_args import add_project_argument


def register(sub) -> None:
    p = sub.add_parser(
        "trace", help="print the matrix requirement criterion <-> case (<-> verdict, margin)",
        description="Print the traceability matrix. Without --results: every requirement "
                    "criterion and the cases linked to it (from the YAML files). With "
                    "--results RESULTS.json: also each case's verdict, value, threshold and "
                    "signed margin (metric unit and %%) from that run.")
    p.add_argument("--results", metavar="RESULTS.json",
                   help="results file of a run: add verdicts and margins")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    add_project_argument(p)
    p.set_defaults(func=_trace)


def _trace(args: argparse.Namespace) -> int:
    if args.results:
        from ..report.view import fmt, fmt_signed
        from .report import load_results

        rows = load_results(args.results)["matrix"]
        if args.json:
            print_json(rows)
            return 0
        print(f"{'requirement':<11} {'status':<12} {'criterion':<14} {'case':<15} "
              f"{'role':<11} {'verdict':<12} {'value':>14} {'threshold':>16} {'margin':>10} "
              f"{'%':>8}")
        for m in rows:
            value = (f"{fmt(m['value'])} {m['unit'] or ''}".strip() if m["value"] is not None
                     else "—")
            print(f"{m['requirement']:<11} {m['requirement_status']:<12} {m['criterion']:<14} "
                  f"{m['case'] or '—':<15} {m.get('role') or '':<11} "
                  f"{m['verdict'] or 'no case':<12} {value:>14} "
                  f"{m['operator'] + ' ' + m['threshold']:>16} {fmt_signed(m['margin']):>10} "
                  f"{fmt_signed(m['margin_pct']):>8}")
        return 0
    from ..verify import load_project, trace_rows

    project = load_project(args.project)
    project.raise_for_errors()
    rows = trace_rows(project)
    if args.json:
        print_json(rows)
        return 0
    for r in rows:
        check = f"{r['metric']} {r['operator']} {r['threshold']}"
        print(f"{r['requirement']:<11} {r['criterion']:<14} {check:<34} "
              f"{', '.join(r['cases']) or '(no case)'}")
    return 0
