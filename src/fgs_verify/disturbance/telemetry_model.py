"""In-memory telemetry: :class:`Telemetry` of :class:`SensorSeries` (see ``telemetry``), the
format's constants and limits, and its located error."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..arrays import frozen_array
from ..errors import TelemetryError
from ..units import ARCSEC_PER_DEG, ARCSEC_PER_RAD, MAS_PER_ARCSEC, S_PER_H

MAGIC = "fgs-verify telemetry v1"
COLUMNS = ("sensor", "t_s", "x", "y")
#: Accepted units -> factor to the canonical unit (FSC: px, needs the pixel scale; gyro: "/s).
FSC_UNITS = ("px", "arcsec", "mas")
GYRO_UNITS = {"arcsec/s": 1.0, "mas/s": 1.0 / MAS_PER_ARCSEC, "deg/s": ARCSEC_PER_DEG,
              "deg/h": ARCSEC_PER_DEG / S_PER_H, "rad/s": ARCSEC_PER_RAD}
#: FSM bench kinds (commanded / measured tip-tilt angle) and their units -> factor to rad.
FSM_KINDS = ("fsm_command", "fsm_angle")
FSM_UNITS = {"rad": 1.0, "mrad": 1.0e-3, "urad": 1.0e-6}
#: Every sensor kind of the format.
KINDS = ("fsc", "gyro", *FSM_KINDS)

# Limits of what a telemetry file may hold: beyond them the analysis would overflow, run out
# of memory or describe a record no FGS produces. Each error states the limit it hit.
#: Samples of all sensors together (10 M: ~9 h of a 300 Hz gyro plus its FSCs).
MAX_SAMPLES = 10_000_000
#: Size of a CSV file, and the uncompressed size of an NPZ file's arrays, bytes.
MAX_FILE_BYTES = 512 * 1024 * 1024
#: Time span of one sensor's record, s (one day; split longer flights into several files).
MAX_SPAN_S = 86_400.0
#: Largest |time stamp|, s (any origin up to ~300 years, e.g. Unix time).
MAX_ABS_TIME_S = 1.0e10
#: Largest |FSC centroid|, px, and |gyro rate|, arcsec/s (1000 deg/s).
MAX_ABS_FSC_PX = 1.0e6
MAX_ABS_GYRO_ARCSEC_PER_S = 3.6e6
#: Largest |FSM angle| (commanded or measured), rad (no tip/tilt stage moves further).
MAX_ABS_FSM_RAD = 1.0


def kind_units(kind: str) -> tuple[str, ...]:
    """The units a sensor of ``kind`` may declare."""
    if kind == "fsc":
        return FSC_UNITS
    if kind == "gyro":
        return tuple(GYRO_UNITS)
    return tuple(FSM_UNITS)


def telemetry_error(path, line: int | None, column: str | None, msg: str) -> TelemetryError:
    """``path:line: column 'c': msg`` (line: CSV line or NPZ array row; None: no row)."""
    where = f"{path}:{line}" if line is not None else str(path)
    col = f" column '{column}':" if column else ""
    return TelemetryError(f"{where}:{col} {msg}")


def _frozen(a) -> np.ndarray:
    return frozen_array(a, dtype=float)


@dataclass(frozen=True)
class SensorSeries:
    """One sensor's samples: ``t_s`` (K,) s, strictly increasing; ``xy`` (K, 2) in px (fsc)
    or arcsec/s (gyro), focal-plane axes (x, y); FSM bench kinds (``fsm_command``,
    ``fsm_angle``) in rad, tip (x) and tilt (y)."""

    name: str
    kind: str  # "fsc" | "gyro" | "fsm_command" | "fsm_angle"
    t_s: np.ndarray
    xy: np.ndarray

    @property
    def unit(self) -> str:
        if self.kind in FSM_KINDS:
            return "rad"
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

    def of_kind(self, kind: str) -> tuple[SensorSeries, ...]:
        """The sensors of ``kind`` (``fsc``, ``gyro``, ``fsm_command``, ``fsm_angle``)."""
        return tuple(s for s in self.sensors if s.kind == kind)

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


__all__ = ["COLUMNS", "FSC_UNITS", "FSM_KINDS", "FSM_UNITS", "GYRO_UNITS", "KINDS", "MAGIC",
           "SensorSeries", "Telemetry",
           "TelemetryLoad", "kind_units", "telemetry_error"]
