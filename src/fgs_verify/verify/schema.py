"""Schemas of the verification inputs: requirements, science objectives, verification cases.

Files (one document each)::

    requirements/<ID>.yaml                 RequirementSpec (file name = id)
    requirements/_science_objectives.yaml  ObjectivesFile (the parents requirements flow from)
    verification/<ID>.yaml                 CaseSpec (file name = id)

All classes are frozen pydantic models that reject unknown keys (``StrictModel``). Cross-file
rules (links, cycles, metric names, units) are checked by :mod:`fgs_verify.verify.project`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Discriminator, Field, Tag, WithJsonSchema, field_validator, model_validator

from ..spec.base import NonNegativeFloat, StrictModel, ranged
from ..spec.limits import MAX_DURATION_S
from .robust_schema import RobustUncertainty

#: Requirement, objective and case ids: upper-case words joined by '-' (GB-FGS-010, VC-OTA-020-01).
ID_PATTERN = r"^[A-Z][A-Z0-9]*(-[A-Z0-9]+)+$"
#: Criterion ids inside one requirement: lower-case words (``psf-300-350``, ``rms``).
CRITERION_ID_PATTERN = r"^[a-z][a-z0-9]*([-_][a-z0-9]+)*$"

Id = Annotated[str, Field(pattern=ID_PATTERN)]
CriterionId = Annotated[str, Field(pattern=CRITERION_ID_PATTERN)]
Text = Annotated[str, Field(min_length=1)]
#: JSON Schema of a quantity: the loader also takes a bare number (dimensionless).
_QUANTITY = [{"type": "string", "minLength": 1}, {"type": "number"}]
_QUANTITY_TEXT = "a number with a unit, e.g. '0.03 arcsec' or '30 mas'; a bare number is " \
                 "dimensionless"
_QUANTITY_JSON = WithJsonSchema({"anyOf": _QUANTITY, "description": _QUANTITY_TEXT})
_OPTIONAL_QUANTITY_JSON = WithJsonSchema({"anyOf": [*_QUANTITY, {"type": "null"}],
                                          "description": _QUANTITY_TEXT})

Operator = Literal["<", "<=", ">", ">="]
Method = Literal["analysis", "test", "inspection", "demonstration"]
RequirementStatus = Literal["draft", "proposed", "approved", "deprecated"]
Statistic = Literal["value", "mean", "median", "p95", "max", "min"]
ControllerName = Literal["p", "pid", "lqr"]
SensorMode = Literal["ideal", "fsc", "fsc+gyro"]


def _quantity_text(value: Any) -> str:
    """A threshold is ``"0.03 arcsec"`` or a bare number (dimensionless), kept as text."""
    if isinstance(value, bool):
        raise ValueError("a threshold is a number with a unit, e.g. '0.03 arcsec' or 0.85")
    if isinstance(value, (int, float)):
        return repr(float(value))
    if isinstance(value, str) and value.strip():
        return value.strip()
    raise ValueError("a threshold is a number with a unit, e.g. '0.03 arcsec' or 0.85")


PointingIndex = Literal["APE", "MPE", "RPE", "PDE", "AKE", "MKE", "RKE", "KDE"]
PointingAxis = Literal["x", "y", "radial", "both-max"]
Interpretation = Literal["temporal", "ensemble", "mixed"]
Fraction = Annotated[float, Field(gt=0.0, lt=1.0, allow_inf_nan=False)]
#: Indices without a window (instantaneous errors).
INSTANTANEOUS = ("APE", "AKE")
#: The metric of pointing index criteria.
POINTING_METRIC = "pointing_index"


class Criterion(StrictModel):
    """One machine-checkable acceptance criterion: ``metric operator threshold``.

    ``threshold`` is parsed with its unit (``"0.03 arcsec"`` == ``"30 mas"``) and must
    convert to the metric's unit; ``conditions`` are metric parameters (e.g. ``band_nm``)
    validated against the metric's condition schema.

    **Pointing criteria** (ECSS-E-ST-60-10C): with ``metric: pointing_index``, ``index``
    names the error index (APE, MPE, RPE, PDE on the LOS residual; AKE, MKE, RKE, KDE on the
    estimation error), ``window_s`` its window Δt, ``placement`` (``disjoint`` windows, or
    ``sliding`` by ``step_s``), ``separation_s`` (PDE/KDE: start-to-start distance of the two
    windows, default Δt) and ``axis`` (x, y, radial = √(σx² + σy²), both-max).

    **Statistical criteria** (any Monte Carlo metric): ``probability`` (P_C, the fraction of
    the population that must meet the bound), ``confidence`` (of the Monte Carlo estimate)
    and ``interpretation`` (temporal | ensemble | mixed, how windows and runs form the
    population). The verdict is then the one-sided Clopper–Pearson rule: pass when the lower
    bound of the fraction meeting the bound is >= P_C, fail when the upper bound is < P_C.
    """

    id: CriterionId
    description: str = ""
    metric: Text
    operator: Operator
    threshold: Annotated[str, Field(min_length=1), _QUANTITY_JSON]
    conditions: dict[str, Any] = Field(default_factory=dict)
    index: PointingIndex | None = Field(None, description="ECSS pointing error index "
                                        "(metric pointing_index)")
    window_s: ranged(0.0, MAX_DURATION_S, "s", "window length Δt of the index",
                     lo_open=True) | None = None
    placement: Literal["disjoint", "sliding"] = Field(
        "disjoint", description="windows side by side (disjoint) or sliding by step_s")
    step_s: ranged(0.0, MAX_DURATION_S, "s", "step between sliding windows (default: one "
                   "sample)", lo_open=True) | None = None
    separation_s: ranged(0.0, MAX_DURATION_S, "s", "PDE/KDE: start-to-start distance of the "
                         "two windows (default: window_s)", lo_open=True) | None = None
    axis: PointingAxis | None = Field(None, description="x, y, radial (sqrt(x^2 + y^2)) or "
                                      "both-max (the larger axis); default both-max")
    interpretation: Interpretation | None = Field(
        None, description="ECSS statistical interpretation: temporal (each run meets the "
        "bound for >= P_C of its windows), ensemble (at every window position >= P_C of the "
        "runs meet it), mixed (>= P_C of all (run, window) pairs)")
    probability: Fraction | None = Field(None, description="P_C: the fraction of the "
                                         "population that must meet the bound (0..1)")
    confidence: Fraction | None = Field(None, description="confidence of the Monte Carlo "
                                        "estimate (0..1), one-sided Clopper-Pearson")

    @field_validator("threshold", mode="before")
    @classmethod
    def _threshold(cls, v: Any) -> str:
        return _quantity_text(v)

    @model_validator(mode="after")
    def _consistent(self):
        if (self.probability is None) != (self.confidence is None):
            raise ValueError("probability and confidence go together (e.g. probability: "
                             "0.95, confidence: 0.90)")
        if self.probability is not None and self.interpretation is None:
            raise ValueError("a probability needs its interpretation: temporal, ensemble or "
                             "mixed (ECSS-E-ST-60-10C)")
        if self.interpretation is not None and self.probability is None:
            raise ValueError("interpretation needs probability and confidence")
        if self.index is None:
            for name in ("window_s", "step_s", "separation_s", "axis"):
                if getattr(self, name) is not None:
                    raise ValueError(f"{name} belongs to a pointing index criterion "
                                     "(metric: pointing_index with an index)")
            return self
        if self.index not in INSTANTANEOUS and self.window_s is None:
            raise ValueError(f"index {self.index} needs window_s (the window length, s)")
        if self.index in INSTANTANEOUS and self.window_s is not None:
            raise ValueError(f"index {self.index} is instantaneous: no window_s")
        if self.separation_s is not None and self.index not in ("PDE", "KDE"):
            raise ValueError("separation_s applies to PDE and KDE only")
        if self.step_s is not None and self.placement != "sliding":
            raise ValueError("step_s applies to placement: sliding")
        if self.placement == "sliding" and self.step_s is None:
            raise ValueError("placement: sliding needs step_s (the step between windows, s; "
                             "a one-sample step would keep ~1e5 windows per run)")
        return self

    @property
    def is_statistical(self) -> bool:
        """True when the verdict is the confidence-bounded fraction (probability given)."""
        return self.probability is not None


class RequirementSpec(StrictModel):
    """A requirement (``requirements/<id>.yaml``).

    ``criteria`` may be empty (or absent) only while ``status`` is ``draft`` (e.g. a
    requirement imported from ReqIF that has no machine-readable criteria yet): it validates
    with a warning and its verification status is ``not_verified``. ``attributes`` keeps the
    attributes of an imported requirement that have no field here (name -> value), verbatim.
    """

    id: Id = Field(description="Requirement id, upper-case words joined by '-' "
                               "(e.g. GB-FGS-010); also the file name")
    title: Text = Field(description="Short title")
    statement: Text = Field(description='The requirement text as approved ("shall ...")')
    rationale: str = Field("", description="Why the requirement exists, where its number "
                                           "comes from")
    source: str = Field("", description="Document, table or analysis the statement is "
                                        "taken from")
    parents: list[Id] = Field(default_factory=list, description="Ids of the science "
                              "objectives or requirements this one flows down from")
    method: Method = Field(description="Verification method")
    status: RequirementStatus = Field("draft", description="Approval status; only a draft "
                                      "may have no criteria")
    tags: list[Annotated[str, Field(min_length=1)]] = Field(default_factory=list)
    criteria: list[Criterion] = Field(default_factory=list, validate_default=True,
                                      description="Machine-checkable acceptance criteria "
                                                  "(at least one unless status is draft)")
    notes: str = ""
    attributes: dict[str, Any] = Field(default_factory=dict, description="Other attributes "
                                       "of an imported requirement (e.g. from ReqIF), kept "
                                       "verbatim: attribute name -> value")

    @field_validator("criteria")
    @classmethod
    def _criteria_unless_draft(cls, v: list, info) -> list:
        status = info.data.get("status", "draft")
        if not v and status != "draft":
            raise ValueError(f"a requirement with status {status!r} needs at least one "
                             "criterion (only a draft may have none)")
        return v


class Objective(StrictModel):
    """A science objective (or mission requirement) that requirements flow down from."""

    id: Id
    title: Text
    statement: str = ""
    parents: list[Id] = Field(default_factory=list)


class ObjectivesFile(StrictModel):
    """``requirements/_science_objectives.yaml``."""

    objectives: Annotated[list[Objective], Field(min_length=1)]


class MonteCarlo(StrictModel):
    """``runs`` seeds ``seed, seed+1, ..., seed+runs-1`` (each an independent realisation)."""

    runs: ranged(1, 10_000, "runs", "Monte Carlo runs", integer=True) | Literal["auto"] = Field(
        1, description="Monte Carlo runs (1..10000), or 'auto': the count the confidence "
        "rule of the linked statistical criteria needs (zero failures: 45 for 95 %/90 %)")
    seed: ranged(0, 10**15, "", "first seed (non-negative integer)", integer=True) = 0

    def seeds_for(self, runs: int) -> list[int]:
        """The seeds of ``runs`` runs, in order: ``seed, seed+1, ...``."""
        return [self.seed + k for k in range(runs)]

    @property
    def seeds(self) -> list[int]:
        """The seeds of the runs, in order (``runs: auto`` is resolved by the project
        loader, see :attr:`~fgs_verify.verify.project.LoadedCase.seeds`)."""
        if self.runs == "auto":
            raise ValueError("monte_carlo.runs is 'auto': ask the loaded case for its seeds")
        return self.seeds_for(self.runs)


class Scenario(StrictModel):
    """What to simulate. Optics-only cases need just ``model``.

    ``duration_s`` is the whole simulated time, s; ``elevation_deg`` one value or a sweep
    (list, deg; every elevation runs every seed); ``disturbance`` is ``synthetic`` or a
    telemetry file path (replayed; a relative path starts from the case file's folder).
    """

    model: Text
    controller: ControllerName | None = None
    sensors: SensorMode | None = None
    disturbance: Text = "synthetic"
    duration_s: ranged(0.0, MAX_DURATION_S, "s", "simulated time (the simulator's limit)",
                       lo_open=True) | None = None
    elevation_deg: (ranged(0.0, 90.0, "deg", "telescope elevation")
                    | Annotated[list[ranged(0.0, 90.0, "deg", "telescope elevation")],
                                Field(min_length=1, max_length=1000)]
                    | None) = None
    monte_carlo: MonteCarlo = MonteCarlo()

    @property
    def elevations_deg(self) -> list[float | None]:
        """The elevation sweep as a list (``[None]``: the model's default elevation)."""
        if self.elevation_deg is None:
            return [None]
        if isinstance(self.elevation_deg, list):
            return [float(e) for e in self.elevation_deg]
        return [float(self.elevation_deg)]


class Window(StrictModel):
    """The evaluation window: the first ``settle_s`` seconds (transient) are excluded."""

    settle_s: NonNegativeFloat = 0.0


def _uncertainty_kind(v: Any) -> str:
    return "robust[mapping]" if isinstance(v, (dict, RobustUncertainty)) else "quantity[text]"


#: ``uncertainty:`` is a quantity (the margin band of a deterministic verdict) or a mapping
#: (a robust case, :mod:`.robust_schema`). The tags carry '[' so that located errors leave
#: them out of the field path (``spec.validation``).
_Uncertainty = Annotated[
    Annotated[str, Tag("quantity[text]"), _QUANTITY_JSON]
    | Annotated[RobustUncertainty, Tag("robust[mapping]")],
    Discriminator(_uncertainty_kind)] | None


class CaseSpec(StrictModel):
    """A verification case (``verification/<id>.yaml``).

    ``verifies`` lists links ``REQ-ID`` (requirement with one criterion) or
    ``REQ-ID#criterion``; every linked criterion must use ``metric``. The value is the
    ``statistic`` over all runs (seeds x elevations). ``uncertainty`` (same unit family as
    the threshold) makes a verdict ``inconclusive`` when |margin| is within it; given as a
    mapping it makes the case robust (:mod:`.robust_schema`, run by ``run --robust``). ``role``:
    ``verdict`` cases decide the requirement's status; ``informative`` cases (another reading
    of an ambiguous requirement, a trade study) are run and reported but not rolled up.
    """

    id: Id
    title: Text
    description: str = ""
    verifies: list[Annotated[str, Field(min_length=1)]] = Field(default_factory=list)
    scenario: Scenario
    metric: Text
    conditions: dict[str, Any] = Field(default_factory=dict)
    statistic: Statistic = "value"
    window: Window = Window()
    uncertainty: _Uncertainty = None
    role: Literal["verdict", "informative"] = "verdict"
    assumptions: list[Annotated[str, Field(min_length=1)]] = Field(default_factory=list)
    tags: list[Annotated[str, Field(min_length=1)]] = Field(default_factory=list)

    @field_validator("uncertainty", mode="before")
    @classmethod
    def _uncertainty(cls, v: Any) -> Any:
        return v if v is None or isinstance(v, dict) else _quantity_text(v)

    @property
    def robust(self) -> RobustUncertainty | None:
        """The robust block (``uncertainty:`` given as a mapping), else None."""
        return self.uncertainty if isinstance(self.uncertainty, RobustUncertainty) else None

    @property
    def margin_uncertainty(self) -> str | None:
        """The model uncertainty band (``uncertainty:`` given as a quantity), else None."""
        return self.uncertainty if isinstance(self.uncertainty, str) else None


def split_link(link: str) -> tuple[str, str | None]:
    """``"GB-OTA-050#psf-300-350"`` -> ``("GB-OTA-050", "psf-300-350")``."""
    req, sep, crit = link.partition("#")
    return req.strip(), (crit.strip() if sep else None)
