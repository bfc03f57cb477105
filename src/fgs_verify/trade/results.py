"""The trade results document (``trade.json``), its CSV table and its answer sentence.

``trade.json`` keys: ``schema``, ``schema_version``, ``generated_at``, ``name``, ``title``,
``description``, ``answer`` (one sentence), ``base`` (case, scenario, metric, statistic,
window), ``criteria`` (linked criteria, threshold in ``unit``; ``binding``: the one the
boundary is drawn for), ``verdict_rule`` (probability P_C, confidence, runs per point, the
zero-failure count, seeds, early look), ``design`` and ``factors``, ``points[]``
(``index, factors, value, value_interval, unit, statistic, verdict, reason, runs,
units_meeting, fraction, fraction_lower, fraction_upper, runs_needed, bound_value,
optimistic_value, checks, decided_early, run_values``), ``feasible`` (indices), ``boundary``,
``sensitivities``, ``cheapest``, ``figures`` and ``provenance`` (git, versions, options,
input file sha256 and the canonical content ``digests`` of the trade, base case, model and
requirements, which tell a current result from a stale one).
"""

from __future__ import annotations

import csv
import io
import math
from typing import Any

import numpy as np

from .analysis import boundaries, cheapest, point_cost, sensitivity
from .evaluate import PointResult, binding_link
from .plan import TradePlan

SCHEMA = "fgs-verify/trade"
SCHEMA_VERSION = 1
#: Bootstrap replicates of a point's statistic (its confidence band in the figures).
BOOTSTRAP_REPLICATES = 1000


def _g(x, digits: int = 3) -> str:
    if x is None:
        return "n/a"
    return f"{x:.{digits}g}" if isinstance(x, (int, float)) and not isinstance(x, bool) \
        else str(x)


def value_interval(r: PointResult, statistic_name: str, confidence: float
                   ) -> list[float] | None:
    """Two-sided bootstrap percentile interval of the point's statistic over its runs at
    level ``confidence`` (seeded by the point index: deterministic)."""
    from ..campaign.montecarlo import run_statistic

    v = np.asarray(r.run_values, dtype=float)
    if v.size < 2 or r.value is None:
        return None
    rng = np.random.default_rng(r.index)
    samples = v[rng.integers(0, v.size, size=(BOOTSTRAP_REPLICATES, v.size))]
    name = "max" if statistic_name == "value" else statistic_name
    stats = np.array([run_statistic(s, name) for s in samples])
    a = 0.5 * (1.0 - confidence)
    return [float(np.quantile(stats, a)), float(np.quantile(stats, 1.0 - a))]


def answer_sentence(plan: TradePlan, results: list[PointResult], bounds: list[dict],
                    best_cost: dict | None) -> str:
    """One sentence a designer can act on."""
    link = binding_link(plan)
    crit = (f"{link.requirement_id} ({link.operator} {link.threshold_text})")
    level = f"{100 * plan.probability:g} %/{100 * plan.confidence:g} %"
    passing = [r for r in results if r.verdict == "pass"]
    undecided = undecided_clause(plan, results)
    if not passing:
        done = [r for r in results if r.value is not None]
        if not done:
            return f"{crit}: no point could be evaluated."
        upper = link.operator in ("<", "<=")
        best = min(done, key=lambda r: r.value if upper else -r.value)
        where = ", ".join(f"{k} = {_g(v)}" for k, v in best.factors.items())
        if undecided:
            fails = sum(r.verdict == "fail" for r in results)
            return (f"{crit} at {level} is {undecided}; {fails} of the {len(results)} points "
                    f"fail and none passes yet; the best ({where}) reaches {_g(best.value)} "
                    f"{best.unit} ({best.verdict}).")
        return (f"{crit} is not met at {level} at any of the {len(results)} points; the best "
                f"({where}) reaches {_g(best.value)} {best.unit} ({best.verdict}).")
    text = f"{crit} is met at {level} at {len(passing)} of {len(results)} points"
    if undecided:
        text += f" ({undecided})"
    line = next((b for b in bounds if all(r["kind"] in ("upper", "lower", "none", "all")
                                           for r in b["rows"])), None)
    if line is not None:
        parts = []
        for row in line["rows"]:
            at = ", ".join(f"{k} = {_g(v)}" for k, v in row["at"].items())
            if row["kind"] in ("upper", "lower"):
                op = "<=" if row["kind"] == "upper" else ">="
                lim = f"{line['factor']} {op} {_g(row['limit'])}"
                if row["limit_optimistic"] is not None:
                    side = "up" if row["kind"] == "upper" else "down"
                    lim += f" (undecided {side} to {_g(row['limit_optimistic'])})"
            elif row["kind"] == "all":
                lim = f"any {line['factor']} in the range"
            else:
                lim = f"no {line['factor']} in the range"
            parts.append(f"{lim}{' at ' + at if at else ''}")
        unit = f" [{line['unit']}]" if line["unit"] else ""
        text += f": {'; '.join(parts)}{unit}"
    if best_cost is not None:
        where = ", ".join(f"{k} = {_g(v)}" for k, v in best_cost["factors"].items())
        text += f". Cheapest feasible point: {where} (cost {_g(best_cost['cost'])})"
    return text + "."


