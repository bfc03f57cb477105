"""Schema of the ``control:`` section: estimator, P / PID / LQR gains, simulation rates.

Gains are *loop-normalised*: a controller works on the centroid error ``e`` in sky arcsec
and produces an "arcsec-equivalent" command ``v``; the FSM command is ``u = v / J`` rad with
``J`` the axis's LOS sensitivity ("/rad, diagonal of the ray-trace Jacobian). A loop gain of
1 therefore moves the image by as much as the error, whatever the telescope's plate scale.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, ValidationInfo, field_validator

from .base import NonNegativeFloat, PositiveFloat, PositivePerAxis, StrictModel


class NonNegativePerAxis(StrictModel):
    """A value >= 0 given separately for the x and y axes."""

    x: NonNegativeFloat
    y: NonNegativeFloat


class PControlSpec(StrictModel):
    """SuperBIT's flown law ``phi_k = K_fgs * e_k`` (paper, "P Control").

    ``law`` resolves the paper's ambiguity (domain-notes §6.5): the FSC sits downstream of
    the FSM, so ``e`` is the *residual* centroid. ``accumulate`` reads the law as an
    incremental update ``v_k = v_{k-1} - K e_k`` (the only reading that drives the residual to
    zero); ``direct`` reads it literally, ``v_k = -K e_k``, which leaves 1/(1+K) of the jitter.
    """

    loop_gain: PositivePerAxis = Field(description="K_fgs·J, dimensionless, per update")
    law: Literal["accumulate", "direct"]


class PidControlSpec(StrictModel):
    """Discrete PID per axis: backward-Euler integral, filtered derivative, back-calculation.

    ``v = -(kp e + ki ∫e dt + kd de_f/dt)``, derivative filtered by a first-order lag of
    time constant ``derivative_filter_s``; the integrator is bled by
    ``(v_sat - v)/anti_windup_tracking_s`` when the command saturates.
    """

    kp: NonNegativePerAxis = Field(description="proportional loop gain, dimensionless")
    ki_per_s: NonNegativePerAxis = Field(description="integral loop gain, 1/s")
    kd_s: NonNegativePerAxis = Field(description="derivative loop gain, s")
    derivative_filter_s: PositiveFloat
    anti_windup_tracking_s: PositiveFloat


class LqrControlSpec(StrictModel):
    """Discrete LQR (``control.dlqr``) on the ZOH FSM model augmented with the integral of the
    centroid error (LQI), at the controller rate.

    Cost per step: ``q_integral·z² + q_centroid·c² + q_rate·ċ² + r·v²`` per axis, with ``z`` the
    integral of the centroid error (arcsec·s), ``c`` the FSM image shift (arcsec), ``ċ`` its
    rate (arcsec/s) and ``v = J u`` the command in arcsec. The law is ``u = -K x`` with
    ``K = +R⁻¹BᵀS`` (continuous form); the paper prints ``K = -R⁻¹BᵀS`` (sign typo).
    """

    q_integral_per_arcsec2_s2: PositivePerAxis
    q_centroid_per_arcsec2: NonNegativePerAxis
    q_rate_s2_per_arcsec2: NonNegativePerAxis
    r_per_arcsec2: PositivePerAxis
    anti_windup_tracking_s: PositiveFloat = Field(
        description="back-calculation time constant of the integral states, s")


class EstimatorSpec(StrictModel):
    """Kalman fusion of the 300 Hz gyro with delayed FSC frames (domain-notes §2.4).

    ``gyro_weighting`` resolves how the paper's "weighting term that reflects the confidence
    in the gyroscopes' data" is read:
    ``exact``: the pseudo-measurement noise is the gyro noise accumulated over the delay,
    together with its cross-covariance with the propagated state (a consistent filter);
    ``inflate``: the literal reading, ``R~ = sigma_c² + N²·(t_a - t_m)`` with no cross term
    (overconfident: it counts the same gyro noise twice as independent).
    ``delay_handling: ignore`` treats every frame as current (naive baseline).
    The noise scales multiply the sensor model's values to give the filter's assumed values
    (1 = a filter matched to the sensors).
    """

    gyro_weighting: Literal["exact", "inflate"]
    delay_handling: Literal["pseudo_measurement", "ignore"] = "pseudo_measurement"
    arw_scale: PositiveFloat = 1.0
    bias_walk_scale: PositiveFloat = 1.0
    centroid_noise_scale: PositiveFloat = 1.0
    initial_centroid_sigma_arcsec: PositiveFloat
    initial_bias_sigma_arcsec_per_s: PositiveFloat


class ControlSpec(StrictModel):
    """Estimator, controllers and the simulation's time base."""

    base_rate_hz: Annotated[int, Field(ge=1000, le=100_000)] = Field(
        description="plant / kernel tick rate, Hz (integer; exact ZOH at 1/base_rate_hz)")
    controller_rate_hz: Annotated[int, Field(ge=1)] = Field(
        description="controller update rate, Hz; must divide base_rate_hz")
    settle_s: NonNegativeFloat = Field(
        description="start-up transient excluded from the metrics; the exposure window is "
                    "[settle_s, duration)")
    default_controller: Literal["p", "pid", "lqr"] = "lqr"
    default_sensors: Literal["ideal", "fsc", "fsc+gyro"] = "fsc+gyro"
    p: PControlSpec
    pid: PidControlSpec
    lqr: LqrControlSpec
    estimator: EstimatorSpec

    @field_validator("controller_rate_hz")
    @classmethod
    def _rates_divide(cls, rate: int, info: ValidationInfo) -> int:
        base = info.data.get("base_rate_hz")
        if base is not None and base % rate:
            raise ValueError(f"controller_rate_hz ({rate}) must divide base_rate_hz ({base}) "
                             f"exactly, e.g. {base} or {base // 2}")
        return rate

    @property
    def ticks_per_control(self) -> int:
        """Kernel ticks between controller updates."""
        return self.base_rate_hz // self.controller_rate_hz
