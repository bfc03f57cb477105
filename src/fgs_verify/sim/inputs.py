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

What does not depend on the seed (the gyro sample grid on the ticks, where each sample falls
between the ticks, the gyro noise scales) is a :class:`SensorTiming`, made once per scenario
(and its ticks checked once); per seed, the disturbance is interpolated at the gyro times
(``np.interp``'s formula and bits) while it is evaluated (:attr:`Disturbance.at_gyro_arcsec`,
or here for replayed telemetry), and one compiled loop differences it into the true rates and
adds the gyro errors.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from ..disturbance.spline import interpolate_points
from ..seeds import RandomStreams
from ..sensors.gyro import GyroNoise, gyro_times_s
from ..spec.sensors import SensorsSpec
from .loop import SensorInputs, check_gyro_ticks

if TYPE_CHECKING:
    from ..disturbance.jitter import JitterSeries

_TICK_EPS = 1e-9  # a time within 1e-9 tick of a tick lands on it


def to_ticks(t_s: np.ndarray, rate_hz: int) -> np.ndarray:
    """First tick index at or after each time ``t_s`` (int64)."""
    return np.ceil(np.asarray(t_s, dtype=float) * rate_hz - _TICK_EPS).astype(np.int64)


def frame_ticks(start_s: np.ndarray, end_s: np.ndarray, delivery_s: np.ndarray,
                rate_hz: int, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The FSC frames (M,) on the ticks (:func:`to_ticks`): exposure start, end (>= start +
    1) and delivery (>= end) ticks of the frames delivered before tick ``n`` (a prefix: the
    deliveries are non-decreasing), int64."""
    start = to_ticks(start_s, rate_hz)
    end = np.maximum(to_ticks(end_s, rate_hz), start + 1)
    deliv = np.maximum(to_ticks(delivery_s, rate_hz), end)
    m = int(np.searchsorted(deliv, n, side="left"))
    return start[:m], end[:m], deliv[:m]


@dataclass(frozen=True)
class Disturbance:
    """The FGS-off star motion on the tick grid: ``focal_plane_arcsec`` (N, 2) arcsec;
    ``elevation_deg`` (None: replayed telemetry); ``source`` "synthetic" or the telemetry
    path; ``jitter`` the synthetic realisation (None: replayed telemetry, which has no field
    rotation)."""

    focal_plane_arcsec: np.ndarray
    elevation_deg: float | None
    source: str
    jitter: JitterSeries | None = None
    #: (K, 2) ``focal_plane_arcsec`` at the gyro times of the plan's :class:`SensorTiming`
    #: (``np.interp``), when it was drawn with them (else None)
    at_gyro_arcsec: np.ndarray | None = None

    @property
    def field_rotation_arcsec(self) -> np.ndarray | None:
        """(N,) rotation about the boresight, arcsec (evaluated on first access), or None."""
        return None if self.jitter is None else self.jitter.field_rotation_arcsec

    def field_rotation_std_arcsec(self, start_tick: int) -> float:
        """``np.std(field_rotation_arcsec[start_tick:])`` (same bits), arcsec; NaN without
        a field rotation."""
        if self.jitter is None:
            return float("nan")
        return self.jitter.field_rotation_std_arcsec(start_tick)


@dataclass(frozen=True)
class SensorTiming:
    """The seed-independent gyro grid of a run of ``n_ticks`` ticks: all samples at
    ``time_s`` (K,) (``j / rate_hz``) with intervals ``dt_s`` (K,) (the first is 0) and
    ``noise`` scales; the samples the kernel sees (``keep``: first tick ``tick`` < n_ticks,
    None when all are); ``interp``: where each sample falls between the ticks
    (:func:`interpolation_grid`)."""

    n_ticks: int
    time_s: np.ndarray
    dt_s: np.ndarray
    tick: np.ndarray
    keep: np.ndarray | None
    noise: GyroNoise
    interp: tuple[np.ndarray, np.ndarray, np.ndarray]

    def __post_init__(self) -> None:
        check_gyro_ticks(self.tick)   # once here, not by every run's SensorInputs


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
                        GyroNoise.of(sensors.gyro, dt),
                        interpolation_grid(n_ticks, float(base_rate_hz), t_g))


def interpolation_grid(n: int, rate_hz: float, t_s: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the increasing times ``t_s`` (K,) fall on the ticks ``arange(n) / rate_hz``,
    as ``np.interp`` finds and weighs them: ``(j (K,) int64`` the tick at or before,
    ``h (K,)`` the tick spacing there, s (0: the value is the tick's own: on a tick, before
    the first or at / after the last), ``dx (K,)`` the time past tick j, s). Once per
    scenario (vectorised numpy)."""
    t = np.ascontiguousarray(t_s, dtype=np.float64)
    j = np.clip((t * rate_hz).astype(np.int64), 0, n - 1)
    while True:   # the tick times are j / rate_hz: step j until j / rate <= t < (j+1) / rate
        down = (j > 0) & (j / rate_hz > t)
        up = (j < n - 1) & ((j + 1) / rate_hz <= t)
        if not (down.any() or up.any()):
            break
        j = j - down + up
    xj = j / rate_hz
    own = (t <= xj) | (j == n - 1)
    h = np.where(own, 0.0, (j + 1) / rate_hz - xj)
    dx = np.where(own, 0.0, t - xj)
    return j, h, dx


@njit(cache=True)
def interval_rates(v, dt_s, out):  # pragma: no cover - compiled
    """``out`` (K, 2) = ``(v[i] - v[i - 1]) / dt_s[i]`` for the values ``v`` (K, 2) at the
    gyro times (``np.diff(v, axis=0) / dt_s[1:, None]``), row 0 = row 1, K >= 2."""
    for i in range(1, v.shape[0]):
        out[i, 0] = (v[i, 0] - v[i - 1, 0]) / dt_s[i]
        out[i, 1] = (v[i, 1] - v[i - 1, 1]) / dt_s[i]
    out[0, 0] = out[1, 0]
    out[0, 1] = out[1, 1]


def gyro_true_rate(d: np.ndarray, rate_hz: float, t_g: np.ndarray, dt_g: np.ndarray,
                   out: np.ndarray, grid: tuple | None = None) -> None:
    """``out`` (K, 2): the mean rate over each gyro interval, ``(d(t_j) - d(t_{j-1})) /
    dt_j`` (row 0 = row 1), with ``d(t)`` = ``np.interp(t, arange(N) / rate_hz, d[:, a])``
    (its formula, so its bits) for increasing ``t_g`` (K,), K >= 2; ``d`` (N, 2);
    ``grid``: :func:`interpolation_grid` of ``t_g`` (made here when None)."""
    j, h, dx = grid if grid is not None else interpolation_grid(d.shape[0], float(rate_hz), t_g)
    at = np.empty_like(out)
    interpolate_points(d, j, h, dx, at, 0, d.shape[0])
    interval_rates(at, dt_g, out)


def draw_sensor_inputs(sensors: SensorsSpec, disturbance_arcsec: np.ndarray, *,
                       base_rate_hz: int, streams: RandomStreams, with_gyro: bool,
                       timing: SensorTiming | None = None,
                       at_gyro_arcsec: np.ndarray | None = None) -> SensorInputs:
    """Sensor events for one run over the ticks of ``disturbance_arcsec`` (N, 2);
    ``timing``: the scenario's :func:`sensor_timing` (made here when None);
    ``at_gyro_arcsec`` (K, 2): the disturbance at ``timing``'s gyro times, ``np.interp`` of
    ``disturbance_arcsec`` (:attr:`Disturbance.at_gyro_arcsec`; interpolated here when
    None). The ``gyro`` stream is used up (``last_use`` of
    :meth:`~fgs_verify.sensors.gyro.GyroNoise.apply_to_angles`: its state afterwards is not
    where the gyro's full draw count would leave it)."""
    from ..sensors import draw_fsc_schedule

    n = disturbance_arcsec.shape[0]
    duration_s = (n - 1) / base_rate_hz
    sched = draw_fsc_schedule(sensors.fsc, duration_s=duration_s,
                              rng=streams["fsc_schedule"], noise_rng=streams["fsc_noise"])
    start, end, deliv = frame_ticks(sched.exposure_start_s, sched.exposure_end_s,
                                    sched.delivery_s, base_rate_hz, n)
    m = start.shape[0]
    kwargs: dict = dict(frame_start=start, frame_end=end, frame_delivery=deliv,
                        frame_noise_arcsec=np.ascontiguousarray(sched.noise_arcsec[:, :m]),
                        quantum_arcsec=float(sensors.fsc.quantum_arcsec))
    if with_gyro:
        tm = timing if timing is not None else sensor_timing(sensors, n, base_rate_hz)
        if tm.n_ticks != n:
            raise ValueError(f"sensor timing is for {tm.n_ticks} ticks, the run has {n}")
        at = at_gyro_arcsec
        if at is None:
            at = np.empty((tm.time_s.shape[0], 2))
            interpolate_points(np.ascontiguousarray(disturbance_arcsec, dtype=np.float64),
                               *tm.interp, at, 0, n)
        elif at.shape != (tm.time_s.shape[0], 2):
            raise ValueError(f"at_gyro_arcsec has shape {at.shape}, the gyro grid "
                             f"({tm.time_s.shape[0]}, 2)")
        rate = np.empty_like(at)
        bias = np.empty_like(at)
        tm.noise.apply_to_angles(streams["gyro"], at, tm.dt_s, rate, bias, last_use=True)
        if tm.keep is None:
            kwargs.update(gyro_tick=tm.tick, gyro_time_s=tm.time_s, gyro_rate_arcsec_per_s=rate,
                          gyro_dt_s=tm.dt_s, gyro_bias_arcsec_per_s=bias)
        else:
            g = tm.keep
            kwargs.update(gyro_tick=tm.tick[g], gyro_time_s=tm.time_s[g],
                          gyro_rate_arcsec_per_s=np.ascontiguousarray(rate[g]),
                          gyro_dt_s=tm.dt_s[g],
                          gyro_bias_arcsec_per_s=np.ascontiguousarray(bias[g]))
    return SensorInputs(**kwargs, gyro_ticks_checked=with_gyro)
