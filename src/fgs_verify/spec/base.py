"""Base class for every YAML-backed specification: strict, frozen, unknown keys rejected."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field


class StrictModel(BaseModel):
    """Immutable, strict (no string-to-number coercion), unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


PositiveFloat = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
Vector3 = Annotated[list[FiniteFloat], Field(min_length=3, max_length=3)]


class PerAxis(StrictModel):
    """A value given separately for the x and y focal-plane / FSM axes."""

    x: FiniteFloat
    y: FiniteFloat


class PositivePerAxis(StrictModel):
    """A strictly positive value per axis."""

    x: PositiveFloat
    y: PositiveFloat
