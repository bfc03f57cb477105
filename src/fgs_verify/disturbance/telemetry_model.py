"""In-memory telemetry: :class:`Telemetry` of :class:`SensorSeries` (see ``telemetry``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from ..arrays import frozen_array


def _frozen(a) -> np.ndarray:
    return frozen_array(a, dtype=float)


@dataclass(frozen=True)
class SensorSeries:
    """One sensor's samples: ``t_s`` (K,) s, strictly increasing; ``xy`` (K, 2) in px (fsc)
    or arcsec/s (gyro), focal-plane axes (x, y)."""

    name: str
    kind: str  # "fsc" | "gyro"
    t_s: np.ndarray
    xy: np.ndarray

    @property
    def unit(self) -> str:
        return "px" if self.kind == "fsc" else "arcsec/s"

    @property
    def samples(self) -> int:
        return int(self.t_s.shape[0])


@dataclass(frozen=True)
class Telemetry:
    """Flight (or synthetic flight-like) telemetry of the FGS sensors, see module docstring."""

    sensors: tuple[SensorSeries, ...]
    pixel_scale_arcsec_per_px: float | None
    synthetic: bool
    metadata: dict[str, str] = field(default_factory=dict)

    def sensor(self, name: str) -> SensorSeries:
        for s in self.sensors:
            if s.name == name:
                return s
        raise KeyError(f"no sensor {name!r}; have {', '.join(self.names)}")

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.sensors)

    @property
    def fsc(self) -> tuple[SensorSeries, ...]:
        return tuple(s for s in self.sensors if s.kind == "fsc")

    @property
    def gyros(self) -> tuple[SensorSeries, ...]:
        return tuple(s for s in self.sensors if s.kind == "gyro")

    def fsc_arcsec(self, name: str) -> np.ndarray:
        """(K, 2) centroid of FSC ``name`` in sky arcsec (px * pixel scale)."""
        s = self.sensor(name)
        if s.kind != "fsc":
            raise KeyError(f"sensor {name!r} is a {s.kind}, not an FSC")
        return s.xy * float(self.pixel_scale_arcsec_per_px)


@dataclass(frozen=True)
class TelemetryLoad:
    """Result of :func:`read_telemetry`: the data and the list of repairs applied."""

    telemetry: Telemetry
    repairs: list[str]


__all__ = ["SensorSeries", "Telemetry", "TelemetryLoad"]
