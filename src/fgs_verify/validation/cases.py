"""Validation cases: ``validation/<ID>.yaml`` with ``method: validation``.

A case compares a model with a measured record (``data``: a telemetry file, relative to the
case file) or with a published figure (``reference``), under a stated configuration, and
judges each metric against its tolerance (:mod:`.compare`). ``role: verdict`` cases decide
whether the model counts as validated in the credibility table; ``informative`` ones (another
reading of an ambiguous figure) are reported beside them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from pydantic import Field, model_validator

from ..errors import BuildError
from ..spec.base import StrictModel, ranged
from ..units import parse_quantity


class Reference(StrictModel):
    """A published figure: ``value`` (a quantity, e.g. '0.055 arcsec'), its ``source``,
    the ``resolution`` its stated digits give (u_D = resolution / sqrt(12)) and the
    ``reading`` of what it measures (:data:`~fgs_verify.validation.compare.READINGS`)."""

    quantity: Literal["image_stability"]
    value: str
    resolution: str
    source: str = Field(min_length=1)
    reading: Literal["radial_rms", "per_axis_mean", "per_axis_max"]


class Configuration(StrictModel):
    controller: Literal["p", "pid", "lqr"] = "lqr"
    sensors: Literal["ideal", "fsc", "fsc+gyro"] = "fsc+gyro"
    fgs: Literal["on", "off"] = "on"
    duration_s: ranged(1.0, 86400.0, "s", "simulated time") = 310.0
    elevation_deg: ranged(0.0, 90.0, "deg", "telescope elevation") | None = None
    window_s: ranged(1.0, 3600.0, "s", "RPE window of a record comparison") = 60.0


class MonteCarloRuns(StrictModel):
    runs: ranged(2, 1000, "runs", "Monte Carlo runs", integer=True) = 6
    seed: ranged(0, 10**15, "", "first seed", integer=True) = 0


class ValidationCase(StrictModel):
    """One validation case (module docstring)."""

    id: str = Field(pattern=r"^[A-Z][A-Z0-9]*(-[A-Z0-9]+)+$")
    title: str = Field(min_length=1)
    description: str = ""
    method: Literal["validation"]
    model: str = Field(min_length=1)
    data: str | None = None
    reference: Reference | None = None
    configuration: Configuration = Configuration()
    monte_carlo: MonteCarloRuns = MonteCarloRuns()
    tolerance: dict[str, str] = Field(default_factory=dict, description="metric (or family: "
                                      "rms, rpe, band, peak, lag, image_stability) -> quantity")
    role: Literal["verdict", "informative"] = "verdict"
    assumptions: list[str] = Field(default_factory=list)

    @model_validator(mode="after")
    def _one_source(self) -> ValidationCase:
        if (self.data is None) == (self.reference is None):
            raise ValueError("give exactly one of data (a telemetry record) or reference (a "
                             "published figure)")
        return self


@dataclass(frozen=True)
class LoadedValidationCase:
    spec: ValidationCase
    path: Path


def load_validation_cases(root: str | Path) -> list[LoadedValidationCase]:
    """Every ``validation/*.yaml`` of the project at ``root`` (SpecError: located)."""
    from ..spec.validation import validate_document
    from ..spec.yaml_source import load_yaml

    folder = Path(root) / "validation"
    if not folder.is_dir():
        return []
    out = []
    for p in sorted(folder.glob("*.yaml")):
        out.append(LoadedValidationCase(validate_document(load_yaml(p), ValidationCase), p))
    return out


def _tolerances(spec: ValidationCase) -> dict[str, float]:
    out = {}
    for k, v in spec.tolerance.items():
        unit = "Hz" if k.startswith("peak") else "s" if k.startswith("lag") else "arcsec"
        out[k] = _value(v, unit)
    return out


def run_validation_case(case: LoadedValidationCase, project_dir: str | Path = ".", *,
                        cache=None) -> dict:
    """Run one case; its results.json entry (metrics as :meth:`MetricComparison.to_json`);
    ``cache``: the run cache of an FGS-on record's closed-loop simulations."""
    from ..campaign.fingerprint import file_digest
    from ..spec import load_model
    from .compare import overall_verdict, validate_record, validate_reference

    s = case.spec
    loaded = load_model(s.model, project_dir)
    tol = _tolerances(s)
    c = s.configuration
    entry = {"id": s.id, "title": s.title, "method": "validation", "role": s.role,
             "model": loaded.spec.name, "model_file": str(loaded.path),
             "file": str(case.path), "assumptions": list(s.assumptions)}
    if s.reference is not None:
        r = s.reference
        val = _arcsec(r.value)
        rows, config = validate_reference(
            loaded, value_arcsec=val, resolution_arcsec=_arcsec(r.resolution),
            reading=r.reading, tolerance_arcsec=tol.get("image_stability", 0.01),
            controller=c.controller, sensors=c.sensors, duration_s=c.duration_s,
            runs=s.monte_carlo.runs, seed=s.monte_carlo.seed, elevation_deg=c.elevation_deg)
        entry["reference"] = {"value_arcsec": val, "source": r.source, "reading": r.reading}
        entry["synthetic_data"] = False
    else:
        data = (case.path.parent / s.data).resolve()
        # the record's metadata says fgs / controller / sensors unless the case states them
        stated = c.model_fields_set
        if "sensors" in stated and c.sensors == "ideal":
            raise BuildError(f"{case.path}: configuration.sensors: a record comparison closes "
                             "the loop through the FSCs: use fsc or fsc+gyro")
        rows, config = validate_record(
            loaded, data, runs=s.monte_carlo.runs, seed=s.monte_carlo.seed,
            window_s=c.window_s, tolerances=tol,
            fgs=c.fgs if "fgs" in stated else None,
            controller=c.controller if "controller" in stated else None,
            sensors=c.sensors if "sensors" in stated else None, cache=cache)
        entry["data"] = {"file": str(data), "sha256": file_digest(data)}
        entry["synthetic_data"] = bool(config.get("synthetic_data"))
    entry["configuration"] = config
    entry["metrics"] = [row.to_json() for row in rows]
    entry["verdict"] = overall_verdict(rows)
    return entry


def _value(text: str, unit: str) -> float:
    from ..units import parse_unit

    q = parse_quantity(text)
    if hasattr(q, "to_value") and not hasattr(q, "unit_string"):
        try:
            return float(q.to_value(parse_unit(unit)))
        except Exception as exc:
            raise BuildError(f"{text!r} does not convert to {unit}: {exc}") from None
    return float(q.to_value(unit))


def _arcsec(text: str) -> float:
    return _value(text, "arcsec")


__all__ = ["LoadedValidationCase", "ValidationCase", "load_validation_cases",
           "run_validation_case"]
