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

from pydantic import Field, field_validator

from ..spec.base import NonNegativeFloat, PositiveFloat, StrictModel

#: Requirement, objective and case ids: upper-case words joined by '-' (GB-FGS-010, VC-OTA-020-01).
ID_PATTERN = r"^[A-Z][A-Z0-9]*(-[A-Z0-9]+)+$"
#: Criterion ids inside one requirement: lower-case words (``psf-300-350``, ``rms``).
CRITERION_ID_PATTERN = r"^[a-z][a-z0-9]*([-_][a-z0-9]+)*$"

Id = Annotated[str, Field(pattern=ID_PATTERN)]
CriterionId = Annotated[str, Field(pattern=CRITERION_ID_PATTERN)]
Text = Annotated[str, Field(min_length=1)]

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


class Criterion(StrictModel):
    """One machine-checkable acceptance criterion: ``metric operator threshold``.

    ``threshold`` is parsed with astropy.units (``"0.03 arcsec"`` == ``"30 mas"``) and must
    convert to the metric's unit; ``conditions`` are metric parameters (e.g. ``band_nm``)
    validated against the metric's condition schema.
    """

    id: CriterionId
    description: str = ""
    metric: Text
    operator: Operator
    threshold: Annotated[str, Field(min_length=1)]
    conditions: dict[str, Any] = Field(default_factory=dict)

    @field_validator("threshold", mode="before")
    @classmethod
    def _threshold(cls, v: Any) -> str:
        return _quantity_text(v)


class RequirementSpec(StrictModel):
    """A requirement (``requirements/<id>.yaml``)."""

    id: Id
    title: Text
    statement: Text
    rationale: str = ""
    source: str = ""
    parents: list[Id] = Field(default_factory=list)
    method: Method
    status: RequirementStatus = "draft"
    tags: list[Annotated[str, Field(min_length=1)]] = Field(default_factory=list)
    criteria: Annotated[list[Criterion], Field(min_length=1)]
    notes: str = ""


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

    runs: Annotated[int, Field(ge=1, le=10000)] = 1
    seed: Annotated[int, Field(ge=0)] = 0

    @property
    def seeds(self) -> list[int]:
        """The seeds of the runs, in order."""
        return [self.seed + k for k in range(self.runs)]


class Scenario(StrictModel):
    """What to simulate. Optics-only cases need just ``model``.

    ``duration_s`` is the whole simulated time, s; ``elevation_deg`` one value or a sweep
    (list, deg; every elevation runs every seed); ``disturbance`` is ``synthetic`` or a
    telemetry file path (replayed, relative to the project folder).
    """

    model: Text
    controller: ControllerName | None = None
    sensors: SensorMode | None = None
    disturbance: Text = "synthetic"
    duration_s: PositiveFloat | None = None
    elevation_deg: (Annotated[float, Field(ge=0.0, le=90.0)]
                    | Annotated[list[Annotated[float, Field(ge=0.0, le=90.0)]],
                                Field(min_length=1)]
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


class CaseSpec(StrictModel):
    """A verification case (``verification/<id>.yaml``).

    ``verifies`` lists links ``REQ-ID`` (requirement with one criterion) or
    ``REQ-ID#criterion``; every linked criterion must use ``metric``. The value is the
    ``statistic`` over all runs (seeds x elevations). ``uncertainty`` (same unit family as
    the threshold) makes a verdict ``inconclusive`` when |margin| is within it. ``role``:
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
    uncertainty: str | None = None
    role: Literal["verdict", "informative"] = "verdict"
    assumptions: list[Annotated[str, Field(min_length=1)]] = Field(default_factory=list)
    tags: list[Annotated[str, Field(min_length=1)]] = Field(default_factory=list)

    @field_validator("uncertainty", mode="before")
    @classmethod
    def _uncertainty(cls, v: Any) -> str | None:
        return None if v is None else _quantity_text(v)


def split_link(link: str) -> tuple[str, str | None]:
    """``"GB-OTA-050#psf-300-350"`` -> ``("GB-OTA-050", "psf-300-350")``."""
    req, sep, crit = link.partition("#")
    return req.strip(), (crit.strip() if sep else None)
