"""``fgs-verify new requirement ID`` / ``new case ID``: write a commented template."""

from __future__ import annotations

import argparse
import sys

from pathlib import Path

from .verify_args import add_project_argument


def register(sub) -> None:
    p = sub.add_parser(
        "new", help="write a commented template for a new requirement or verification case",
        description="Create requirements/ID.yaml, verification/ID.yaml or trades/NAME.yaml "
                    "in the project from a commented template that already validates; edit "
                    "it, then run 'fgs-verify validate' (a trade: 'fgs-verify trade run "
                    "NAME'). Existing files are never overwritten.")
    p.add_argument("kind", choices=("requirement", "case", "trade"), help="what to create "
                   "(trade: trades/NAME.yaml, a trade study; run it with 'fgs-verify trade run')")
    p.add_argument("id", metavar="ID", help="its id, e.g. GB-FGS-030 or VC-FGS-030-01 "
                                            "(also the file name); a trade's NAME, e.g. "
                                            "gyro-vs-rate")
    p.add_argument("--verifies", metavar="REQ", nargs="+", default=None,
                   help="(case) requirement links, REQ-ID or REQ-ID#criterion "
                        "(default: GB-FGS-010 if the project has it, else none: the case "
                        "then validates with a 'linked to no requirement' warning)")
    add_project_argument(p)
    p.set_defaults(func=_new)


def _new(args: argparse.Namespace) -> int:
    from ..errors import NO_PLACE, Issue, SpecError
    from ..verify import default_registry
    from ..verify.scaffold import case_template, check_id, requirement_template

    if args.kind == "trade":
        from ..trade.template import check_name
    problem = check_name(args.id) if args.kind == "trade" else check_id(args.id)
    if problem:
        raise SpecError(Issue("<command line>", *NO_PLACE, problem))
    registry = default_registry()
    root = Path(args.project)
    if args.kind == "trade":
        from ..trade.template import simulation_case, trade_template

        path = root / "trades" / f"{args.id}.yaml"
        text = trade_template(args.id, simulation_case(root))
    elif args.kind == "requirement":
        path = root / "requirements" / f"{args.id}.yaml"
        text = requirement_template(args.id, registry, parents=_objective_ids(root)[:1])
    else:
        path = root / "verification" / f"{args.id}.yaml"
        verifies = args.verifies
        if verifies is None:   # a placeholder link only where it resolves; else link later
            verifies = (["GB-FGS-010"] if (root / "requirements" / "GB-FGS-010.yaml").is_file()
                        else [])
        text = case_template(args.id, verifies, registry, model=_model_name(root),
                             linked=linked_criterion(root, verifies, registry))
    if path.exists():
        raise SpecError(Issue(str(path), *NO_PLACE, "file exists; not overwritten (choose another "
                                               "id or edit the file)"))
    if not text.startswith("# yaml-language-server:"):   # editors: complete and check
        from ..verify.scaffold import schema_modeline
        text = schema_modeline(args.kind) + text
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "x", encoding="utf-8") as fh:
        fh.write(text)
    from ..interchange.schemas import ensure_project_schemas
    ensure_project_schemas(root)   # what the $schema line points at (.fgs-verify/schemas/)
    then = (f"fgs-verify trade run {args.id} --points 4 --runs 5" if args.kind == "trade"
            else "fgs-verify validate")
    print(f"fgs-verify: wrote {path}; edit it, then run '{then}'", file=sys.stderr)
    return 0


def _objective_ids(root: Path) -> list[str]:
    """Science-objective ids of the project (``requirements/_*.yaml``), in file order."""
    from ..errors import SpecError
    from ..spec.yaml_source import load_yaml

    ids: list[str] = []
    for path in sorted((root / "requirements").glob("_*.yaml")):
        try:
            data = load_yaml(path).data
        except SpecError:
            continue
        for obj in (data.get("objectives") or []) if isinstance(data, dict) else []:
            if isinstance(obj, dict) and isinstance(obj.get("id"), str):
                ids.append(obj["id"])
    return ids


def _model_name(root: Path) -> str:
    """``gigabit`` when the project has it, else its first model, else ``gigabit``."""
    names = sorted(p.stem for p in (root / "models").glob("*.yaml"))
    return "gigabit" if "gigabit" in names or not names else names[0]


def linked_criterion(root: Path, verifies: list[str], registry):
    """The metric (and kind) of the first link of ``verifies`` that names a criterion of a
    requirement file of the project (``REQ#criterion``, or ``REQ`` with one criterion);
    None when none does (the template's default metric). Read leniently: a file that does
    not parse yet is skipped (``validate`` reports it)."""
    from ..errors import SpecError
    from ..spec.yaml_source import load_yaml
    from ..verify.scaffold import LinkedCriterion

    for link in verifies:
        rid, _, cid = link.partition("#")
        path = root / "requirements" / f"{rid}.yaml"
        try:
            data = load_yaml(path).data if path.is_file() else None
        except SpecError:
            continue
        crits = [c for c in (data or {}).get("criteria") or [] if isinstance(c, dict)]
        if cid:
            crits = [c for c in crits if c.get("id") == cid]
        if len(crits) != 1 or not isinstance(crits[0].get("metric"), str):
            continue
        name = crits[0]["metric"]
        metric = registry[name] if name in registry else None
        given = crits[0].get("conditions") or {}
        simulation, needs = True, ()
        if metric is not None:
            fields = metric.conditions.model_fields
            needs = tuple(k for k, f in fields.items() if f.is_required() and k not in given)
            try:   # conditions still to be written count as absent
                simulation = bool(metric.needs_simulation(metric.conditions.model_construct(
                    **{k: None for k in needs}, **given)))
            except Exception:   # a condition the template leaves open decides: optics
                simulation = False
        return LinkedCriterion(name, statistical=crits[0].get("probability") is not None,
                               simulation=simulation, needs=needs)
    return None
