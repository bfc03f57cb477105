"""Array-level entry to the kernel: validated inputs in, named output arrays out.

This is the seam the tests use directly (with their own disturbance and sensor arrays);
:mod:`fgs_verify.sim.api` builds the same inputs from a model file.
"""

from __future__ import annotations

from dataclasses import InitVar, dataclass, field

import numpy as np

from ..control.discrete import DiscreteController
from ..errors import SimulationError
from ..estimation.design import EstimatorDesign
from ..plant.fsm import DiscreteFsm
from .kernel import SENSOR_MODES, run_kernel


#: Controller states the kernel holds (controllers with fewer are zero-padded).
MAX_CONTROLLER_STATES = 4


def padded_controller(ac, bc, cc, dc, aw, cm):
    """``(gm (6, 10), aw (4, 2), flags (3,))`` for the kernel.

    With ``D = [De, Dx]``, ``B = [Be, Bx]`` split into error and FSM-state columns and the
    error ``e = ed + C x`` (``ed`` the estimated FGS-off star position, ``cm`` = C (2, 4)),
    ``gm = [[Cc, De, Dx + De C], [Ac, Be, Bx]]``: the command rows act on ``[xc; ed; x]``
    (folding C into them keeps the tick-to-tick dependency chain x -> u -> x short), the
    state rows on ``[xc; e; x]``. The controller state is zero-padded to
    :data:`MAX_CONTROLLER_STATES` (exact: padded states stay 0). ``flags = [n_states,
    command rows use x, state rows use x]`` let the kernel skip zero blocks."""
    n = ac.shape[0]
    dc = np.array(dc, dtype=np.float64)
    dc[:, 2:] += dc[:, :2] @ cm
    if n > MAX_CONTROLLER_STATES:
        raise ValueError(f"controller has {n} states; the kernel holds at most "
                         f"{MAX_CONTROLLER_STATES}")
    m = MAX_CONTROLLER_STATES
    gm = np.zeros((2 + m, m + 6))
    gm[:2, :n] = cc
    gm[:2, m:] = dc
    gm[2:2 + n, :n] = ac
    gm[2:2 + n, m:] = bc
    awp = np.zeros((m, 2))
    awp[:n] = aw
    flags = np.array([n, bool(np.any(dc[:, 2:])), bool(np.any(bc[:, 2:]))], dtype=np.int64)
    return gm, awp, flags



def _increasing(a: np.ndarray, strict: bool = False) -> bool:
    """Whether the 1-D ``a`` is non-decreasing (``strict``: increasing); one comparison
    array, no differences."""
    return bool(np.all(a[1:] > a[:-1]) if strict else np.all(a[1:] >= a[:-1]))


def check_gyro_ticks(tick: np.ndarray) -> None:
    """Raise :class:`SimulationError` unless the gyro ticks (K,) increase strictly."""
    if tick.shape[0] > 1 and not _increasing(tick, strict=True):
        raise SimulationError("gyro ticks must be strictly increasing")


def _i64(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.int64)


