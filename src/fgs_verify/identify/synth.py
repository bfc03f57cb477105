"""Synthetic bench records for identification examples and tests (``synthetic: true``).

* :func:`fsm_bench`: an FSM step-sequence test (random steps of random dwell on both axes,
  ZOH at ``rate_hz``) through the model's 4-state FSM with a pure delay, white angle-sensor
  noise; sensors ``CMD`` (``fsm_command``) and ``ANGLE`` (``fsm_angle``), urad.
* :func:`gyro_static`: a static gyro record (true rate 0) from the model's gyro model.

The header records the injected truth (``meta truth_*``); these files are never measured
data and say so (``synthetic: true``).
"""

from __future__ import annotations

import numpy as np

from ..disturbance.telemetry_model import SensorSeries, Telemetry, _frozen
from ..sensors.gyro import simulate_gyro
from ..spec.model import ModelSpec
from .fsm import simulate


def fsm_bench(model: ModelSpec, *, duration_s: float = 2.0, rate_hz: float = 5000.0,
              seed: int = 0, delay_s: float = 1.0e-4, noise_rad: float = 1.0e-6,
              step_rad: float = 5.0e-4, dwell_s: tuple[float, float] = (0.02, 0.06)
              ) -> Telemetry:
    """Bench telemetry of ``model``'s FSM (effective natural frequency) for ``duration_s``."""
    rng = np.random.default_rng(seed)
    n = round(duration_s * rate_hz) + 1
    t = np.arange(n) / rate_hz
    u = np.zeros((n, 2))
    for ax in range(2):
        k = int(rng.uniform(*dwell_s) * rate_hz * rng.uniform(0.2, 1.0))
        level = 0.0
        while k < n:
            level = float(rng.uniform(-step_rad, step_rad))
            dwell = int(rng.uniform(*dwell_s) * rate_hz)
            u[k:k + dwell, ax] = level
            k += dwell
    f = model.fsm
    w = f.effective_natural_frequency_rad_s
    p = np.array([w[0], w[1], f.damping_ratio.x, f.damping_ratio.y, f.cross_coupling.x,
                  f.cross_coupling.y, delay_s])
    y = simulate(p, u, 1.0 / rate_hz) + noise_rad * rng.standard_normal((n, 2))
    meta = {"generator": "fgs-verify identify example (FSM bench step test)",
            "model": model.name, "seed": str(seed), "fgs": "bench",
            "truth_natural_frequency_rad_s_x": repr(w[0]),
            "truth_natural_frequency_rad_s_y": repr(w[1]),
            "truth_damping_ratio_x": repr(f.damping_ratio.x),
            "truth_damping_ratio_y": repr(f.damping_ratio.y),
            "truth_cross_coupling_x": repr(f.cross_coupling.x),
            "truth_cross_coupling_y": repr(f.cross_coupling.y),
            "truth_delay_s": repr(delay_s), "truth_noise_rad": repr(noise_rad)}
    return Telemetry(sensors=(SensorSeries("CMD", "fsm_command", _frozen(t), _frozen(u)),
                              SensorSeries("ANGLE", "fsm_angle", _frozen(t), _frozen(y))),
                     pixel_scale_arcsec_per_px=None, synthetic=True, metadata=meta)


def gyro_static(model: ModelSpec, *, duration_s: float = 7200.0, seed: int = 0) -> Telemetry:
    """A static record of ``model``'s gyro (true rate 0), arcsec/s, ``duration_s`` long."""
    g = model.sensors.gyro
    n = round(duration_s * g.rate_hz) + 1
    t = np.arange(n) / g.rate_hz
    s = simulate_gyro(g, t_s=t, true_rate_arcsec_per_s=np.zeros((n, 2)),
                      rng=np.random.default_rng(seed))
    meta = {"generator": "fgs-verify identify example (static gyro)", "model": model.name,
            "seed": str(seed), "fgs": "bench",
            "truth_arw_deg_per_sqrt_h": repr(g.arw_deg_per_sqrt_h),
            "truth_bias_instability_deg_per_h": repr(g.bias_instability_deg_per_h),
            "truth_bias_correlation_time_s": repr(g.bias_correlation_time_s),
            "truth_rate_random_walk_deg_per_h_per_sqrt_h":
                repr(g.rate_random_walk_deg_per_h_per_sqrt_h)}
    return Telemetry(sensors=(SensorSeries("GYRO", "gyro", s.t_s, s.rate_arcsec_per_s),),
                     pixel_scale_arcsec_per_px=None, synthetic=True, metadata=meta)


__all__ = ["fsm_bench", "gyro_static"]
