"""A robust case resolved against its model, and its design points run as verification cases.

:func:`plan_robust` turns a loaded robust case into a :class:`RobustPlan`: the selected
uncertain parameters (:class:`~.design.ParameterSpace`), the scenario conditions with their
ranges, the assumption (Sobol group) of every design dimension and the criterion judged.
:func:`run_points` runs design points through :func:`fgs_verify.verify.runner.run_cases`
(so through :func:`fgs_verify.campaign.engine.run_scenarios`: cache, serial / processes /
Dask): each point is one case over the base model with the point's values as ``--set``
model changes (:class:`~fgs_verify.sim.scenario.Scenario` ``overrides``, as trade points
carry their factors) and explicit, consecutive seeds. A value equal to the nominal one is
not a change, so a zero-width uncertainty runs the nominal scenario itself, bit for bit.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import SpecError
from ..spec.overrides import Override
from .design import ParameterSpace


class RobustRunError(Exception):
    """A design point gave no value (an invalid model at the point, a failed run): the
    robust verdict is ``error`` with this reason."""


@dataclass(frozen=True)
class RobustPlan:
    """``space``: the uncertain parameters (d,); ``conditions``: (name, low, high) of the
    varied scenario conditions (c,); ``groups``: the assumption of each of the d + c design
    dimensions; ``link``: the criterion judged (the most demanding one linked)."""

    project: Any
    case: Any
    registry: Any
    model: Any
    block: Any
    space: ParameterSpace
    conditions: tuple[tuple[str, float, float], ...]
    groups: tuple[str, ...]
    link: Any
    probability: float
    confidence: float
    unit: str

    @property
    def dimension(self) -> int:
        return self.space.dimension + len(self.conditions)

    @property
    def names(self) -> list[str]:
        """The design dimensions: parameter paths, then condition names."""
        return [*self.space.names, *(c[0] for c in self.conditions)]

    @property
    def assumptions(self) -> list[str]:
        """The distinct assumptions (Sobol groups), in order of first dimension."""
        return list(dict.fromkeys(self.groups))

    def values(self, u: np.ndarray) -> np.ndarray:
        """Values (n, d + c) in the fields' units at unit points ``u`` (n, d + c)."""
        u = np.atleast_2d(np.asarray(u, dtype=float))
        d = self.space.dimension
        out = np.empty_like(u)
        if d:
            out[:, :d] = self.space.values(u[:, :d])
        for j, (_, lo, hi) in enumerate(self.conditions):
            out[:, d + j] = lo + u[:, d + j] * (hi - lo)
        return out

    def overrides(self, row: np.ndarray) -> tuple[Override, ...]:
        """The model changes of one point's values ``row`` (d + c,): those that differ from
        the nominal value (a nominal value is not a change)."""
        d = self.space.dimension
        return tuple(ov for ov, nom in zip(self.space.overrides(row[:d]), self.space.nominal,
                                           strict=True) if float(ov.value) != float(nom))

    def point_conditions(self, row: np.ndarray) -> dict[str, float]:
        d = self.space.dimension
        return {name: float(row[d + j]) for j, (name, _, _) in enumerate(self.conditions)}

    def named(self, row: np.ndarray) -> dict[str, float]:
        """One point's values by design dimension name."""
        return {n: float(v) for n, v in zip(self.names, row, strict=True)}


def plan_robust(project, case, registry=None) -> RobustPlan:
    """The plan of a loaded robust case (the project loader has checked its block)."""
    from ..trade.evaluate import binding_link
    from ..trade.plan import DEFAULT_CONFIDENCE, DEFAULT_PROBABILITY
    from ..verify.robust_check import condition_names, groups_of, select_parameters

    if registry is None:
        from ..verify.builtin import default_registry
        registry = default_registry()
    block = case.spec.robust
    model = project.models[case.model_path]
    unc = model.spec.uncertainty
    chosen, _ = select_parameters(list(unc.parameters) if unc else [], block.parameters)
    space = ParameterSpace.of(model.spec, [p.path for p in chosen])
    conds = tuple((n, float(getattr(block.conditions, n).min),
                   float(getattr(block.conditions, n).max)) for n in condition_names(block))
    holder = type("_Holder", (), {"case": case})()
    link = binding_link(holder)
    crit = link.criterion
    probability = getattr(crit, "probability", None) or DEFAULT_PROBABILITY
    confidence = getattr(crit, "confidence", None) or DEFAULT_CONFIDENCE
    return RobustPlan(project, case, registry, model, block, space, conds,
                      tuple(groups_of(space.names, block)), link, float(probability),
                      float(confidence), registry[case.spec.metric].unit)


def _point_model(base, overrides: Sequence[Override]):
    from ..spec.loader import LoadedModel
    from ..spec.model import ModelSpec
    from ..spec.overrides import apply_overrides
    from ..spec.validation import validate_document

    if not overrides:
        return base
    doc = apply_overrides(base.document, overrides)
    return LoadedModel(spec=validate_document(doc, ModelSpec), document=doc)


def _points_project(plan: RobustPlan, rows: np.ndarray, first_seeds: Sequence[int], k: int,
                    tag: str):
    """(project, cases): one case per row, id ``<case>-<tag><index>``, ``k`` seeds from its
    first seed, over the base model with the row's changes."""
    from ..verify.schema import MonteCarlo

    models: dict[str, Any] = {}
    cases = []
    base = plan.case
    for i, (row, first) in enumerate(zip(rows, first_seeds, strict=True)):
        ovs = plan.overrides(row)
        key = str(base.model_path)
        if ovs:
            key += "#" + ";".join(f"{o.path_text}={o.value!r}" for o in ovs)
        if key not in models:
            try:
                models[key] = _point_model(plan.model, ovs)
            except SpecError as exc:   # e.g. a drawn value outside the field's range
                raise RobustRunError(f"design point {tag}{i:05d} is not a valid model: "
                                     f"{exc.issues[0].message}") from None
        scenario = base.spec.scenario.model_copy(update={
            "monte_carlo": MonteCarlo(runs=k, seed=int(first)),
            **plan.point_conditions(row)})
        spec = base.spec.model_copy(update={"scenario": scenario, "uncertainty": None,
                                            "id": f"{base.spec.id}-{tag}{i:05d}"})
        cases.append(dataclasses.replace(base, spec=spec, model_path=key, runs=k,
                                         model_changes=ovs))
    project = dataclasses.replace(plan.project, cases={c.spec.id: c for c in cases},
                                  models={**plan.project.models, **models})
    return project, cases


def run_points(plan: RobustPlan, u: np.ndarray, first_seeds: Sequence[int], k: int, *,
               tag: str, executor, cache, progress, tally: dict | None = None) -> list[tuple]:
    """The runs (``RunOutcome``, seed order) of each unit point ``u`` (m, d + c) with ``k``
    seeds from ``first_seeds[i]``; one verification run of all points together. ``tally``
    adds up ``runs``, ``simulated``, ``reused`` over calls."""
    from ..verify.runner import run_cases
    from ..verify.sim_runs import CampaignLog

    rows = plan.values(u)
    if not len(rows):
        return []
    project, cases = _points_project(plan, rows, first_seeds, k, tag)
    log = CampaignLog()
    outcomes, _ = run_cases(project, plan.registry, cases, executor=executor, cache=cache,
                            progress=progress, log=log, keep_evidence=False)
    if tally is not None:
        for name in ("runs", "simulated", "reused"):
            tally[name] = tally.get(name, 0) + getattr(log, name)
    return [o.runs for o in outcomes]


__all__ = ["RobustPlan", "RobustRunError", "plan_robust", "run_points"]
