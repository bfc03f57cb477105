"""``fgs-verify diff BASE.json NEW.json``: what changed between two verification runs."""

from __future__ import annotations

import argparse


def register(sub) -> None:
    p = sub.add_parser(
        "diff", help="compare two results.json: status and verdict changes, margin deltas, "
                     "changed inputs",
        description="Compare two results documents of 'fgs-verify run': requirement status "
                    "changes (a requirement verified in BASE and not in NEW is a regression), "
                    "case verdict changes with value and margin deltas (in the metric's unit; "
                    "margin % in percentage points), requirements and cases added or "
                    "removed, and the inputs that changed between the two runs (file and "
                    "field, from the contents both runs recorded).",
        epilog="Exit codes: 0 no requirement regressed, 1 a requirement regressed, 2 an "
               "unreadable or invalid results file (the broken field is named; nothing is "
               "compared). The markdown form (a heading and tables) is meant for a CI "
               "job summary or a pull-request comment.")
    p.add_argument("base", metavar="BASE.json", help="the earlier results (e.g. main)")
    p.add_argument("new", metavar="NEW.json", help="the later results (e.g. the branch)")
    p.add_argument("--format", choices=("text", "markdown", "json"), default="text",
                   help="output form (default text)")
    p.set_defaults(func=_diff)


def _diff(args: argparse.Namespace) -> int:
    from ..trace.diff import diff_results, format_markdown, format_text
    from .common import print_json
    from .report import read_results

    d = diff_results(*read_results(args.base, args.new))
    if args.format == "json":
        print_json(d)
    elif args.format == "markdown":
        print(format_markdown(d, args.base, args.new), end="")
    else:
        print(format_text(d, args.base, args.new))
    return d["exit_code"]
