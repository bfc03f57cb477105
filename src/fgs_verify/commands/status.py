"""``fgs-verify status [RESULTS.json]``: is a results document still true of the project?"""

from __future__ import annotations

import argparse

from .verify_args import add_project_argument, in_project


def register(sub) -> None:
    p = sub.add_parser(
        "status", help="is each requirement and case of a results.json current, stale, "
                       "suspect or never run?",
        description="Compare the inputs a results.json was made from (the validated content "
                    "of every requirement, case and model file, replayed telemetry, the "
                    "simulation code and library versions) with the project now, and say for "
                    "each requirement and case: current; stale (an input its verdict depends "
                    "on changed: the file and field are named); suspect (a parent's, or its "
                    "own, statement changed while its criteria did not, as Doorstop's suspect "
                    "links); never run. Comments, key order and free-text fields (titles, "
                    "descriptions) are not changes.",
        epilog="Exit codes: 0 everything current, 1 anything stale, suspect or never run, "
               "2 unreadable results or invalid project.")
    p.add_argument("results", nargs="?", default=None, metavar="RESULTS.json",
                   help="results document of 'fgs-verify run' (default: "
                        "<project>/reports/results.json)")
    p.add_argument("--json", action="store_true", help="print the states as JSON")
    add_project_argument(p)
    p.set_defaults(func=_status)


def _overrides(results, where: str) -> tuple:
    """The ``--set`` overrides the run used (so its models are compared like for like)."""
    recorded = results.provenance.options.get("overrides") or []
    if not recorded:
        return ()
    from ..errors import NO_PLACE, Issue, SpecError
    from ..spec.overrides import Override, parse_path

    try:
        return tuple(Override(parse_path(o["path"]), o["value"]) for o in recorded)
    except (TypeError, KeyError, ValueError, SpecError):
        raise SpecError(Issue(where, *NO_PLACE, "provenance.options.overrides: expected a "
                                                "list of {path, value} as 'run --set' "
                                                "records them")) from None


def _status(args: argparse.Namespace) -> int:
    from ..campaign.fingerprint import code_identity
    from ..trace.inputs import project_inputs
    from ..trace.status import format_text, freshness, summary
    from ..verify import load_project
    from .common import print_json
    from .report import read_results

    if args.results is None:
        args.results = in_project(args, "reports", "results.json")
    (results,) = read_results(args.results)
    project = load_project(args.project, overrides=_overrides(results, args.results))
    project.raise_for_errors()
    rows = freshness(results, project, project_inputs(project), code_identity())
    s = summary(rows)
    if args.json:
        print_json({"results": args.results, "generated_at": results.generated_at,
                    "requirements": [r.as_json() for r in rows if r.kind == "requirement"],
                    "cases": [r.as_json() for r in rows if r.kind == "case"],
                    "summary": {k: v for k, v in s.items() if k != "exit_code"},
                    "exit_code": s["exit_code"]})
    else:
        print(format_text(rows, f"{args.results} ({results.generated_at})"))
    return s["exit_code"]
