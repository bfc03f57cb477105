"""Run one robust case: compliance design, Sobol sensitivity, worst-case search (issue 22).

1. **Compliance.** A space-filling design (``design.kind``: Sobol / LHS) of ``points``
   parameter samples, each with ``seeds_per_point`` fresh seeds (point ``i`` runs
   ``seed + i k .. seed + i k + k - 1``): every run is an independent draw of "this design
   under its stated uncertainty", so the fraction of runs meeting the bound estimates the
   probability of compliance; the verdict is its one-sided Clopper–Pearson bound against
   the criterion's P_C at its confidence (:mod:`.compliance`). With ``early_stop`` the first
   :data:`~fgs_verify.verify.robust_check.EARLY_LOOK_RUNS` runs are a first look, and a clear
   failure there (the trades' rule, :func:`fgs_verify.trade.verdict.clearly_fails`) stops
   the design: a pass is never decided early.
2. **What drives it.** A Saltelli design over the assumptions (one seed, ``seed``, at every
   point: common random numbers, so the indices are those of the parameters, not of the
   seed), Sobol first-order and total indices of the metric and of the failure indicator
   with bootstrap intervals (:mod:`.sensitivity`).
3. **Worst case.** Differential evolution on the margin (the same single seed), its first
   generation the compliance design's worst points (:mod:`.worst_case`), within
   ``worst_case.budget`` runs.

Every run goes through the verification runner and the campaign engine (:mod:`.plan`), so
the result cache serves a rerun without simulating.
"""

from __future__ import annotations

import math
import time

import numpy as np

from .compliance import compliance
from .plan import RobustPlan, RobustRunError, plan_robust, run_points
from .words import assumption_label, deciding_line

#: The ECSS reading of the probability of compliance.
ECSS_INTERPRETATION = (
    "ensemble (ECSS-E-ST-60-10C): each run is one unit, a draw of the population 'this "
    "design under its stated uncertainty' (parameters from their distributions, a fresh "
    "disturbance and noise seed); the requirement's P_C is read as the probability that an "
    "exposure of such a system meets the bound, and the Clopper–Pearson bound says what the "
    "sample shows at the stated confidence. It covers only the uncertainties declared in "
    "the model's 'uncertainty:' section.")


def _values(plan: RobustPlan, runs_of_points: list[tuple]) -> list[list[float]]:
    out = []
    for runs in runs_of_points:
        bad = [r for r in runs if r.status != "ok" or r.value is None]
        if bad:
            raise RobustRunError(f"{bad[0].status}: {bad[0].reason}")
        out.append([float(r.value) for r in runs])
    return out


def _margins(plan: RobustPlan, values) -> np.ndarray:
    from ..verify.verdicts import margin

    return np.array([margin(v, plan.link.operator, plan.link.threshold)[0] for v in values])


def _meets(plan: RobustPlan, values) -> np.ndarray:
    from ..trade.verdict import meets

    return meets(np.asarray(values, dtype=float), plan.link.operator, plan.link.threshold)


def _compliance(plan: RobustPlan, runner: dict) -> tuple[dict, np.ndarray, np.ndarray]:
    """(record, the design's unit points (m, D), their worst margins (m,))."""
    from ..trade.verdict import clearly_fails
    from ..verify.robust_check import EARLY_LOOK_RUNS
    from .design import unit_design

    b = plan.block
    k = b.seeds_per_point
    u = unit_design(b.design.kind, b.design.points, plan.dimension, b.seed)
    firsts = [b.seed + i * k for i in range(len(u))]
    first_look = math.ceil(EARLY_LOOK_RUNS / k)
    looks = ([slice(0, first_look), slice(first_look, len(u))]
             if b.early_stop and first_look < len(u) else [slice(0, len(u))])
    values: list[list[float]] = []
    stopped = False
    for n, look in enumerate(looks):
        got = run_points(plan, u[look], firsts[look], k, tag="U", **runner)
        values.extend(_values(plan, got))
        flat = [v for vs in values for v in vs]
        if n + 1 < len(looks) and clearly_fails(flat, plan.link.operator, plan.link.threshold,
                                                plan.probability, plan.confidence):
            stopped = True
            break
    flat = np.array([v for vs in values for v in vs])
    c = compliance(_meets(plan, flat), plan.probability, plan.confidence)
    rec = {**c.verdict.to_dict(), "interpretation": "ensemble",
           "points": len(values), "points_planned": len(u), "seeds_per_point": k,
           "seeds": [firsts[0], firsts[len(values) - 1] + k - 1],
           "stopped_early": stopped, "design": b.design.kind,
           "values": [float(v) for v in flat]}
    if stopped:
        rec["explanation"] += (f" (stopped after the first look of {len(flat)} runs: a clear "
                               "failure)")
    worst_margin = np.array([min(_margins(plan, vs)) for vs in values])
    return rec, u[:len(values)], worst_margin