def _f64(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


@dataclass(frozen=True)
class SensorInputs:
    """Sensor events on the kernel's tick grid (all drawn before the run).

    ``gyro_tick`` (K,) increasing ticks at which a gyro sample is available (the first tick
    at or after its sample time ``gyro_time_s`` (K,));
    ``gyro_rate_arcsec_per_s`` (K, 2) measured rate (mean over the sample interval, plus
    bias and noise); ``gyro_dt_s`` (K,) sample intervals; ``gyro_bias_arcsec_per_s`` (K, 2)
    the true bias (for consistency checks). Frames: exposure ticks ``[frame_start,
    frame_end)``, delivery tick ``frame_delivery`` (>= frame_end), all (M,) non-decreasing;
    ``frame_noise_arcsec`` (n_cameras, M, 2); ``quantum_arcsec`` the centroid quantum
    (0: none).
    """

    gyro_tick: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    gyro_time_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    gyro_rate_arcsec_per_s: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    gyro_dt_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    gyro_bias_arcsec_per_s: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    frame_start: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    frame_end: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    frame_delivery: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    frame_noise_arcsec: np.ndarray = field(default_factory=lambda: np.zeros((1, 0, 2)))
    quantum_arcsec: float = 0.0
    #: the caller has checked that ``gyro_tick`` increases strictly (the ticks of a
    #: scenario's gyro grid, checked once when it was made, :func:`check_gyro_ticks`)
    gyro_ticks_checked: InitVar[bool] = False

    def __post_init__(self, gyro_ticks_checked: bool) -> None:
        self.check(gyro_ticks=not gyro_ticks_checked)

    def check(self, *, gyro_ticks: bool = True) -> None:
        """Raise :class:`SimulationError` on inconsistent shapes or orderings (run when the
        inputs are made, so once, not on every run of the same inputs; ``gyro_ticks=False``
        skips the order of ``gyro_tick``, already checked)."""
        k = self.gyro_tick.shape[0]
        if (self.gyro_rate_arcsec_per_s.shape != (k, 2) or self.gyro_dt_s.shape != (k,)
                or self.gyro_time_s.shape != (k,)):
            raise SimulationError("gyro arrays disagree in length")
        if gyro_ticks:
            check_gyro_ticks(self.gyro_tick)
        m = self.frame_start.shape[0]
        if (self.frame_end.shape != (m,) or self.frame_delivery.shape != (m,)
                or self.frame_noise_arcsec.shape[1:] != (m, 2)
                or self.frame_noise_arcsec.shape[0] < 1):
            raise SimulationError("FSC frame arrays disagree in length")
        if m and (np.any(self.frame_end <= self.frame_start)
                  or np.any(self.frame_delivery < self.frame_end)):
            raise SimulationError("each FSC frame needs start < end <= delivery (ticks)")
        if m > 1 and not (_increasing(self.frame_start) and _increasing(self.frame_end)
                          and _increasing(self.frame_delivery)):
            raise SimulationError("FSC exposure starts, ends and deliveries must be "
                                  "non-decreasing")


@dataclass(frozen=True)
class LoopOutput:
    """Kernel outputs: ``residual_arcsec`` (N,2) true residual centroid; ``command_rad``
    (N,2) saturated FSM command; ``estimate_arcsec`` (N,2) the controller's error input;
    ``frames_arcsec`` (M,2) FSC centroids as delivered (NaN: never delivered);
    ``estimator_trace`` (K,2,5) [d^, b^, P_dd, P_db, P_bb] after each gyro sample (empty
    unless requested); ``saturated_updates``, ``controller_updates``, ``frames_used``."""

    residual_arcsec: np.ndarray
    command_rad: np.ndarray
    estimate_arcsec: np.ndarray
    frames_arcsec: np.ndarray
    estimator_trace: np.ndarray
    saturated_updates: int
    controller_updates: int
    frames_used: int
    window: WindowStats


@dataclass(frozen=True)
class WindowStats:
    """Residual statistics over the exposure window, accumulated in the kernel (per axis
    (x, y), arcsec): ``mean``, ``std`` (about the mean), ``rms`` (about the target 0),
    ``p2v`` (max - min); ``max_abs_command_rad`` over the whole run; the input disturbance's
    ``input_std_arcsec`` and ``input_rms_arcsec`` over the same window; ``n_ticks``."""

    mean_arcsec: np.ndarray
    std_arcsec: np.ndarray
    rms_arcsec: np.ndarray
    p2v_arcsec: np.ndarray
    max_abs_command_rad: np.ndarray
    input_std_arcsec: np.ndarray
    input_rms_arcsec: np.ndarray
    n_ticks: int

    @classmethod
    def from_sums(cls, win: np.ndarray, n: int) -> WindowStats:
        """From the kernel's shifted sums (see :func:`~fgs_verify.sim.kernel.run_kernel`)."""
        if n <= 0:
            nan = np.full(2, np.nan)
            return cls(nan, nan, nan, nan, win[4].copy(), nan, nan, 0)

        def moments(s, q, ref):
            shift = s / n
            var = np.maximum(q / n - shift**2, 0.0)
            mean = ref + shift
            return mean, np.sqrt(var), np.sqrt(var + mean**2)

        mean, std, rms = moments(win[0], win[1], win[5])
        _, d_std, d_rms = moments(win[6], win[7], win[8])
        return cls(mean, std, rms, win[3] - win[2], win[4].copy(), d_std, d_rms, n)


def run_loop(dfsm: DiscreteFsm, controller: DiscreteController, disturbance_arcsec: np.ndarray,
             *, sensors: str, ticks_per_control: int, inputs: SensorInputs | None = None,
             estimator: EstimatorDesign | None = None,
             record_estimator: bool = False, store: bool = True,
             window_start_tick: int = 0, specialise: bool = True) -> LoopOutput:
    """Run the closed loop on ``disturbance_arcsec`` (N, 2), one row per tick of ``dfsm.dt_s``.

    ``sensors``: "ideal" | "fsc" | "fsc+gyro"; the last two need ``inputs``, fsc+gyro also
    ``estimator``. The controller's period must equal ``ticks_per_control * dfsm.dt_s``.
    ``specialise=False`` runs the kernel's general tick loop (a test seam: same results).
    """
    if sensors not in SENSOR_MODES:
        raise SimulationError(f"unknown sensor mode {sensors!r}; choose one of "
                              f"{', '.join(SENSOR_MODES)}")
    mode = SENSOR_MODES[sensors]
    d = _f64(disturbance_arcsec)
    if d.ndim != 2 or d.shape[1] != 2:
        raise SimulationError(f"disturbance must have shape (N, 2), got {d.shape}")
    if abs(controller.ts_s - ticks_per_control * dfsm.dt_s) > 1e-12 * controller.ts_s:
        raise SimulationError(f"controller period {controller.ts_s} s != {ticks_per_control} "
                              f"ticks of {dfsm.dt_s} s")
    inputs = inputs or SensorInputs()
    if mode != 0 and inputs.frame_start.shape[0] == 0:
        raise SimulationError(f"sensor mode {sensors!r} needs FSC frames")
    if mode == 2 and estimator is None:
        raise SimulationError("sensor mode 'fsc+gyro' needs an estimator design")
    kf = estimator.kernel_params() if estimator else np.zeros(10)
    weighting, delay = estimator.flags if estimator else (0, 0)
    k_gyro = inputs.gyro_tick.shape[0]
    rec = np.zeros((k_gyro if (record_estimator and mode == 2) else 0, 2, 5))
    ac, bc, cc, dc, aw = controller.kernel_arrays()
    res, cmd, est, frames, stats, win = run_kernel(
        _f64(dfsm.ad), _f64(dfsm.bd), _f64(dfsm.c), *padded_controller(ac, bc, cc, dc, aw, dfsm.c),
        int(ticks_per_control), float(controller.u_limit_rad), d, mode,
        _i64(inputs.gyro_tick), _f64(inputs.gyro_time_s), _f64(inputs.gyro_rate_arcsec_per_s),
        _f64(inputs.gyro_dt_s),
        _i64(inputs.frame_start), _i64(inputs.frame_end), _i64(inputs.frame_delivery),
        _f64(inputs.frame_noise_arcsec), float(inputs.quantum_arcsec), kf,
        int(weighting), int(delay), float(dfsm.dt_s), rec, bool(store),
        int(window_start_tick), bool(specialise),
        fsm_delay=(dfsm.bd_prev, dfsm.delay_ticks) if dfsm.delayed else None)
    # the window sums of d cover ticks >= k0 (checking d there, not before the run, keeps a
    # pass over the whole input off the fast path)
    k0 = min(max(int(window_start_tick), 0), d.shape[0])
    if not (np.all(np.isfinite(win[6:8])) and np.isfinite(d[:k0].sum())):
        raise SimulationError("disturbance contains non-finite values")
    if not np.all(np.isfinite(win[:2])) or not np.all(np.isfinite(win[4])):
        raise SimulationError("simulation produced non-finite values (unstable loop?)")
    n_win = d.shape[0] - int(window_start_tick)
    return LoopOutput(res, cmd, est, frames, rec, int(stats[0]), int(stats[1]), int(stats[2]),
                      WindowStats.from_sums(win, n_win))
