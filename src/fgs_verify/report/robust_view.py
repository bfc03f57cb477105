"""The report's "Robust verdicts" section: one block per robust case's last result (issue 22).

Reads the robust entries handed to the report beside the trades
(:func:`fgs_verify.robust.store.robust_entries`: ``{"kind": "robust", ...}``, with their
freshness): the probability of compliance with its Clopper–Pearson bounds and the ECSS
reading, the worst case found with its parameter values, the Sobol bar chart
(:mod:`.robust_plots`), the assumptions that decide the verdict in words, and the budget.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .figures import FigureBook
from .robust_plots import sobol_payload


@dataclass(frozen=True)
class RobustView:
    name: str
    title: str
    freshness: str            # "fresh", "stale", "never run"
    verdict: str              # pass / fail / inconclusive / error / not_run
    answer: str
    deciding: str             # the one or two assumptions, in words
    lines: list[str] = field(default_factory=list)
    #: (parameter, value at the worst case, nominal value)
    worst: list[tuple[str, str, str]] = field(default_factory=list)
    stale_reasons: list[str] = field(default_factory=list)
    rerun: str = ""
    figures: list[tuple[str, str]] = field(default_factory=list)  # (key, caption)


def _pct(x: float) -> str:
    return f"{100.0 * x:.4g} %"


def _lines(r: dict) -> list[str]:
    out = []
    c = r.get("compliance")
    if c:
        out.append(f"Probability of compliance with {r['criterion']} ({r['operator']} "
                   f"{r['threshold_text']}): {int(c['units_meeting'])} of {int(c['n_units'])} "
                   f"runs meet it ({_pct(c['fraction'])}), one-sided {_pct(c['confidence'])} "
                   f"Clopper–Pearson bounds [{_pct(c['fraction_lower'])}, "
                   f"{_pct(c['fraction_upper'])}] against P_C {_pct(c['probability'])}: "
                   f"{c['verdict']}. {c['points']} of {c['points_planned']} {c['design']} "
                   f"design points x {c['seeds_per_point']} seeds "
                   f"{c['seeds'][0]}..{c['seeds'][1]}"
                   + ("; stopped early: a clear failure." if c.get("stopped_early") else "."))
    elif r.get("reason"):
        out.append(f"{r.get('verdict')}: {r['reason']}")
    out.append(f"Interpretation: {r.get('ecss_interpretation', '')}")
    w = r.get("worst_case")
    if w:
        out.append(f"Worst case found: {w['value']:.4g} {r.get('unit', '')} (margin "
                   f"{w['margin']:+.4g} {r.get('unit', '')}, {w['margin_pct']:+.3g} %, "
                   f"{w['verdict']}) after {w['evaluations']} runs of a differential-evolution "
                   f"search (seed {w['seed']}, budget {w['budget']}; the worst point found, "
                   "not a proof that none is worse).")
    b = r.get("budget")
    if b:
        out.append(f"Budget: {b['runs']} runs (planned at most {b['planned']['total']}, "
                   f"max_runs {b['max_runs']}; {b['simulated']} simulated, {b['reused']} from "
                   f"the cache) in {b['elapsed_s']:.1f} s.")
    return out


def robust_view(results: dict, book: FigureBook) -> list[RobustView]:
    """One block per robust entry of ``results["trades"]`` (see the module docstring)."""
    out = []
    for e in results.get("trades") or []:
        if e.get("kind") != "robust":
            continue
        rerun = e.get("rerun", "")
        if e.get("never_run"):
            out.append(RobustView(e["name"], e.get("title", e["name"]), "never run",
                                  "not_run", f"never run: {rerun}", "", rerun=rerun))
            continue
        r = e.get("record") or {}
        figs = []
        key = book.add("sobol", sobol_payload(r)) if r else None
        if key:
            figs.append((key, f"{e['name']}: Sobol first-order and total indices per "
                              "assumption, with bootstrap intervals"))
        nominal = {q["path"]: q.get("nominal") for q in r.get("parameters", [])}
        worst = [(k, f"{v:.6g}", "—" if nominal.get(k) is None else f"{nominal[k]:.6g}")
                 for k, v in ((r.get("worst_case") or {}).get("parameters") or {}).items()]
        out.append(RobustView(
            e["name"], e.get("title", e["name"]), "stale" if e.get("stale") else "fresh",
            r.get("verdict", "error"), e.get("answer", ""),
            (r.get("deciding") or {}).get("line", ""), _lines(r) if r else [], worst,
            list(e.get("stale_reasons", [])), rerun, figs))
    return out


__all__ = ["RobustView", "robust_view"]
