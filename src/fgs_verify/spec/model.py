"""Top-level schema of a model file (``models/*.yaml``).

Each section has its own schema module; every section is required.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, ValidationInfo, field_validator, model_serializer

from .base import StrictModel
from .control import ControlSpec
from .disturbance import DisturbanceSpec
from .los import LosSpec
from .pedigree import PedigreeSpec
from .plant import FsmSpec
from .sensors import SensorsSpec
from .telescope import TelescopeSpec
from .uncertainty import UncertaintySpec


class ModelSpec(StrictModel):
    """One telescope's FGS model: FSM plant, LOS layout, balloon disturbance, sensors,
    estimator and controllers, and the telescope's optical design."""

    schema_version: Literal[1] = 1
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$")
    description: str = ""
    fsm: FsmSpec
    los: LosSpec
    disturbance: DisturbanceSpec
    sensors: SensorsSpec
    control: ControlSpec
    telescope: TelescopeSpec
    pedigree: PedigreeSpec = Field(default_factory=PedigreeSpec,
                                   description="where each parameter comes from (paper, "
                                               "datasheet, assumption, identified)")
    uncertainty: UncertaintySpec | None = Field(
        default=None, description="uncertain fields (by --set path) and their distributions; "
                                  "not part of a nominal run")

    @field_validator("control")
    @classmethod
    def _gyro_within_tick_rate(cls, control: ControlSpec, info: ValidationInfo) -> ControlSpec:
        sensors = info.data.get("sensors")
        if sensors is not None and sensors.gyro.rate_hz > control.base_rate_hz:
            raise ValueError(f"sensors.gyro.rate_hz ({sensors.gyro.rate_hz:g} Hz) is above "
                             f"control.base_rate_hz ({control.base_rate_hz} Hz): the simulator "
                             "takes at most one gyro sample per tick; raise base_rate_hz or "
                             "lower the gyro rate")
        return control

    @model_serializer(mode="wrap")
    def _without_absent_uncertainty(self, handler):
        """A model without an ``uncertainty`` section dumps as before the section existed, so
        every content digest (run keys, input stamps) of such a model is unchanged."""
        out = handler(self)
        if isinstance(out, dict) and out.get("uncertainty", 0) is None:
            del out["uncertainty"]
        return out
