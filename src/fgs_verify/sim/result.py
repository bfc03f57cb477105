"""What a simulation returns: named signals with units, flat metrics, and its settings."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Signal:
    """A sampled quantity: ``values`` (N,) or (N, 2) with columns (x, y), in ``unit``."""

    values: np.ndarray
    unit: str
    description: str = ""


@dataclass(frozen=True)
class SimResult:
    """One closed-loop run.

    ``time_s`` (N,) is the tick time base ``k / base_rate_hz`` of every signal in ``signals``
    (empty when the run was made with ``store_signals=False``): ``residual_arcsec`` (N, 2)
    the true residual centroid on the focal plane (FGS on), ``input_arcsec`` (N, 2) the
    jitter (FGS off), ``command_mrad`` (N, 2) the saturated FSM command, ``estimate_arcsec``
    (N, 2) the centroid error the controller used. ``frames`` holds FSC frame series on their
    own time base: ``delivery_s`` (M,) and ``centroid_arcsec`` (M, 2) as delivered.
    ``metrics`` is the flat dict described in docs/architecture.md ("Simulation").
    """

    model: str
    controller: str
    sensors: str
    seed: int
    duration_s: float
    settle_s: float
    elevation_deg: float | None
    disturbance: str
    base_rate_hz: int
    controller_rate_hz: int
    metrics: dict[str, float]
    time_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    signals: dict[str, Signal] = field(default_factory=dict)
    frames: dict[str, Signal] = field(default_factory=dict)
    warnings: tuple[str, ...] = ()

    def metric(self, name: str) -> float:
        """``metrics[name]`` with a helpful error listing the known names."""
        try:
            return self.metrics[name]
        except KeyError:
            raise KeyError(f"unknown metric {name!r}; known: "
                           f"{', '.join(sorted(self.metrics))}") from None
