"""``fgs-verify new requirement ID`` / ``new case ID``: write a commented template."""

from __future__ import annotations

import argparse
import sys

from .verify_args import add_project_argument
from pathlib import Path


def register(sub) -> None:
    p = sub.add_parser(
        "new", help="write a commented template for a new requirement or verification case",
        description="Create requirements/ID.yaml or verification/ID.yaml in the project from "
                    "a commented template that already validates; edit it, then run "
                    "'fgs-verify validate'. Existing files are never overwritten.")
    p.add_argument("kind", choices=("requirement", "case"), help="what to create")
    p.add_argument("id", metavar="ID", help="its id, e.g. GB-FGS-030 or VC-FGS-030-01 "
                                            "(also the file name)")
    p.add_argument("--verifies", metavar="REQ", nargs="+", default=None,
                   help="(case) requirement links, REQ-ID or REQ-ID#criterion "
                        "(default: a placeholder REQ-ID to edit)")
    add_project_argument(p)
    p.set_defaults(func=_new)


def _new(args: argparse.Namespace) -> int:
    from ..errors import Issue, SpecError
    from ..verify import default_registry
    from ..verify.scaffold import case_template, check_id, requirement_template

    problem = check_id(args.id)
    if problem:
        raise SpecError(Issue("<command line>", 1, 1, problem))
    registry = default_registry()
    if args.kind == "requirement":
        path = Path(args.project) / "requirements" / f"{args.id}.yaml"
        text = requirement_template(args.id, registry)
    else:
        path = Path(args.project) / "verification" / f"{args.id}.yaml"
        text = case_template(args.id, args.verifies or ["GB-FGS-010"], registry)
    if path.exists():
        raise SpecError(Issue(str(path), 1, 1, "file exists; not overwritten (choose another "
                                               "id or edit the file)"))
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "x", encoding="utf-8") as fh:
        fh.write(text)
    print(f"fgs-verify: wrote {path}; edit it, then run 'fgs-verify validate'", file=sys.stderr)
    return 0
