"""Balloon pointing disturbance: synthetic jitter, projection vs elevation, telemetry, spectra."""

from .jitter import JitterSeries, generate_jitter
from .projection import project_gondola, projection_matrix

__all__ = ["JitterSeries", "generate_jitter", "project_gondola", "projection_matrix"]

from .telemetry import (
    SensorSeries,
    Telemetry,
    TelemetryLoad,
    read_telemetry,
    replay_focal_plane_arcsec,
    write_telemetry,
)

__all__ += ["SensorSeries", "Telemetry", "TelemetryLoad", "read_telemetry",
            "replay_focal_plane_arcsec", "write_telemetry"]
