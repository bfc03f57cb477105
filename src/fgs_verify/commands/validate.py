"""``fgs-verify validate``: check every requirement, case and model file in one pass."""

from __future__ import annotations

import argparse
import sys

from .verify_args import add_project_argument


def register(sub) -> None:
    p = sub.add_parser(
        "validate", help="check requirements/, verification/ and the models they use",
        description="Parse and cross-check every file of the project folder (--project, "
                    "default: the current directory) and print every problem at once as "
                    "'path:line:col: error|warning: message': YAML syntax, unsafe tags, "
                    "duplicate keys and ids, unknown fields, bad ids, links to unknown "
                    "requirements, parent cycles, unknown metrics (with close matches), "
                    "thresholds whose unit does not fit the metric. Warnings: a requirement "
                    "or criterion with no case, a case linked to nothing.",
        epilog="Exit codes: 0 valid (warnings allowed), 2 at least one error "
               "(or a warning with --strict).")
    p.add_argument("--strict", action="store_true",
                   help="treat warnings as errors (exit 2 when any warning is printed)")
    add_project_argument(p)
    p.set_defaults(func=_validate)


def _validate(args: argparse.Namespace) -> int:
    from ..verify import load_project

    from ..errors import SpecError
    from ..report.document import load_document_settings

    project = load_project(args.project)
    try:   # project.yaml (the report's document control) is an input too
        load_document_settings(args.project)
        settings_issues = []
    except SpecError as exc:
        settings_issues = list(exc.issues)
    for issue in (*project.issues, *settings_issues):
        print(issue.format(), file=sys.stderr)
    n_err, n_warn = len(project.errors) + len(settings_issues), len(project.warnings)
    print(f"fgs-verify: {len(project.requirements)} requirement(s), {len(project.cases)} "
          f"case(s), {len(project.models)} model(s): {n_err} error(s), {n_warn} warning(s)",
          file=sys.stderr)
    return 2 if n_err or (args.strict and n_warn) else 0
