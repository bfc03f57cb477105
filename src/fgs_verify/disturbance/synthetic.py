"""Synthetic flight-like telemetry (FGS off): jitter -> FSC1/FSC2 frames + gyro rates.

What ``fgs-verify flight synth`` writes. The star motion is :func:`generate_jitter` at the gyro
rate; the FSCs measure it open loop (:func:`measure_fsc`, time stamp = delivery time); the
gyro measures its time derivative (:func:`simulate_gyro`). Random streams of
:func:`fgs_verify.seeds.random_streams`: ``jitter``, ``fsc_schedule``, ``fsc_noise``, ``gyro``.
The header carries the injected truth (``meta truth_*``) so an analysis can be checked.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import BuildError
from ..seeds import random_streams
from ..sensors.fsc import draw_fsc_schedule, measure_fsc
from ..sensors.gyro import simulate_gyro
from ..spec.model import ModelSpec
from .jitter import generate_jitter
from .telemetry import SensorSeries, Telemetry
from .telemetry_model import _frozen

GYRO_NAME = "GYRO"


def synthesize_flight(model: ModelSpec, *, duration_s: float, seed: int,
                      elevation_deg: float | None = None) -> Telemetry:
    """FGS-off telemetry of ``duration_s`` seconds for ``model`` (needs disturbance, sensors)."""
    if model.disturbance is None or model.sensors is None:
        raise BuildError(f"model {model.name!r} has no 'disturbance' and 'sensors' sections; "
                         "both are needed to synthesise telemetry")
    if not (math.isfinite(duration_s) and duration_s > 1.0):
        raise BuildError(f"duration must be a finite number of seconds > 1, got {duration_s}")
    fsc, gyro = model.sensors.fsc, model.sensors.gyro
    streams = random_streams(seed)
    jit = generate_jitter(model.disturbance, duration_s=duration_s, rate_hz=gyro.rate_hz,
                          elevation_deg=elevation_deg, rng=streams["jitter"])
    sched = draw_fsc_schedule(fsc, duration_s=duration_s, rng=streams["fsc_schedule"],
                              noise_rng=streams["fsc_noise"])
    frames = measure_fsc(jit.t_s, jit.focal_plane_arcsec, sched, fsc)
    px = frames.values_px(fsc)
    sensors = [SensorSeries(name=cam.name, kind="fsc", t_s=sched.delivery_s, xy=_frozen(px[i]))
               for i, cam in enumerate(fsc.cameras)]
    g = simulate_gyro(gyro, t_s=jit.t_s, true_rate_arcsec_per_s=jit.rate_arcsec_per_s,
                      rng=streams["gyro"])
    sensors.append(SensorSeries(name=GYRO_NAME, kind="gyro", t_s=g.t_s,
                                xy=g.rate_arcsec_per_s))
    std = np.std(jit.focal_plane_arcsec, axis=0)
    strongest = max(model.disturbance.lines, key=lambda ln: ln.weight.yaw, default=None)
    meta = {
        "generator": "fgs-verify flight synth",
        "model": model.name,
        "seed": str(seed),
        "fgs": "off",
        "duration_s": repr(float(duration_s)),
        "elevation_deg": repr(jit.elevation_deg),
        "truth_jitter_std_arcsec_x": repr(float(std[0])),
        "truth_jitter_std_arcsec_y": repr(float(std[1])),
        "truth_fsc_mean_rate_hz": repr(fsc.mean_rate_hz),
        "truth_fsc_exposure_s": repr(fsc.exposure_s),
        "truth_fsc_latency_s": repr(fsc.latency_s),
        "truth_fsc_delay_s": repr(fsc.effective_delay_s),
        "truth_gyro_rate_hz": repr(gyro.rate_hz),
    }
    if strongest is not None:
        meta["truth_main_line_hz"] = repr(strongest.frequency_hz)
    return Telemetry(sensors=tuple(sensors),
                     pixel_scale_arcsec_per_px=fsc.pixel_scale_arcsec_per_px,
                     synthetic=True, metadata=meta)
