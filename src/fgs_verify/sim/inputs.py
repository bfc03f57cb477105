"""Draw every random input of a run up front and put it on the kernel's tick grid.

Streams (``fgs_verify.seeds.random_streams(seed)``): ``jitter`` -> the disturbance,
``fsc_schedule`` -> frame times, ``fsc_noise`` -> centroid noise, ``gyro`` -> gyro noise and
bias. Each source has its own stream, so results do not depend on the order of runs or the
number of workers.

Gyro: samples at ``j / rate_hz`` (uniform, as :func:`~fgs_verify.sensors.simulate_gyro`
requires); the true rate of sample j is the mean over its interval,
``(d(t_j) - d(t_{j-1})) rate_hz``, with ``d`` linearly interpolated between ticks; the
kernel uses the sample at the first tick at or after ``t_j``. FSC: exposure ``[start, end)``
and delivery times rounded up to ticks (delivery >= exposure end).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..seeds import RandomStreams
from ..spec.sensors import SensorsSpec
from .loop import SensorInputs

_TICK_EPS = 1e-9  # a time within 1e-9 tick of a tick lands on it


def to_ticks(t_s: np.ndarray, rate_hz: int) -> np.ndarray:
    """First tick index at or after each time ``t_s`` (int64)."""
    return np.ceil(np.asarray(t_s, dtype=float) * rate_hz - _TICK_EPS).astype(np.int64)


@dataclass(frozen=True)
class Disturbance:
    """The FGS-off star motion on the tick grid: ``focal_plane_arcsec`` (N, 2);
    ``field_rotation_arcsec`` (N,) or None (replayed telemetry); ``elevation_deg``."""

    focal_plane_arcsec: np.ndarray
    field_rotation_arcsec: np.ndarray | None
    elevation_deg: float | None
    source: str


def draw_sensor_inputs(sensors: SensorsSpec, disturbance_arcsec: np.ndarray, *,
                       base_rate_hz: int, streams: RandomStreams,
                       with_gyro: bool) -> SensorInputs:
    """Sensor events for one run over the ticks of ``disturbance_arcsec`` (N, 2)."""
    from ..sensors import draw_fsc_schedule, gyro_times_s, simulate_gyro

    n = disturbance_arcsec.shape[0]
    duration_s = (n - 1) / base_rate_hz
    sched = draw_fsc_schedule(sensors.fsc, duration_s=duration_s,
                              rng=streams["fsc_schedule"], noise_rng=streams["fsc_noise"])
    start = to_ticks(sched.exposure_start_s, base_rate_hz)
    end = np.maximum(to_ticks(sched.exposure_end_s, base_rate_hz), start + 1)
    deliv = np.maximum(to_ticks(sched.delivery_s, base_rate_hz), end)
    keep = deliv < n
    kwargs: dict = dict(frame_start=start[keep], frame_end=end[keep],
                        frame_delivery=deliv[keep],
                        frame_noise_arcsec=np.ascontiguousarray(sched.noise_arcsec[:, keep]),
                        quantum_arcsec=float(sensors.fsc.quantum_arcsec))
    if with_gyro:
        t_g = gyro_times_s(sensors.gyro, duration_s)
        t_ticks = np.arange(n) / base_rate_hz
        d_at = np.column_stack([np.interp(t_g, t_ticks, disturbance_arcsec[:, a])
                                for a in range(2)])
        dt_g = np.diff(t_g, prepend=t_g[0])
        true_rate = np.zeros_like(d_at)
        true_rate[1:] = np.diff(d_at, axis=0) / dt_g[1:, None]
        true_rate[0] = true_rate[1] if len(t_g) > 1 else 0.0
        gyro = simulate_gyro(sensors.gyro, t_s=t_g, true_rate_arcsec_per_s=true_rate,
                             rng=streams["gyro"])
        ticks = to_ticks(t_g, base_rate_hz)
        g_keep = ticks < n
        kwargs.update(gyro_tick=ticks[g_keep], gyro_time_s=t_g[g_keep],
                      gyro_rate_arcsec_per_s=np.ascontiguousarray(gyro.rate_arcsec_per_s[g_keep]),
                      gyro_dt_s=dt_g[g_keep],
                      gyro_bias_arcsec_per_s=np.ascontiguousarray(gyro.bias_arcsec_per_s[g_keep]))
    return SensorInputs(**kwargs)
