"""Top-level schema of a model file (``models/*.yaml``).

Each section has its own module; sections added by later work are optional until every
shipped model carries them.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from .base import StrictModel
from .los import LosSpec
from .plant import FsmSpec


class ModelSpec(StrictModel):
    """One telescope's FGS model: plant, optics layout and (later) sensors, control, optics."""

    schema_version: Literal[1] = 1
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$")
    description: str = ""
    fsm: FsmSpec
    los: LosSpec
