"""Schema of the ``fsm`` section: the paper's 4-state FSM model (Watkins & Agrawal form)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from .base import FiniteFloat, PositiveFloat, PositivePerAxis, StrictModel


class DampingRatio(StrictModel):
    """FSM damping ratio per axis (dimensionless, 0 < zeta < 10)."""

    x: Annotated[float, Field(gt=0.0, lt=10.0)]
    y: Annotated[float, Field(gt=0.0, lt=10.0)]


class CrossCoupling(StrictModel):
    """Cross-coupling factors A_x, A_y (dimensionless, |A| < 1)."""

    x: Annotated[float, Field(gt=-1.0, lt=1.0)]
    y: Annotated[float, Field(gt=-1.0, lt=1.0)]


class FrequencyScale(StrictModel):
    """Scaling of the natural frequency from a reference design (GigaBIT from SuperBIT).

    ``direction``: ``multiply`` applies omega·factor (the paper's literal "×1.5"),
    ``divide`` applies omega/factor (the paper's "slower response", physically expected
    for a larger mirror). The paper's sentence says both; see models/gigabit.yaml.
    """

    factor: PositiveFloat = 1.0
    direction: Literal["multiply", "divide"] = "multiply"


class FsmSpec(StrictModel):
    """Fast-steering mirror: second-order tip/tilt axes with cross-coupling."""

    damping_ratio: DampingRatio
    natural_frequency_rad_s: PositivePerAxis
    natural_frequency_scale: FrequencyScale = FrequencyScale()
    cross_coupling: CrossCoupling
    range_mrad: PositiveFloat = Field(description="FSM angular range figure from the paper, mrad")
    range_reading: Literal["plus_minus", "total_throw"] = Field(
        description="plus_minus: commands limited to ±range_mrad (Table 1); total_throw: "
                    "range_mrad is the full throw, so ±range_mrad/2 (the text's '2 mrad throw')")

    @property
    def command_limit_mrad(self) -> float:
        """Largest |command| per axis, mrad, under the chosen range reading."""
        return self.range_mrad if self.range_reading == "plus_minus" else self.range_mrad / 2.0

    @property
    def effective_natural_frequency_rad_s(self) -> tuple[float, float]:
        """(omega_x, omega_y) after the scaling, rad/s."""
        f = self.natural_frequency_scale.factor
        if self.natural_frequency_scale.direction == "divide":
            f = 1.0 / f
        return (self.natural_frequency_rad_s.x * f, self.natural_frequency_rad_s.y * f)


__all__ = ["CrossCoupling", "DampingRatio", "FiniteFloat", "FrequencyScale", "FsmSpec"]
