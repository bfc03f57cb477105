"""Schema of a trade study (``trades/<name>.yaml``): which design points to evaluate, how.

A trade takes a base (a verification case, or a scenario written as in a case), varies
*factors* (model fields by dotted path, scenario settings such as ``scenario.controller``,
or several fields set from one value) and judges every point against the base's
requirement criteria with a confidence-bounded Monte Carlo verdict. Every point runs the
same seeds (common random numbers), so differences between points are the design's.

Cross-file rules (the case exists, a factor path names a model field, each factor value
gives a valid model, the number of points) are checked by :mod:`fgs_verify.trade.plan`.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Field, ValidationInfo, field_validator, model_validator

from ..spec.base import FiniteFloat, StrictModel
from ..verify.schema import ID_PATTERN, Scenario, Statistic, Window

#: Most design points a trade may have (grid product or sample count): beyond it a trade
#: would run for days on one machine; split it, or use a Latin-hypercube/Sobol design.
MAX_POINTS = 10_000
#: Most runs per point.
MAX_RUNS = 10_000
#: Trade names: lower-case words joined by '-' (also the file name and the output folder).
NAME_PATTERN = r"^[a-z][a-z0-9]*(-[a-z0-9]+)*$"
#: Factor names: identifiers (CSV columns, axis labels, expressions of linked factors).
FACTOR_NAME_PATTERN = r"^[A-Za-z_][A-Za-z0-9_]*$"
#: Scenario settings a factor may vary (``scenario.<name>``); the rest belong to the base.
SCENARIO_FACTORS = ("controller", "sensors", "elevation_deg", "duration_s", "disturbance")


class Range(StrictModel):
    """``count`` values from ``min`` to ``max`` (both included), evenly spaced on a linear or
    logarithmic axis (``log`` needs ``0 < min``)."""

    min: FiniteFloat = Field(description="First value, in the field's own unit")
    max: FiniteFloat = Field(description="Last value, in the field's own unit (>= min)")
    count: Annotated[int, Field(ge=0, le=MAX_POINTS)] = Field(
        description="Number of values (1: min only, then min must equal max)")
    spacing: Literal["linear", "log"] = Field("linear", description="linear: equal steps; "
                                              "log: equal ratios (for quantities spanning "
                                              "decades, e.g. gyro ARW)")

    @model_validator(mode="after")
    def _check(self) -> Range:
        if self.count == 0:
            raise ValueError("empty range: count is 0; give count >= 1")
        if self.min > self.max:
            raise ValueError(f"empty range: min {self.min:g} > max {self.max:g}")
        if self.count == 1 and self.min != self.max:
            raise ValueError("count 1 needs min == max (or give count >= 2)")
        if self.count > 1 and self.min == self.max:
            raise ValueError(f"empty range: min == max = {self.min:g} with count "
                             f"{self.count}; use count: 1 or values: [{self.min:g}]")
        if self.spacing == "log" and self.min <= 0.0:
            raise ValueError(f"a log range must stay above 0, got min {self.min:g} "
                             "(through 0 or negative); use spacing: linear or min > 0")
        return self

    def values(self) -> list[float]:
        """The grid values, ``min`` and ``max`` exactly at the ends."""
        if self.count == 1:
            return [float(self.min)]
        n = self.count - 1
        if self.spacing == "log":
            lo, hi = math.log(self.min), math.log(self.max)
            out = [math.exp(lo + (hi - lo) * i / n) for i in range(self.count)]
        else:
            out = [self.min + (self.max - self.min) * i / n for i in range(self.count)]
        out[0], out[-1] = float(self.min), float(self.max)
        return out


class Distribution(StrictModel):
    """A factor's distribution for Latin-hypercube / Sobol sampling: ``uniform`` on
    [min, max], or ``log-uniform`` (uniform in log; needs 0 < min)."""

    kind: Literal["uniform", "log-uniform"] = Field(description="uniform or log-uniform")
    min: FiniteFloat = Field(description="Lower bound, in the field's own unit")
    max: FiniteFloat = Field(description="Upper bound, in the field's own unit (> min)")

    @model_validator(mode="after")
    def _check(self) -> Distribution:
        if self.min >= self.max:
            raise ValueError(f"empty distribution: min {self.min:g} >= max {self.max:g}")
        if self.kind == "log-uniform" and self.min <= 0.0:
            raise ValueError(f"a log-uniform distribution must stay above 0, got min "
                             f"{self.min:g} (through 0 or negative)")
        return self


class Factor(StrictModel):
    """One design variable.

    Either ``path`` (one model field, dotted as for ``--set``, e.g.
    ``sensors.gyro.arw_deg_per_sqrt_h``, or a scenario setting ``scenario.controller``) or
    ``set`` (a linked factor: several paths set from the factor's value ``x`` by an
    expression, e.g. ``{sensors.fsc.mean_rate_hz: x, sensors.fsc.exposure_s: 0.6 / x}``).
    Its values: ``values`` (a list), ``range`` (grid) or ``distribution`` (sampling).
    """

    name: Annotated[str, Field(pattern=FACTOR_NAME_PATTERN)] | None = Field(
        None, description="Short name (CSV column, axis label); default: the path's last "
                          "part; required with 'set'")
    path: Annotated[str, Field(min_length=1)] | None = Field(
        None, description="Dotted model field path (as for --set) or scenario.<setting>")
    set: dict[str, str | float | int | bool] | None = Field(
        None, description="Linked factor: path -> expression of the factor value x "
                          "(+ - * / **, min, max, sqrt, log, log10, exp, abs), or a "
                          "constant (a number, or a word such as multiply)")
    values: Annotated[list[Any], Field(min_length=1, max_length=MAX_POINTS)] | None = Field(
        None, description="Explicit values (numbers in the field's unit, or e.g. controller "
                          "names)")
    range: Range | None = Field(None, description="Evenly spaced grid values")
    distribution: Distribution | None = Field(None, description="For design lhs / sobol")
    unit: str = Field("", description="Unit of the factor value as shown in tables and "
                                      "figures (e.g. deg/sqrt(h), s, Hz)")
    label: str = Field("", description="Axis label (default: the name)")
    cost: str | float | None = Field(
        None, description="Relative cost of a point from this factor: an expression of x "
                          "(e.g. '1 / x' for a gyro whose price grows as its ARW falls); the "
                          "cheapest feasible point sums the factors' costs")

    @field_validator("cost")
    @classmethod
    def _cost_is_a_number_at_every_value(cls, cost, info: ValidationInfo):
        """A cost must give a finite number at the factor's values (checked at load, so a
        hang, an overflow or a word fails here, located, not minutes into a run)."""
        if cost is None:
            return cost
        from .expressions import evaluate_number

        data = info.data
        probe = Factor.model_construct(values=data.get("values"), range=data.get("range"),
                                       distribution=data.get("distribution"))
        if probe.values is None and probe.range is None and probe.distribution is None:
            return cost          # the values are invalid themselves: reported already
        for v in probe.check_values():
            evaluate_number(cost, v)
        return cost

    def check_values(self) -> list[Any]:
        """The values worth checking against the model and the expressions: the grid
        values, or the distribution's bounds and middle (a sample lies between them)."""
        if self.distribution is not None:
            d = self.distribution
            mid = (math.sqrt(d.min * d.max) if d.kind == "log-uniform"
                   else 0.5 * (d.min + d.max))
            return [d.min, mid, d.max]
        return self.grid_values()

    @model_validator(mode="after")
    def _check(self) -> Factor:
        if (self.path is None) == (self.set is None):
            raise ValueError("give exactly one of 'path' (one field) or 'set' (a linked "
                             "factor: several fields from one value)")
        if self.set is not None and (self.name is None or not self.set):
            raise ValueError("a linked factor ('set') needs a 'name' and at least one path")
        given = [k for k in ("values", "range", "distribution") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of 'values', 'range' or 'distribution', got "
                             f"{', '.join(given) or 'none'}")
        return self

    @property
    def key(self) -> str:
        """The factor's name (given, or the path's last part)."""
        return self.name or str(self.path).rsplit(".", 1)[-1]

    @property
    def spacing(self) -> str:
        """``log`` for log ranges / log-uniform distributions, else ``linear``."""
        if self.range is not None:
            return self.range.spacing
        if self.distribution is not None:
            return "log" if self.distribution.kind == "log-uniform" else "linear"
        return "linear"

    def grid_values(self) -> list[Any]:
        """The values of a grid design (``values`` or ``range``)."""
        return list(self.values) if self.values is not None else self.range.values()


