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
                    "signed margin from that run, in one unit per row (the metric's: value, "
                    "threshold and margin; the margin also in %).")
    p.add_argument("--results", metavar="RESULTS.json",
                   help="results file of a run: add verdicts and margins")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    add_project_argument(p)
    p.set_defaults(func=_trace)


def _trace(args: argparse.Namespace) -> int:
    if args.results:
        from ..report.tables import one_unit_row
        from ..report.view import fmt, fmt_signed
        from .report import read_results

        (doc,) = read_results(args.results)
        rows = doc.as_json()["matrix"]
        if args.json:
            print_json(rows)
            return 0
        print("value, threshold and margin in the row's unit; the margin also in % of the "
              "threshold")
        print(f"{'requirement':<11} {'status':<12} {'criterion':<14} {'case':<15} "
              f"{'role':<11} {'verdict':<12} {'unit':<7} {'value':>10} {'threshold':>12} "
              f"{'margin':>10} {'margin %':>9}")
        for m in map(one_unit_row, rows):
            threshold = (f"{m['operator']} {fmt(m['threshold_in_unit'])}"
                         if m["threshold_in_unit"] is not None else
                         f"{m['operator']} {m['threshold_as_written']}")
            print(f"{m['requirement']:<11} {m['requirement_status']:<12} {m['criterion']:<14} "
                  f"{m['case'] or '—':<15} {m.get('role') or '':<11} "
                  f"{m['verdict'] or 'no case':<12} {m['unit'] or '1':<7} "
                  f"{fmt(m['value_in_unit']):>10} {threshold:>12} "
                  f"{fmt_signed(m['margin_in_unit']):>10} {fmt_signed(m['margin_pct']):>9}")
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
