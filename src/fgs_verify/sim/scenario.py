"""The one value that names a simulation apart from its seed: :class:`Scenario`.

::

    sc = Scenario(controller="lqr", sensors="fsc+gyro", duration_s=310.0, settle_s=10.0)
    plan = prepare_scenario(model, sc)             # sim.api
    sc.replace(elevation_deg=40.0).label()         # "superbit, lqr, fsc+gyro, ..."

The verification planner makes it (one per case, model and elevation), the campaign engine
keys the result cache by its :meth:`Scenario.key_content`, executors carry it inside the
prepared plan and :func:`fgs_verify.sim.api.prepare_scenario` takes it. Fields are keyword
only: a scenario is never built or read by position.

``model`` names the model the scenario runs (a project's model key: a file path, or a trade
point's ``path#changes`` tag; "" when the caller hands the model over directly), and
``overrides`` the model changes it carries on top of that file (``--set``, a trade point's
factors; later an uncertainty sample or an identified model). The model handed to
``prepare_scenario`` already has them applied: they name, order and label the scenario,
and a run's cache key covers them through the digest of that model's content.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any


@dataclass(frozen=True, order=True)
class ModelChange:
    """One model change: a dotted field path and its value as canonical JSON (hashable)."""

    path: str
    value_json: str

    @classmethod
    def of(cls, override: Any) -> ModelChange:
        """From a :class:`~fgs_verify.spec.overrides.Override` (``path_text``, ``value``)."""
        return cls(override.path_text, json.dumps(override.value, sort_keys=True,
                                                  separators=(",", ":")))

    @property
    def value(self) -> Any:
        return json.loads(self.value_json)

    def text(self) -> str:
        """``path=value`` as in ``--set``."""
        return f"{self.path}={self.value_json}"


def _number(value: Any) -> Any:
    """``float(value)`` for real numbers (one key for 310, 310.0 and np.float64(310.0)),
    anything else as given (``prepare_scenario`` says what is wrong with it)."""
    if value is None or isinstance(value, (bool, str)):
        return value
    try:
        return float(value)
    except (TypeError, ValueError):
        return value


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """Everything that determines one simulation apart from the seed.

    ``controller``: "p" | "pid" | "lqr"; ``sensors``: "ideal" | "fsc" | "fsc+gyro";
    ``duration_s``: run length, s; ``settle_s``: the transient excluded from the metrics, s
    (None: the model's ``control.settle_s``); ``elevation_deg``: telescope elevation, deg
    (None: the model's default); ``disturbance``: "synthetic" or a telemetry file path;
    ``model``: the model's name in the project (see the module docstring); ``overrides``:
    the model changes the scenario carries (:class:`ModelChange`, in application order).
    """

    controller: str
    sensors: str
    duration_s: float
    settle_s: float | None = None
    elevation_deg: float | None = None
    disturbance: str = "synthetic"
    model: str = ""
    overrides: tuple[ModelChange, ...] = ()

    def __post_init__(self) -> None:
        for name in ("duration_s", "settle_s", "elevation_deg"):
            object.__setattr__(self, name, _number(getattr(self, name)))
        object.__setattr__(self, "model", str(self.model))
        object.__setattr__(self, "overrides", tuple(
            o if isinstance(o, ModelChange) else ModelChange.of(o) for o in self.overrides))

    def replace(self, **changes: Any) -> Scenario:
        """A copy with ``changes`` (field names as keywords)."""
        return dataclasses.replace(self, **changes)

    def with_overrides(self, overrides: Iterable[Any]) -> Scenario:
        """A copy carrying ``overrides`` (``Override`` or :class:`ModelChange`) after its own."""
        return self.replace(overrides=(*self.overrides, *overrides))

    def simulation_fields(self) -> dict:
        """The fields ``prepare_scenario`` designs from (not the model's name or changes)."""
        return {"controller": self.controller, "sensors": self.sensors,
                "duration_s": self.duration_s, "settle_s": self.settle_s,
                "elevation_deg": self.elevation_deg, "disturbance": self.disturbance}

    def key_content(self, telemetry_digest=None) -> dict:
        """The scenario as it enters a run key: :meth:`simulation_fields`, a replayed
        telemetry file by ``telemetry_digest(path)`` (its content, not its path). The model
        and its changes enter the key through the digest of the model content."""
        out = self.simulation_fields()
        if self.disturbance != "synthetic" and telemetry_digest is not None:
            out["disturbance"] = {"telemetry": telemetry_digest(self.disturbance)}
        return out

    def sort_key(self) -> tuple:
        """Order of scenarios in reports (the model's default elevation first)."""
        return (self.model, tuple(self.overrides), self.controller, self.sensors,
                self.disturbance, self.duration_s,
                -1.0 if self.settle_s is None else self.settle_s,
                -1.0 if self.elevation_deg is None else self.elevation_deg)

    def label(self) -> str:
        """One line for reports: model, controller, sensors, disturbance, run, elevation."""
        elev = "model default" if self.elevation_deg is None else f"{self.elevation_deg:g} deg"
        settle = "model" if self.settle_s is None else f"{self.settle_s:g} s"
        name = Path(self.model.split("#", 1)[0]).stem if self.model else "model"
        changes = f" [{', '.join(o.text() for o in self.overrides)}]" if self.overrides else ""
        return (f"{name}{changes}, {self.controller}, {self.sensors}, {self.disturbance}, "
                f"{self.duration_s:g} s (settle {settle}), elevation {elev}")