class TradeBase(StrictModel):
    """What every point starts from: a verification case (its scenario, window, metric,
    statistic and links), or a scenario written as in a case with its metric."""

    case: Annotated[str, Field(pattern=ID_PATTERN)] | None = Field(
        None, description="A verification case id (verification/<ID>.yaml)")
    scenario: Scenario | None = Field(None, description="A scenario as in a case (instead "
                                                        "of 'case')")
    window: Window = Field(Window(), description="With 'scenario': the evaluation window")
    metric: str | None = Field(None, description="With 'scenario': the metric "
                                                 "(fgs-verify list metrics)")
    conditions: dict[str, Any] = Field(default_factory=dict,
                                       description="With 'scenario': metric conditions")
    statistic: Statistic = Field("p95", description="With 'scenario': the statistic over "
                                                    "runs reported per point")

    @model_validator(mode="after")
    def _check(self) -> TradeBase:
        if (self.case is None) == (self.scenario is None):
            raise ValueError("give exactly one of 'case' (a verification case id) or "
                             "'scenario' (with 'metric')")
        if self.scenario is not None and not self.metric:
            raise ValueError("a base 'scenario' needs a 'metric' (e.g. los_residual_std)")
        return self


class TradeMonteCarlo(StrictModel):
    """Runs per point: a number, or ``auto`` (the zero-failure count of the confidence
    rule, ln(1 - confidence) / ln(probability): 45 at 95 %/90 %); the seeds ``seed`` ..
    ``seed + runs - 1`` are the same at every point."""

    runs: Annotated[int, Field(ge=1, le=MAX_RUNS)] | Literal["auto"] = Field(
        "auto", description="Runs per point, or auto")
    seed: Annotated[int, Field(ge=0)] | None = Field(
        None, description="First seed (default: the base case's)")


