"""Schema of the ``control:`` section: estimator, P / PID / LQR gains, simulation rates.

Gains are *loop-normalised*: a controller works on the centroid error ``e`` in sky arcsec
and produces an "arcsec-equivalent" command ``v``; the FSM command is ``u = v / J`` rad with
``J`` the axis's LOS sensitivity ("/rad, diagonal of the ray-trace Jacobian). A loop gain of
1 therefore moves the image by as much as the error, whatever the telescope's plate scale.
"""

from __future__ import annotations

from typing import Literal

from pydantic import ValidationInfo, field_validator

from .base import StrictModel, per_axis, ranged
from .limits import MAX_DURATION_S


def _gains(name: str, lo: float, hi: float, unit: str, what: str):
    return per_axis(name, ranged(lo, hi, unit, what), f"{what} per axis (x, y).", __name__)


LoopGain = _gains("LoopGain", 1e-6, 10.0, "", "K_fgs·J loop gain per update")
Kp = _gains("Kp", 0.0, 100.0, "", "proportional loop gain")
Ki = _gains("Ki", 0.0, 1.0e6, "1/s", "integral loop gain")
Kd = _gains("Kd", 0.0, 10.0, "s", "derivative loop gain")
QIntegral = _gains("QIntegral", 1e-6, 1.0e12, "1/(arcsec^2 s^2)", "LQR weight of the integral")
QCentroid = _gains("QCentroid", 0.0, 1.0e12, "1/arcsec^2", "LQR weight of the centroid")
QRate = _gains("QRate", 0.0, 1.0e4, "s^2/arcsec^2", "LQR weight of the centroid rate")
RWeight = _gains("RWeight", 1e-6, 1.0e9, "1/arcsec^2", "LQR weight of the command")
TimeConstant = ranged(1e-6, 1000.0, "s", "time constant")
NoiseScale = ranged(1e-3, 1000.0, "", "filter's figure / the sensor model's")


class PControlSpec(StrictModel):
    """SuperBIT's flown law ``phi_k = K_fgs * e_k`` (paper, "P Control").

    ``law`` resolves the paper's ambiguity (domain-notes §6.5): the FSC sits downstream of
    the FSM, so ``e`` is the *residual* centroid. ``accumulate`` reads the law as an
    incremental update ``v_k = v_{k-1} - K e_k`` (the only reading that drives the residual to
    zero); ``direct`` reads it literally, ``v_k = -K e_k``, which leaves 1/(1+K) of the jitter.
    """

    loop_gain: LoopGain
    law: Literal["accumulate", "direct"]


class PidControlSpec(StrictModel):
    """Discrete PID per axis: backward-Euler integral, filtered derivative, back-calculation.

    ``v = -(kp e + ki ∫e dt + kd de_f/dt)``, derivative filtered by a first-order lag of
    time constant ``derivative_filter_s``; the integrator is bled by
    ``(v_sat - v)/anti_windup_tracking_s`` when the command saturates.
    """

    kp: Kp
    ki_per_s: Ki
    kd_s: Kd
    derivative_filter_s: TimeConstant
    anti_windup_tracking_s: TimeConstant


class LqrControlSpec(StrictModel):
    """Discrete LQR (``control.dlqr``) on the ZOH FSM model augmented with the integral of the
    centroid error (LQI), at the controller rate.

    Cost per step: ``q_integral·z² + q_centroid·c² + q_rate·ċ² + r·v²`` per axis, with ``z`` the
    integral of the centroid error (arcsec·s), ``c`` the FSM image shift (arcsec), ``ċ`` its
    rate (arcsec/s) and ``v = J u`` the command in arcsec. The law is ``u = -K x`` with
    ``K = +R⁻¹BᵀS`` (continuous form); the paper prints ``K = -R⁻¹BᵀS`` (sign typo).
    """

    q_integral_per_arcsec2_s2: QIntegral
    q_centroid_per_arcsec2: QCentroid
    q_rate_s2_per_arcsec2: QRate
    r_per_arcsec2: RWeight
    anti_windup_tracking_s: ranged(1e-6, 1000.0, "s", "back-calculation time constant of the "
                                   "integral states")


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
    arw_scale: NoiseScale = 1.0
    bias_walk_scale: NoiseScale = 1.0
    centroid_noise_scale: NoiseScale = 1.0
    initial_centroid_sigma_arcsec: ranged(1e-6, 3600.0, "arcsec", "initial centroid std")
    initial_bias_sigma_arcsec_per_s: ranged(1e-9, 100.0, "arcsec/s", "initial gyro bias std")


class ControlSpec(StrictModel):
    """Estimator, controllers and the simulation's time base."""

    base_rate_hz: ranged(1000, 100_000, "Hz", "plant / kernel tick rate (integer; exact ZOH "
                         "at 1/base_rate_hz)", integer=True)
    controller_rate_hz: ranged(1, 100_000, "Hz", "controller update rate; must divide "
                               "base_rate_hz", integer=True)
    settle_s: ranged(0.0, MAX_DURATION_S, "s", "start-up transient excluded from the metrics; "
                     "the exposure window is [settle_s, duration)", hi_open=True)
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

    @field_validator("pid", "lqr")
    @classmethod
    def _bleed_stable(cls, law, info: ValidationInfo):
        rate = info.data.get("controller_rate_hz")
        if rate is not None and law.anti_windup_tracking_s < 1.0 / rate:
            raise ValueError(f"anti_windup_tracking_s = {law.anti_windup_tracking_s:g} s is "
                             f"shorter than one controller period (1/controller_rate_hz = "
                             f"{1.0 / rate:g} s): the discrete back-calculation would be "
                             "unstable; use at least one period")
        return law

    @property
    def ticks_per_control(self) -> int:
        """Kernel ticks between controller updates."""
        return self.base_rate_hz // self.controller_rate_hz
