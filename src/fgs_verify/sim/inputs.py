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

What does not depend on the seed (the gyro sample grid on the ticks, the gyro noise scales) is
a :class:`SensorTiming`, made once per scenario; per seed, compiled loops interpolate the
disturbance at the gyro times (``np.interp``'s formula and bits) and add the gyro errors.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ..seeds import RandomStreams
from ..sensors.gyro import GyroNoise, gyro_times_s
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


@dataclass(frozen=True)
class SensorTiming:
    """The seed-independent gyro grid of a run of ``n_ticks`` ticks: all samples at
    ``time_s`` (K,) (``j / rate_hz``) with intervals ``dt_s`` (K,) (the first is 0) and
    ``noise`` scales; the samples the kernel sees (``keep``: first tick ``tick`` < n_ticks,
    None when all are)."""

    n_ticks: int
    time_s: np.ndarray
    dt_s: np.ndarray
    tick: np.ndarray
    keep: np.ndarray | None
    noise: GyroNoise


def sensor_timing(sensors: SensorsSpec, n_ticks: int, base_rate_hz: int) -> SensorTiming:
    """The :class:`SensorTiming` of ``n_ticks`` ticks at ``base_rate_hz``."""
    t_g = gyro_times_s(sensors.gyro, (n_ticks - 1) / base_rate_hz)
    if t_g.shape[0] < 2:
        raise ValueError("the run is shorter than two gyro samples")
    dt_g = np.diff(t_g, prepend=t_g[0])
    ticks = to_ticks(t_g, base_rate_hz)
    keep = ticks < n_ticks
    dt = float((t_g[-1] - t_g[0]) / (t_g.shape[0] - 1))
    return SensorTiming(n_ticks, t_g, dt_g, ticks, None if keep.all() else keep,
                        GyroNoise.of(sensors.gyro, dt))


@njit(cache=True)
def gyro_true_rate(d, rate_hz, t_g, dt_g, out):  # pragma: no cover - compiled
    """``out`` (K, 2): the mean rate over each gyro interval, ``(d(t_j) - d(t_{j-1})) /
    dt_j`` (row 0 = row 1), with ``d(t)`` = ``np.interp(t, arange(N) / rate_hz, d[:, a])``
    (its formula, so its bits) for increasing ``t_g`` (K,), K >= 2."""
    n = d.shape[0]
    k = t_g.shape[0]
    prev0 = 0.0
    prev1 = 0.0
    for i in range(k):
        xv = t_g[i]
        j = min(max(int(xv * rate_hz), 0), n - 1)
        while j > 0 and j / rate_hz > xv:
            j -= 1
        while j < n - 1 and (j + 1) / rate_hz <= xv:
            j += 1
        xj = j / rate_hz
        if xv <= xj or j == n - 1:   # on a tick, before the first or at / after the last
            v0 = d[j, 0]
            v1 = d[j, 1]
        else:
            h = (j + 1) / rate_hz - xj
            v0 = (d[j + 1, 0] - d[j, 0]) / h * (xv - xj) + d[j, 0]
            v1 = (d[j + 1, 1] - d[j, 1]) / h * (xv - xj) + d[j, 1]
        if i > 0:
            out[i, 0] = (v0 - prev0) / dt_g[i]
            out[i, 1] = (v1 - prev1) / dt_g[i]
        prev0 = v0
        prev1 = v1
    out[0, 0] = out[1, 0]
    out[0, 1] = out[1, 1]


def draw_sensor_inputs(sensors: SensorsSpec, disturbance_arcsec: np.ndarray, *,
                       base_rate_hz: int, streams: RandomStreams, with_gyro: bool,
                       timing: SensorTiming | None = None) -> SensorInputs:
    """Sensor events for one run over the ticks of ``disturbance_arcsec`` (N, 2);
    ``timing``: the scenario's :func:`sensor_timing` (made here when None)."""
    from ..sensors import draw_fsc_schedule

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
        tm = timing if timing is not None else sensor_timing(sensors, n, base_rate_hz)
        if tm.n_ticks != n:
            raise ValueError(f"sensor timing is for {tm.n_ticks} ticks, the run has {n}")
        rate = np.empty((tm.time_s.shape[0], 2))
        gyro_true_rate(np.ascontiguousarray(disturbance_arcsec, dtype=np.float64),
                       float(base_rate_hz), tm.time_s, tm.dt_s, rate)
        bias = np.empty_like(rate)
        tm.noise.apply(streams["gyro"], rate, bias)
        if tm.keep is None:
            kwargs.update(gyro_tick=tm.tick, gyro_time_s=tm.time_s, gyro_rate_arcsec_per_s=rate,
                          gyro_dt_s=tm.dt_s, gyro_bias_arcsec_per_s=bias)
        else:
            g = tm.keep
            kwargs.update(gyro_tick=tm.tick[g], gyro_time_s=tm.time_s[g],
                          gyro_rate_arcsec_per_s=np.ascontiguousarray(rate[g]),
                          gyro_dt_s=tm.dt_s[g],
                          gyro_bias_arcsec_per_s=np.ascontiguousarray(bias[g]))
    return SensorInputs(**kwargs)
