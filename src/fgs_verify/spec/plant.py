"""Schema of the ``fsm`` section: the paper's 4-state FSM model (Watkins & Agrawal form)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_serializer, model_validator

from .base import FiniteFloat, StrictModel, per_axis, range_text, ranged

#: Natural frequencies an FSM model may have, rad/s (after natural_frequency_scale).
OMEGA_RANGE_RAD_S = (10.0, 1.0e5)
#: Longest pure command delay an FSM model may have, s (the kernel's delay line holds it).
FSM_DELAY_MAX_S = 0.1

DampingRatio = per_axis("DampingRatio", ranged(1e-3, 10.0, "", "damping ratio zeta"),
                        "FSM damping ratio per axis (dimensionless).", __name__)
CrossCoupling = per_axis("CrossCoupling", ranged(-1.0, 1.0, "", "cross-coupling factor A",
                                                 lo_open=True, hi_open=True),
                         "Cross-coupling factors A_x, A_y (dimensionless, |A| < 1).", __name__)
NaturalFrequency = per_axis("NaturalFrequency",
                            ranged(*OMEGA_RANGE_RAD_S, "rad/s", "FSM natural frequency omega"),
                            "FSM natural frequency per axis, rad/s.", __name__)


class FrequencyScale(StrictModel):
    """Scaling of the natural frequency from a reference design (GigaBIT from SuperBIT).

    ``direction``: ``multiply`` applies omega·factor (the paper's literal "×1.5"),
    ``divide`` applies omega/factor (the paper's "slower response", physically expected
    for a larger mirror). The paper's sentence says both; see models/gigabit.yaml.
    """

    factor: ranged(0.1, 10.0, "", "frequency scale factor") = 1.0
    direction: Literal["multiply", "divide"] = "multiply"


class FsmSpec(StrictModel):
    """Fast-steering mirror: second-order tip/tilt axes with cross-coupling."""

    damping_ratio: DampingRatio
    natural_frequency_rad_s: NaturalFrequency
    natural_frequency_scale: FrequencyScale = FrequencyScale()
    cross_coupling: CrossCoupling
    range_mrad: ranged(1e-3, 100.0, "mrad", "FSM angular range figure from the paper")
    range_reading: Literal["plus_minus", "total_throw"] = Field(
        description="plus_minus: commands limited to ±range_mrad (Table 1); total_throw: "
                    "range_mrad is the full throw, so ±range_mrad/2 (the text's '2 mrad throw')")
    delay_s: ranged(0.0, FSM_DELAY_MAX_S, "s",
                    "pure delay between a command and the mirror's response (drive electronics,"
                    " e.g. identified from a bench record); 0: none (the paper's model)") = 0.0

    @model_serializer(mode="wrap")
    def _dump(self, handler):
        # a model without a delay dumps as before the field existed: its content digest,
        # hence its run keys, are unchanged (campaign.fingerprint.model_content)
        data = handler(self)
        if isinstance(data, dict) and self.delay_s == 0.0:
            data.pop("delay_s", None)
        return data

    @model_validator(mode="after")
    def _scaled_frequency_in_range(self) -> FsmSpec:
        lo, hi = OMEGA_RANGE_RAD_S
        for axis, w in zip("xy", self.effective_natural_frequency_rad_s, strict=True):
            if not lo <= w <= hi:
                raise ValueError(f"natural_frequency_rad_s.{axis} after natural_frequency_scale "
                                 f"is {w:g} rad/s; it must be within {range_text(lo, hi, 'rad/s')}")
        return self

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


__all__ = ["FSM_DELAY_MAX_S", "CrossCoupling", "DampingRatio", "FiniteFloat", "FrequencyScale",
           "FsmSpec"]
