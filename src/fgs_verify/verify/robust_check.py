"""A robust case's ``uncertainty:`` block against its model and its budget (issue 22).

:func:`select_parameters` turns the block's selection (``--set`` paths, prefixes ending in
``.``, or ``all``) into the model's uncertain parameters; :func:`assumption_of` names the
assumption a path belongs to (``fsm.natural_frequency_rad_s.x`` and ``.y`` are one: the
Sobol indices are per assumption); :func:`planned_runs` is the budget a plan spends at
most. :func:`robust_issues` (called by the project loader) locates every problem at its
entry, so a bad block is an input error (exit 2) before anything runs.
"""

from __future__ import annotations

import re

from ..errors import Issue
from ..pointing.sizing import zero_failure_runs

_AXIS = re.compile(r"\.(x|y)$")
_CAMERA = re.compile(r"\.cameras\.\d+\.")

#: Runs of the first look of the compliance design (a clear failure stops there; as trades).
EARLY_LOOK_RUNS = 10


def select_parameters(uncertain: list, selection) -> tuple[list, list[tuple[int, str]]]:
    """(the selected parameters of ``uncertain`` (UncertainParameter, model order), the
    entries that select none: (index, entry)). ``selection``: ``"all"`` or entries."""
    if selection == "all":
        return list(uncertain), []
    chosen, empty = set(), []
    for i, entry in enumerate(selection):
        hit = [p.path for p in uncertain
               if (p.path.startswith(entry) if entry.endswith(".") else p.path == entry)]
        if not hit:
            empty.append((i, entry))
        chosen.update(hit)
    return [p for p in uncertain if p.path in chosen], empty


def assumption_of(path: str, group_axes: bool = True) -> str:
    """The assumption ``path`` belongs to: without its axis (``.x``/``.y``) and with the
    camera index as ``*`` when ``group_axes``; else the path itself."""
    if not group_axes:
        return path
    return _CAMERA.sub(".cameras.*.", _AXIS.sub("", path))


def condition_names(block) -> list[str]:
    """The scenario conditions the block varies, in a fixed order."""
    return [name for name in ("elevation_deg",) if getattr(block.conditions, name) is not None]


def groups_of(paths: list[str], block) -> list[str]:
    """The assumption of every design dimension (parameters, then conditions)."""
    return [assumption_of(p, block.group_axes) for p in paths] + condition_names(block)


def planned_runs(block, n_groups: int) -> dict[str, int]:
    """At most how many runs each part of a plan spends (and their total)."""
    compliance = block.design.points * block.seeds_per_point
    sensitivity = block.sensitivity.base_samples * (n_groups + 2)
    worst = block.worst_case.budget
    return {"compliance": compliance, "sensitivity": sensitivity, "worst_case": worst,
            "total": compliance + sensitivity + worst}


def robust_issues(case, models: dict, registry) -> list[Issue]:
    """Located problems of ``case``'s robust block (a LoadedCase whose spec has one)."""
    block, doc = case.spec.robust, case.document
    at = ("uncertainty",)
    issues: list[Issue] = []
    model = models.get(case.model_path)
    if model is None:
        return issues   # the model's own error is reported where it is named
    if case.spec.metric in registry and not registry[case.spec.metric].needs_simulation(
            case.conditions):
        issues.append(doc.issue(("metric",), "a robust case varies a simulation: its metric "
                                             "must need one (e.g. pointing_index)"))
    if not case.spec.verifies:   # links that do not resolve are reported where they fail
        issues.append(doc.issue(("verifies",), "a robust case judges a criterion: link it "
                                               "(verifies: [REQ-ID])"))
    if case.spec.role != "informative":
        issues.append(doc.issue(("role",) if "role" in (doc.data or {}) else ("id",),
                                "a robust case runs only under 'run --robust', so its verdict "
                                "is reported, not rolled up into the requirement's status: "
                                "give role: informative", "warning"))
    if isinstance(case.spec.scenario.elevation_deg, list):
        issues.append(doc.issue(("scenario", "elevation_deg"), "a robust case varies the "
                                "elevation through uncertainty.conditions.elevation_deg "
                                "{min, max}, not a sweep: give one value or none"))
    el = block.conditions.elevation_deg
    if el is not None and not (0.0 <= el.min and el.max <= 90.0):
        issues.append(doc.issue((*at, "conditions", "elevation_deg"),
                                f"elevation range [{el.min:g}, {el.max:g}] deg is outside "
                                "[0, 90] deg"))
    unc = model.spec.uncertainty
    uncertain = list(unc.parameters) if unc is not None else []
    if not uncertain:
        issues.append(doc.issue((*at, "parameters"), f"model {model.spec.name!r} has no "
                                "uncertain parameters: add an 'uncertainty:' section to the "
                                "model (see docs: How robust is the verdict)"))
        return issues
    chosen, empty = select_parameters(uncertain, block.parameters)
    known = ", ".join(p.path for p in uncertain)
    for i, entry in empty:
        how = "no uncertain path starts with" if entry.endswith(".") else "not uncertain:"
        issues.append(doc.issue((*at, "parameters", i),
                                f"{how} {entry!r} in model {model.spec.name!r} (its "
                                f"uncertain paths: {known}; a prefix ends in '.')"))
    if empty:
        return issues
    n_groups = len(dict.fromkeys(groups_of([p.path for p in chosen], block)))
    runs = planned_runs(block, n_groups)
    if runs["total"] > block.max_runs:
        issues.append(doc.issue((*at, "max_runs"), (
            f"the plan needs up to {runs['total']} runs (design {runs['compliance']} = "
            f"{block.design.points} points x {block.seeds_per_point} seeds, sensitivity "
            f"{runs['sensitivity']} = {block.sensitivity.base_samples} x ({n_groups} "
            f"assumptions + 2), worst case {runs['worst_case']}), above max_runs "
            f"{block.max_runs}: raise max_runs or shrink the plan")))
    probs = [link.criterion.probability for link in case.links
             if getattr(link.criterion, "probability", None) is not None]
    confs = [link.criterion.confidence for link in case.links
             if getattr(link.criterion, "confidence", None) is not None]
    if probs and confs:
        need = int(zero_failure_runs(max(probs), max(confs)))
        if runs["compliance"] < need:
            issues.append(doc.issue((*at, "design", "points"), (
                f"the design has {runs['compliance']} units (points x seeds_per_point), "
                f"fewer than the {need} a pass needs at P_C {max(probs):g} / confidence "
                f"{max(confs):g} with none failing: the case could never pass"), "warning"))
    return issues


__all__ = ["EARLY_LOOK_RUNS", "assumption_of", "condition_names", "groups_of", "planned_runs",
           "robust_issues", "select_parameters"]
