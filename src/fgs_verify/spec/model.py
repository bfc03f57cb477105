"""Top-level schema of a model file (``models/*.yaml``).

Each section has its own module; sections added by later work are optional until every
shipped model carries them.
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
    """One telescope's FGS model: plant, optics layout and (later) sensors, control, optics."""

    schema_version: Literal[1] = 1
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$")
    description: str = ""
    fsm: FsmSpec
    los: LosSpec
    disturbance: DisturbanceSpec | None = None   # issue 3
    sensors: SensorsSpec | None = None           # issue 3
    control: ControlSpec | None = None           # issue 4 (estimator, controllers, rates)
    telescope: TelescopeSpec | None = None       # issue 6 (optical design)
