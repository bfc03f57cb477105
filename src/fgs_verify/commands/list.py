"""``fgs-verify list``: requirements, cases or metrics on the terminal."""

from __future__ import annotations

import argparse

from .common import print_json
from .verify_args import add_project_argument


def register(sub) -> None:
    p = sub.add_parser(
        "list", help="print the requirements (or cases, metrics) of the project",
        description="List the project's requirements (id, method, spec status, criteria, "
                    "linked cases, title), its verification cases, or the registered metrics "
                    "(name, unit, description).")
    p.add_argument("what", nargs="?", choices=("requirements", "cases", "metrics"),
                   default="requirements", help="what to list (default: requirements)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    add_project_argument(p)
    p.set_defaults(func=_list)


def _list(args: argparse.Namespace) -> int:
    from ..verify import default_registry, load_project

    registry = default_registry()
    if args.what == "metrics":
        rows = [{"name": m.name, "unit": m.unit or "1", "conditions":
                 list(m.conditions.model_fields), "description": m.summary} for m in
                sorted(registry, key=lambda m: m.name)]
        if args.json:
            print_json(rows)
        for r in [] if args.json else rows:
            cond = f" [{', '.join(r['conditions'])}]" if r["conditions"] else ""
            print(f"{r['name']:<20} {r['unit']:<7} {r['description']}{cond}")
        return 0
    project = load_project(args.project, registry)
    project.raise_for_errors()
    if args.what == "cases":
        rows = [{"id": cid, "verifies": list(c.spec.verifies), "metric": c.spec.metric,
                 "statistic": c.spec.statistic, "role": c.spec.role, "title": c.spec.title}
                for cid, c in sorted(project.cases.items())]
        if args.json:
            print_json(rows)
            return 0
        for r in rows:
            print(f"{r['id']:<15} {r['metric']:<18} {r['statistic']:<7} {r['role']:<11} "
                  f"{', '.join(r['verifies']) or '(none)'}")
        return 0
    rows = [{"id": rid, "method": r.spec.method, "status": r.spec.status,
             "criteria": [c.id for c in r.spec.criteria],
             "cases": [c.spec.id for c in project.cases_for(rid)], "title": r.spec.title}
            for rid, r in sorted(project.requirements.items())]
    if args.json:
        print_json(rows)
        return 0
    for r in rows:
        print(f"{r['id']:<11} {r['method']:<9} {r['status']:<9} "
              f"{len(r['criteria'])} criteria  {len(r['cases']):>2} case(s)  {r['title']}")
    return 0