def undecided_clause(plan: TradePlan, results: list[PointResult]) -> str:
    """Why the inconclusive points are undecided and how to decide them ("" when none is):
    too few runs for the confidence rule (``--runs`` below its zero-failure count), or
    failing runs that more runs may outweigh."""
    open_points = [r for r in results if r.verdict == "inconclusive"]
    if not open_points:
        return ""
    runs = max(r.runs for r in open_points)
    head = f"undecided at {len(open_points)} of the {len(results)} points"
    if runs < plan.runs_needed:
        return (f"{head}: {runs} runs < {plan.runs_needed} needed (a pass needs "
                f"{plan.runs_needed} runs with none failing); 'trade run {plan.spec.name} "
                f"--runs {plan.runs_needed}', or without --runs, decides them")
    more = max((r.runs_needed or 0) for r in open_points)
    return (f"{head}: their failing runs leave the fraction's bounds on both sides of "
            f"{100 * plan.probability:g} %; up to {more} more runs would decide them "
            f"(--runs {runs + more})")


def point_record(plan: TradePlan, r: PointResult) -> dict:
    """One ``points[]`` entry."""
    return {
        "index": r.index, "factors": r.factors, "value": r.value,
        "value_interval": value_interval(r, plan.case.spec.statistic, plan.confidence),
        "unit": r.unit, "statistic": plan.case.spec.statistic, "verdict": r.verdict,
        "reason": r.reason, "runs": r.runs, "units_meeting": r.units_meeting,
        "fraction": r.fraction, "fraction_lower": r.fraction_lower,
        "fraction_upper": r.fraction_upper, "runs_needed": r.runs_needed,
        "bound_value": r.bound_value, "optimistic_value": r.optimistic_value,
        "cost": point_cost(plan, r.factors),
        "checks": [{"criterion": c, "verdict": v} for c, v in r.checks],
        "decided_early": r.decided_early, "seeds": list(r.seeds),
        "run_values": list(r.run_values),
    }


def _factor_record(f) -> dict:
    return {"name": f.key, "path": f.path, "set": f.set, "unit": f.unit,
            "label": f.label or f.key, "spacing": f.spacing, "cost": f.cost,
            "values": f.grid_values() if f.distribution is None else None,
            "distribution": f.distribution.model_dump() if f.distribution else None}


def build_trade_results(plan: TradePlan, results: list[PointResult], *,
                        options: dict[str, Any]) -> dict:
    """The ``trade.json`` document (deterministic apart from ``generated_at``)."""
    from ..trace.provenance import stamp, utc_timestamp

    link = binding_link(plan)
    bounds = boundaries(plan, results, link)
    best = cheapest(plan, results)
    case = plan.case.spec
    return {
        "schema": SCHEMA, "schema_version": SCHEMA_VERSION, "generated_at": utc_timestamp(),
        "name": plan.spec.name, "title": plan.spec.title,
        "description": plan.spec.description,
        "answer": answer_sentence(plan, results, bounds, best),
        "base": {"case": plan.spec.base.case, "scenario": case.scenario.model_dump(mode="json"),
                 "window": case.window.model_dump(mode="json"), "metric": case.metric,
                 "conditions": plan.case.conditions.model_dump(mode="json")
                 if plan.case.conditions is not None else {},
                 "statistic": case.statistic, "unit": plan.unit},
        "criteria": [{"requirement": lk.requirement_id, "criterion": lk.criterion_id,
                      "operator": lk.operator, "threshold": lk.threshold,
                      "threshold_text": lk.threshold_text, "unit": plan.unit,
                      "binding": lk == link} for lk in plan.case.links],
        "verdict_rule": {"probability": plan.probability, "confidence": plan.confidence,
                         "runs_per_point": len(plan.seeds), "runs_needed": plan.runs_needed,
                         "first_seed": plan.seeds[0] if plan.seeds else None,
                         "interpretation": "temporal (one unit per run)",
                         "early_look_runs": options.get("early_look_runs")},
        "design": plan.spec.design,
        "factors": [_factor_record(f) for f in plan.spec.factors],
        "points": [point_record(plan, r) for r in results],
        "feasible": [r.index for r in results if r.verdict == "pass"],
        "boundary": bounds, "sensitivities": sensitivity(plan, results), "cheapest": best,
        "figures": [],
        "provenance": {**stamp(plan.project.root, plan.files, options),
                       "digests": plan.digests},
    }


def trade_csv(doc: dict) -> str:
    """One row per point: factors, value, verdict, fractions, runs."""
    names = [f["name"] for f in doc["factors"]]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    unit = doc["base"]["unit"]
    w.writerow(["index", *names, f"value_{unit}", f"bound_value_{unit}", "verdict", "runs",
                "units_meeting", "fraction", "fraction_lower", "fraction_upper", "cost"])
    for p in doc["points"]:
        def cell(x):
            return "" if x is None or (isinstance(x, float) and not math.isfinite(x)) else x
        w.writerow([p["index"], *(cell(p["factors"][n]) for n in names), cell(p["value"]),
                    cell(p["bound_value"]), p["verdict"], p["runs"], cell(p["units_meeting"]),
                    cell(p["fraction"]), cell(p["fraction_lower"]), cell(p["fraction_upper"]),
                    cell(p["cost"])])
    return buf.getvalue()