def _sensitivity(plan: RobustPlan, runner: dict) -> dict | None:
    from .sensitivity import saltelli_design, sobol_indices

    b = plan.block
    n = b.sensitivity.base_samples
    if not n:
        return None
    groups = list(plan.groups)
    u = saltelli_design(plan.dimension, n, b.seed, groups=groups)
    got = run_points(plan, u, [b.seed] * len(u), 1, tag="S", **runner)
    y = np.array([vs[0] for vs in _values(plan, got)])
    fails = (~_meets(plan, y)).astype(float)
    kw = dict(seed=b.seed, groups=groups)
    metric = sobol_indices(y, plan.names, **kw).to_json()
    failure = sobol_indices(fails, plan.names, **kw).to_json()
    return {"base_samples": n, "runs": len(u), "seed": b.seed,
            "metric": metric, "failure": failure,
            "failing_runs": int(fails.sum()), "labels": {
                g: assumption_label(g) for g in plan.assumptions}}


def _worst(plan: RobustPlan, runner: dict, start: np.ndarray, start_margins: np.ndarray
           ) -> dict | None:
    from .worst_case import worst_case

    b = plan.block
    if not b.worst_case.budget:
        return None
    seen: dict[bytes, float] = {}

    def margins(pts: np.ndarray) -> np.ndarray:
        got = run_points(plan, pts, [b.seed] * len(pts), 1, tag="W", **runner)
        m = _margins(plan, [vs[0] for vs in _values(plan, got)])
        for p, x in zip(pts, m, strict=True):
            seen[p.tobytes()] = float(x)
        return m

    w = worst_case(margins, plan.dimension, budget=b.worst_case.budget, start=start,
                   start_margins=start_margins, population=b.worst_case.population,
                   seed=b.seed, vectorized=True)
    row = plan.values(np.array([w.u]))[0]
    from ..verify.verdicts import margin

    value = (plan.link.threshold - w.margin if plan.link.operator in ("<", "<=")
             else plan.link.threshold + w.margin)
    _, pct = margin(value, plan.link.operator, plan.link.threshold)
    return {"margin": w.margin, "margin_pct": pct, "value": value, "unit": plan.unit,
            "verdict": "pass" if bool(_meets(plan, [value])[0]) else "fail",
            "parameters": plan.named(row), "evaluations": w.evaluations,
            "converged": w.converged, "seed": b.seed, "budget": b.worst_case.budget}


def run_robust_case(project, case, registry=None, *, executor=None, cache=None,
                    progress=False) -> dict:
    """The robust record of ``case`` (see the module docstring; :mod:`.store` writes it).
    ``executor``: ``ExecutorSpec`` / open ``Executor`` (default serial)."""
    from ..verify.robust_check import planned_runs

    plan = plan_robust(project, case, registry)
    if not hasattr(executor, "map"):
        from ..campaign.executors import ExecutorSpec

        with (executor or ExecutorSpec()).open() as opened:
            return run_robust_case(project, case, plan.registry, executor=opened,
                                   cache=cache, progress=progress)
    tally: dict = {}
    runner = dict(executor=executor, cache=cache, progress=progress, tally=tally)
    t0 = time.perf_counter()
    rec = _base_record(plan)
    try:
        comp, start, start_m = _compliance(plan, runner)
        sens = _sensitivity(plan, runner)
        worst = _worst(plan, runner, start, start_m)
    except RobustRunError as exc:
        rec.update(verdict="error", reason=str(exc))
        comp, sens, worst = None, None, None
    else:
        rec.update(verdict=comp["verdict"], reason=comp["explanation"])
    planned = planned_runs(plan.block, len(plan.assumptions))
    rec.update(compliance=comp, sensitivity=sens, worst_case=worst,
               deciding=deciding_line(sens),
               budget={"planned": planned, "max_runs": plan.block.max_runs,
                       "runs": tally.get("runs", 0), "simulated": tally.get("simulated", 0),
                       "reused": tally.get("reused", 0),
                       "elapsed_s": round(time.perf_counter() - t0, 3)})
    return rec


def _base_record(plan: RobustPlan) -> dict:
    link = plan.link
    params = [{"path": p.path, "assumption": g, "distribution": p.kind, "nominal": nom,
               "source": p.source}
              for p, nom, g in zip(plan.space.parameters, plan.space.nominal, plan.groups,
                                   strict=False)]
    params += [{"path": name, "assumption": name, "distribution": "uniform",
                "range": [lo, hi], "source": "uncertainty.conditions of the case"}
               for name, lo, hi in plan.conditions]
    return {"schema": "fgs-verify/robust", "case": plan.case.spec.id,
            "title": plan.case.spec.title, "role": plan.case.spec.role,
            "criterion": f"{link.requirement_id}#{link.criterion_id}",
            "operator": link.operator, "threshold": link.threshold,
            "threshold_text": link.threshold_text, "unit": plan.unit,
            "probability": plan.probability, "confidence": plan.confidence,
            "ecss_interpretation": ECSS_INTERPRETATION, "parameters": params}


__all__ = ["ECSS_INTERPRETATION", "RobustRunError", "run_robust_case"]
