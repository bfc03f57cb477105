"""Schema of the ``uncertainty:`` section of a model file: what is uncertain, and how much.

The nominal values stay where they are in the model; this section lists, beside them, the
fields whose value is uncertain (by their ``--set`` path) and a distribution for each::

    uncertainty:
      parameters:
        - path: fsm.natural_frequency_rad_s.x
          normal: {sd_relative: 0.10}          # mean = the nominal value
          source: "assumed +-10 % (1 sigma) on the loaded resonance"
        - path: sensors.gyro.arw_deg_per_sqrt_h
          log_normal: {sd_factor: 1.5}         # median = the nominal value
          source: "datasheet ARW is a typical value"
        - path: disturbance.lines.0.frequency_hz
          uniform: {min: 0.35, max: 0.45}
          source: "pendulation 0.41 Hz in the 2023 flight; other payload masses"
        - path: sensors.fsc.cameras.0.latency_s
          identified: {interval: [0.071, 0.079], level: 0.95, source: "flight.csv"}
          source: "fgs-verify identify"

The paths and nominal values are checked against the model by
:func:`fgs_verify.spec.uncertainty_check.check_uncertainty` (called by the model loader,
located at each entry). A distribution of zero width (``sd: 0``, ``sd_relative: 0``,
``sd_factor: 1``, ``min == max`` around the nominal value) always gives the nominal value,
so a robust verification over it reproduces the nominal one bit for bit. Nothing here
changes a nominal run: the section is not part of a nominal simulation's content
(``campaign.fingerprint.MODEL_INFORMATIVE``).

Each distribution maps a unit-interval coordinate ``u`` in (0, 1) to a value
(:meth:`UncertainParameter.value_at`): the inverse CDF, so a space-filling design of the unit
cube (Sobol, Latin hypercube) becomes a design of the uncertain parameters.
"""

from __future__ import annotations

import math
from typing import Annotated, Any

from pydantic import Field, model_validator

from .base import StrictModel, ranged

#: A value in the unit of the field the entry names (any finite number a model could hold).
InFieldUnit = ranged(-1e12, 1e12, "(the field's unit)", "a value of the field")
SpreadInFieldUnit = ranged(0.0, 1e12, "(the field's unit)", "a standard deviation")
Fraction = ranged(0.0, 10.0, "", "a fraction of the nominal value (dimensionless)")


class NormalDist(StrictModel):
    """Normal about the nominal value: ``sd`` (the field's unit) or ``sd_relative`` (a fraction
    of |nominal|), optionally truncated to [``min``, ``max``] (e.g. a damping ratio > 0)."""

    sd: SpreadInFieldUnit | None = None
    sd_relative: Fraction | None = None
    min: InFieldUnit | None = None
    max: InFieldUnit | None = None

    @model_validator(mode="after")
    def _check(self) -> NormalDist:
        if (self.sd is None) == (self.sd_relative is None):
            raise ValueError("give exactly one of 'sd' (in the field's unit) or "
                             "'sd_relative' (a fraction of the nominal value)")
        if self.min is not None and self.max is not None and self.min >= self.max:
            raise ValueError(f"empty truncation: min {self.min:g} >= max {self.max:g}")
        return self

    def sd_of(self, nominal: float) -> float:
        """Standard deviation in the field's unit."""
        return float(self.sd) if self.sd is not None else float(self.sd_relative) * abs(nominal)


class UniformDist(StrictModel):
    """Uniform on [``min``, ``max``] (the field's unit), or on nominal x (1 -+ ``relative``)."""

    min: InFieldUnit | None = None
    max: InFieldUnit | None = None
    relative: Fraction | None = None

    @model_validator(mode="after")
    def _check(self) -> UniformDist:
        absolute = self.min is not None or self.max is not None
        if absolute == (self.relative is not None) or (absolute and (self.min is None
                                                                     or self.max is None)):
            raise ValueError("give 'min' and 'max' (in the field's unit), or 'relative' (a "
                             "half-width as a fraction of the nominal value)")
        if absolute and self.min > self.max:
            raise ValueError(f"empty range: min {self.min:g} > max {self.max:g}")
        return self

    def bounds(self, nominal: float) -> tuple[float, float]:
        """(low, high) in the field's unit."""
        if self.relative is not None:
            half = float(self.relative) * abs(nominal)
            return nominal - half, nominal + half
        return float(self.min), float(self.max)


class LogNormalDist(StrictModel):
    """Log-normal with median = the nominal value and geometric standard deviation
    ``sd_factor`` (>= 1; 1.5 means a 1-sigma range of nominal / 1.5 .. nominal x 1.5)."""

    sd_factor: ranged(1.0, 1e6, "", "geometric standard deviation (dimensionless)")


