"""Top-level schema of a model file (``models/*.yaml``).

Each section has its own schema module; every section is required.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from .base import StrictModel
from .control import ControlSpec
from .disturbance import DisturbanceSpec
from .los import LosSpec
from .plant import FsmSpec
from .sensors import SensorsSpec
from .telescope import TelescopeSpec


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