class TradeSpec(StrictModel):
    """A trade study (``trades/<name>.yaml``, file name = name)."""

    schema_version: Literal[1] = Field(1, description="Trade file format version")
    name: Annotated[str, Field(pattern=NAME_PATTERN)] = Field(
        description="Trade name: lower-case words joined by '-'; the file name and the "
                    "output folder reports/trades/<name>/")
    title: Annotated[str, Field(min_length=1)] = Field(description="Title in the report")
    description: str = Field("", description="What the trade answers")
    base: TradeBase = Field(description="The case or scenario every point starts from")
    criteria: list[Annotated[str, Field(min_length=1)]] = Field(
        default_factory=list, description="Criteria to judge: REQ-ID or REQ-ID#criterion "
                                          "(default: the base case's links)")
    factors: Annotated[list[Factor], Field(min_length=1, max_length=8)] = Field(
        description="The design variables (1 to 8)")
    design: Literal["grid", "lhs", "sobol"] = Field(
        "grid", description="grid: every combination of the factors' values; lhs / sobol: "
                            "'samples' points of a Latin hypercube / scrambled Sobol sequence "
                            "over the factors' distributions")
    samples: Annotated[int, Field(ge=2, le=MAX_POINTS)] | None = Field(
        None, description="Points of an lhs / sobol design")
    sampling_seed: Annotated[int, Field(ge=0)] = Field(
        0, description="Seed of the lhs / sobol sample (not of the simulations)")
    monte_carlo: TradeMonteCarlo = Field(TradeMonteCarlo(),
                                         description="Runs per point and their seeds")
    probability: Annotated[float, Field(gt=0.0, lt=1.0)] | None = Field(
        None, description="P_C: fraction of runs that must meet the bound (default: the "
                          "criterion's, else 0.95)")
    confidence: Annotated[float, Field(gt=0.0, lt=1.0)] | None = Field(
        None, description="Confidence of the Clopper-Pearson verdict (default: the "
                          "criterion's, else 0.90)")

    @model_validator(mode="after")
    def _check(self) -> TradeSpec:
        keys = [f.key for f in self.factors]
        dup = sorted({k for k in keys if keys.count(k) > 1})
        if dup:
            raise ValueError(f"factor names must be unique, repeated: {', '.join(dup)} (give "
                             "'name')")
        if self.design == "grid":
            bad = [f.key for f in self.factors if f.distribution is not None]
            if bad:
                raise ValueError(f"design grid takes 'values' or 'range'; factor(s) "
                                 f"{', '.join(bad)} give a 'distribution' (use design: lhs "
                                 "or sobol)")
            if self.samples is not None:
                raise ValueError("'samples' is for design lhs / sobol; a grid's size is the "
                                 "product of the factors' value counts")
        else:
            bad = [f.key for f in self.factors if f.range is not None]
            if bad:
                raise ValueError(f"design {self.design} samples 'distribution' or 'values'; "
                                 f"factor(s) {', '.join(bad)} give a 'range' (a grid)")
            if self.samples is None:
                raise ValueError(f"design {self.design} needs 'samples' (number of points)")
        return self


__all__ = ["MAX_POINTS", "SCENARIO_FACTORS", "Distribution", "Factor", "Range",
           "TradeBase", "TradeMonteCarlo", "TradeSpec"]