class IdentifiedDist(StrictModel):
    """The interval an identification stated (``fgs-verify identify``): a normal centred on
    the interval's middle whose central ``level`` interval is ``interval``."""

    interval: Annotated[list[InFieldUnit], Field(min_length=2, max_length=2)]
    level: ranged(0.0, 1.0, "", "confidence level of the interval (dimensionless)",
                  lo_open=True, hi_open=True) = 0.95
    source: str = Field("", description="the record the interval came from (file name)")
    sha256: str | None = Field(None, description="that record's sha256")

    @model_validator(mode="after")
    def _check(self) -> IdentifiedDist:
        lo, hi = self.interval
        if lo > hi:
            raise ValueError(f"interval [{lo:g}, {hi:g}] is reversed")
        return self


_KINDS = ("normal", "uniform", "log_normal", "identified")


class UncertainParameter(StrictModel):
    """One uncertain model field: its ``--set`` path, one distribution, and why."""

    path: str = Field(min_length=1, description="dotted model field path, as for --set")
    normal: NormalDist | None = None
    uniform: UniformDist | None = None
    log_normal: LogNormalDist | None = None
    identified: IdentifiedDist | None = None
    source: str = Field(min_length=1, description="where the spread comes from")

    @property
    def key_path(self) -> tuple[str | int, ...]:
        """The path as keys (str) and list indices (int), read as ``--set`` reads it."""
        return tuple(int(p) if p.strip().isdigit() else p.strip() for p in self.path.split("."))

    @model_validator(mode="after")
    def _one_distribution(self) -> UncertainParameter:
        given = [k for k in _KINDS if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"give exactly one distribution ({', '.join(_KINDS)}), got "
                             f"{', '.join(given) or 'none'}")
        return self

    @property
    def kind(self) -> str:
        """The distribution's name."""
        return next(k for k in _KINDS if getattr(self, k) is not None)

    def is_degenerate(self, nominal: float) -> bool:
        """True when every draw is the nominal value (a zero-width distribution)."""
        if self.normal is not None:
            return self.normal.sd_of(nominal) == 0.0
        if self.uniform is not None:
            lo, hi = self.uniform.bounds(nominal)
            return lo == hi == nominal
        if self.log_normal is not None:
            return self.log_normal.sd_factor == 1.0
        lo, hi = self.identified.interval
        return lo == hi == nominal

    def value_at(self, u: float, nominal: float) -> float:
        """The value at unit coordinate ``u`` in (0, 1) (the inverse CDF; exactly
        ``nominal`` for a zero-width distribution)."""
        if self.is_degenerate(nominal):
            return float(nominal)
        from scipy.special import ndtri   # the normal quantile (scipy.stats is slow to import)

        if self.normal is not None:
            sd, n = self.normal.sd_of(nominal), self.normal
            lo = -math.inf if n.min is None else n.min
            hi = math.inf if n.max is None else n.max
            if math.isinf(lo) and math.isinf(hi):
                return float(nominal + sd * ndtri(u))
            from scipy.special import ndtr   # truncated normal by its CDF

            a, b = ndtr((lo - nominal) / sd), ndtr((hi - nominal) / sd)
            z = ndtri(a + u * (b - a))
            return float(min(max(nominal + sd * z, lo), hi))
        if self.uniform is not None:
            lo, hi = self.uniform.bounds(nominal)
            return float(lo + u * (hi - lo))
        if self.log_normal is not None:
            return float(nominal * self.log_normal.sd_factor ** ndtri(u))
        d = self.identified
        lo, hi = d.interval
        z = ndtri(0.5 + 0.5 * d.level)
        return float(0.5 * (lo + hi) + 0.5 * (hi - lo) / z * ndtri(u))


class UncertaintySpec(StrictModel):
    """The uncertain fields of a model (see the module docstring)."""

    parameters: list[UncertainParameter] = Field(default_factory=list)

    @model_validator(mode="after")
    def _unique(self) -> UncertaintySpec:
        paths = [p.path for p in self.parameters]
        dup = sorted({p for p in paths if paths.count(p) > 1})
        if dup:
            raise ValueError(f"path(s) listed twice: {', '.join(dup)}")
        return self


def value_at_path(data: Any, path: tuple[str | int, ...]) -> Any:
    """The value at ``path`` in a model dump (KeyError / IndexError when absent)."""
    for part in path:
        data = data[part]
    return data


__all__ = ["IdentifiedDist", "LogNormalDist", "NormalDist", "UncertainParameter",
           "UncertaintySpec", "UniformDist", "value_at_path"]
