"""``fgs-verify trade run NAME`` / ``trade list``: design-space exploration (trades/*.yaml)."""

from __future__ import annotations

import argparse
import sys

from .executor_args import (add_cache_arguments, add_executor_arguments, cache_from_args,
                            executor_from_args, progress_from_args)
from .verify_args import add_project_argument


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {v}")
    return v


def register(sub) -> None:
    p = sub.add_parser(
        "trade", help="trade studies: sweep model fields and design choices, judge each point",
        description="Trade studies (trades/NAME.yaml): vary model fields (gyro ARW, FSC "
                    "latency, frame rate, FSM bandwidth ...) and scenario settings (the "
                    "controller) over a grid or a Latin-hypercube / Sobol sample, run every "
                    "point's Monte Carlo with the same seeds, and judge it against the base "
                    "case's requirement with a confidence-bounded verdict.")
    tsub = p.add_subparsers(dest="trade_command", metavar="ACTION", required=True)
    run = tsub.add_parser(
        "run", help="evaluate every point of a trade; write trade.json, trade.csv, figures",
        description="Evaluate every design point of trades/NAME.yaml through the verification "
                    "runner: the metric's statistic (in the metric's unit, e.g. mas), the "
                    "fraction of runs meeting the criterion with its one-sided Clopper-Pearson "
                    "bounds and the verdict (pass / fail / inconclusive at the trade's P_C and "
                    "confidence), then the feasible region, the interpolated boundary, the "
                    "global sensitivities and the cheapest feasible point. Writes trade.json, "
                    "trade.csv and the figures into --out as one set; nothing is written when "
                    "the trade is invalid.",
        epilog="Exit codes: 0 every point evaluated (whatever its verdict), 1 some point "
               "ended in error or not run, 2 invalid input, 3 internal error.")
    run.add_argument("name", metavar="NAME", help="trade name in <project>/trades/ (or a path "
                                                  "to a trade file)")
    run.add_argument("--points", metavar="N", type=_positive_int,
                     help="quick look: thin the grid evenly (ends kept) to at most N points, "
                          "or sample N points of an lhs / sobol design")
    run.add_argument("--runs", metavar="N", type=_positive_int,
                     help="quick look: N Monte Carlo runs per point instead of the trade's "
                          "(below the confidence rule's count no point can pass)")
    run.add_argument("--out", metavar="DIR", default=None,
                     help="output folder (default: <project>/reports/trades/NAME/)")
    run.add_argument("--no-early-stop", action="store_true",
                     help="run every planned seed at every point (default: a point that "
                          "clearly fails after its first 10 runs stops there)")
    add_executor_arguments(run, what="points' Monte Carlo simulations")
    add_cache_arguments(run)
    run.add_argument("--no-progress", action="store_true",
                     help="no progress output (a bar on a terminal, a line per stage else)")
    add_project_argument(run)
    run.set_defaults(func=_run)

    lst = tsub.add_parser(
        "list", help="the project's trades, their size and whether their results are current",
        description="List trades/*.yaml: name, design, factors, points, runs per point, and "
                    "the state of reports/trades/NAME/trade.json (current, stale with the "
                    "reason, or never run).")
    lst.add_argument("--json", action="store_true", help="print the list as JSON")
    add_project_argument(lst)
    lst.set_defaults(func=_list)


def _run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..report.writer import write_atomically
    from ..trade.plan import load_trade
    from ..trade.run import run_trade
    from .verify_args import check_out_dir

    root = Path(args.project)
    executor = executor_from_args(args)
    plan = load_trade(args.name, root, max_points=args.points, runs=args.runs)
    out = Path(args.out) if args.out else root / "reports" / "trades" / plan.spec.name
    check_out_dir(str(out), ())
    print(f"fgs-verify: trade {plan.spec.name}: {len(plan.points)} points x "
          f"{len(plan.seeds) or 1} runs (same seeds at every point)", file=sys.stderr)
    doc, files = run_trade(plan, jobs=executor.jobs, executor=executor,
                           cache=cache_from_args(args, root),
                           progress=progress_from_args(args) or False,
                           early=not args.no_early_stop,
                           options={"points": args.points, "runs": args.runs,
                                    "executor": executor.kind, "jobs": executor.jobs,
                                    "early_stop": not args.no_early_stop})
    written = write_atomically(files, out)
    print_trade_summary(doc)
    print(f"fgs-verify: wrote {', '.join(str(p) for p in written)}", file=sys.stderr)
    bad = [p for p in doc["points"] if p["verdict"] in ("error", "not_run")]
    for p in bad[:3]:
        print(f"fgs-verify: point {p['index']} {p['verdict']}: {p['reason']}", file=sys.stderr)
    return 1 if bad else 0


def print_trade_summary(doc: dict, file=None) -> None:
    """The answer, then one line per point (factors, value, verdict, fraction bound)."""
    file = file or sys.stdout
    names = [f["name"] for f in doc["factors"]]
    print(doc["answer"], file=file)
    head = "".join(f"{n:>14s}" for n in names)
    print(f"{'':6s}{head}{'value':>11s}  {'verdict':<13s}{'runs':>5s}  lower bound", file=file)
    for p in doc["points"]:
        vals = "".join(f"{_cell(p['factors'][n]):>14s}" for n in names)
        value = f"{p['value']:.3g}" if p["value"] is not None else "—"
        low = f"{100 * p['fraction_lower']:.1f} %" if p["fraction_lower"] is not None else ""
        print(f"{p['index']:>5d} {vals}{value:>11s}  {p['verdict']:<13s}{p['runs']:>5d}  {low}",
              file=file)


def _cell(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def _list(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..errors import SpecError
    from ..spec.validation import validate_document
    from ..spec.yaml_source import load_yaml
    from ..trade.factors import grid_size
    from ..trade.plan import TRADES_DIR, trade_names
    from ..trade.report import load_trade_results
    from ..trade.spec import TradeSpec
    from .common import print_json

    root = Path(args.project)
    results = {r["name"]: r for r in load_trade_results(root)}
    rows = []
    for name in trade_names(root):
        path = root / TRADES_DIR / f"{name}.yaml"
        try:
            spec = validate_document(load_yaml(path), TradeSpec)
        except SpecError as exc:
            rows.append({"name": name, "valid": False, "error": exc.issues[0].format()})
            continue
        res = results.get(spec.name)
        state = ("never run" if res is None else
                 "stale: " + "; ".join(res["stale_reasons"]) if res["stale"] else
                 "current, quick look (--points/--runs)" if res["quick_look"] else "current")
        rows.append({"name": spec.name, "valid": True, "title": spec.title,
                     "design": spec.design, "factors": [f.key for f in spec.factors],
                     "points": grid_size(spec) if spec.design == "grid" else spec.samples,
                     "runs": spec.monte_carlo.runs, "results": state,
                     "answer": res["answer"] if res else None})
    if args.json:
        print_json(rows)
        return 0
    if not rows:
        print(f"no trades in {root / TRADES_DIR} (create one with 'fgs-verify new trade NAME')")
    for r in rows:
        if not r["valid"]:
            print(f"{r['name']:<28s} INVALID  {r['error']}")
            continue
        print(f"{r['name']:<28s} {r['design']:<6s} {' x '.join(r['factors']):<34s} "
              f"{r['points']:>6d} points x {r['runs']} runs  [{r['results']}]")
        print(f"{'':28s} {r['title']}")
    return 0
