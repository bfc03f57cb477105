"""Schema of a robust verification case's ``uncertainty:`` block (issue 22).

A case whose ``uncertainty:`` is a mapping is a *robust* case: instead of one model and many
seeds it runs a space-filling design of the model's uncertain parameters (the model's own
``uncertainty:`` section, :mod:`fgs_verify.spec.uncertainty`) x seeds, and is run only by
``fgs-verify run --robust``::

    uncertainty:
      parameters: [fsm., sensors.gyro., disturbance.]   # --set paths, prefixes ('.'), or all
      conditions:
        elevation_deg: {min: 20, max: 60}                # a scenario condition with a range
      design: {kind: sobol, points: 16}                  # compliance design (Sobol / LHS)
      seeds_per_point: 3                                 # fresh seeds at every point
      seed: 20000                                        # the first seed of the design
      sensitivity: {base_samples: 4}                     # Saltelli N (a power of 2), 0: none
      worst_case: {budget: 16}                           # evaluations of the search, 0: none
      max_runs: 200                                      # the budget; larger plans are errors
      early_stop: true                                   # a clear failure stops the design

(A quantity such as ``uncertainty: 2 mas`` keeps its old meaning: the model uncertainty
band of a deterministic verdict.) What the block's paths mean against the model, and the
budget, are checked by :func:`fgs_verify.verify.robust_check.robust_issues` at load.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from ..spec.base import StrictModel, ranged

#: The scenario conditions a robust design may vary (the field of the case's scenario).
CONDITIONS = ("elevation_deg",)


class Range(StrictModel):
    """A uniform range of a scenario condition, in the condition's unit."""

    min: ranged(-1e6, 1e6, "(the condition's unit)", "lower end")
    max: ranged(-1e6, 1e6, "(the condition's unit)", "upper end")

    @model_validator(mode="after")
    def _order(self) -> Range:
        if self.min > self.max:
            raise ValueError(f"empty range: min {self.min:g} > max {self.max:g}")
        return self


class Conditions(StrictModel):
    """Scenario conditions varied by the design (uniform over their range)."""

    elevation_deg: Range | None = None


class Design(StrictModel):
    """The compliance design: ``points`` parameter samples of kind ``sobol`` or ``lhs``."""

    kind: Literal["sobol", "lhs"] = "sobol"
    points: ranged(1, 4096, "points", "design points", integer=True) = 16


class Sensitivity(StrictModel):
    """Sobol indices from a Saltelli design of ``base_samples`` (a power of 2; 0: none)
    points x (2 g + 2) for g assumptions, one seed at every point (common random numbers)."""

    base_samples: ranged(0, 1024, "points", "Saltelli base samples", integer=True) = 4

    @model_validator(mode="after")
    def _power_of_two(self) -> Sensitivity:
        n = self.base_samples
        if n and (n < 2 or n & (n - 1)):
            raise ValueError(f"base_samples must be 0 or a power of 2 (>= 2), got {n}")
        return self


class WorstCaseSearch(StrictModel):
    """A bounded search for the smallest margin: ``budget`` runs (0: none), one seed at every
    point (common random numbers), started from the design's worst points."""

    budget: ranged(0, 4096, "runs", "worst-case search evaluations", integer=True) = 16
    population: ranged(2, 64, "points", "points per generation", integer=True) = 8

    @model_validator(mode="after")
    def _one_generation(self) -> WorstCaseSearch:
        if self.budget and self.budget < self.population:
            raise ValueError(f"a budget of {self.budget} runs is below one generation "
                             f"(population {self.population}); give 0 or >= "
                             f"{self.population}")
        return self


class RobustUncertainty(StrictModel):
    """The ``uncertainty:`` block of a robust case (see the module docstring)."""

    parameters: list[str] | Literal["all"] = Field(
        min_length=1, description="model uncertain parameters: a --set path, a path prefix "
                                  "ending in '.', or 'all'")
    conditions: Conditions = Conditions()
    design: Design = Design()
    seeds_per_point: ranged(1, 1000, "seeds", "seeds at every design point",
                            integer=True) = 1
    seed: ranged(0, 10**15, "", "first seed of the design (non-negative integer)",
                 integer=True) = 0
    sensitivity: Sensitivity = Sensitivity()
    worst_case: WorstCaseSearch = WorstCaseSearch()
    group_axes: bool = Field(True, description="one assumption for paths that differ only "
                                               "in the axis (.x/.y) or the camera index")
    max_runs: ranged(1, 100_000, "runs", "the run budget", integer=True)
    early_stop: bool = True

    @model_validator(mode="after")
    def _paths(self) -> RobustUncertainty:
        if isinstance(self.parameters, list):
            bad = [p for p in self.parameters if not p.strip() or p.strip() != p]
            if bad:
                raise ValueError(f"parameters: empty or padded entry {bad[0]!r}")
            dup = sorted({p for p in self.parameters if self.parameters.count(p) > 1})
            if dup:
                raise ValueError(f"parameters listed twice: {', '.join(dup)}")
        return self


__all__ = ["CONDITIONS", "Conditions", "Design", "Range", "RobustUncertainty", "Sensitivity",
           "WorstCaseSearch"]
