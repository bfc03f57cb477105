"""Evaluation windows over an error time series, and each window's mean and std.

Discretisation (fixed here because ECSS-E-ST-60-10C's RPE note 2 leaves the relation between
``t`` and ``Δt`` open):

* A window of duration ``Δt`` starting at ``t`` covers the **closed** interval
  ``[t, t + Δt]``. On a uniform grid of rate ``f_s`` it holds ``L = round(Δt f_s) + 1``
  samples, so a 310 s window over a 310 s exposure sampled at 1 kHz holds all 310 001
  samples, exactly the simulator's exposure-window statistics (``residual_std_mas_*``).
* Only windows **fully contained** in the data are used; a window longer than the data is a
  :class:`WindowError` (exit 2 from the CLI).
* ``placement="disjoint"``: windows tile the data from its first sample with step ``Δt``
  (``L - 1`` samples), so consecutive windows share only their common boundary sample (a set
  of measure zero in continuous time): 31 windows of 10 s in a 310 s exposure.
* ``placement="sliding"``: windows start every ``step_s`` (rounded to whole samples, at least
  one). The default step is **one sample**, i.e. every fully contained window, the discrete
  form of ECSS "any window within the observation"; a coarser step samples that set.
* Statistics are **unweighted** over the window's samples: ``mean`` is the sample mean and
  ``std`` the population std (divide by the number of samples) about the window mean, i.e.
  the RMS RPE of the window (Pittelkau's "jitter").

**Irregular sample times** (FSC frames at 10-20 Hz with jittered times): windows are placed
in time on the actual samples: window ``j`` starts at ``t_j`` (disjoint: ``t_0 + jΔt``;
sliding: every sample time, or ``t_0 + j step``) and holds the samples with
``t_j <= t_i <= t_j + Δt`` (found by ``searchsorted``), each weighted equally. Unweighted is
chosen because frame times are independent of the pointing error, so the sample mean is an
unbiased estimate of the time average; duration weights would only reweight neighbouring
frames. Windows with fewer than two samples (data gaps) are dropped and counted.

Moments come from compiled single passes (:mod:`._kernels`): direct sums per window (about
the window's first sample) for windows that do not overlap much or are short, blocked and
compensated prefix sums for overlapping sliding windows; both are exact (to rounding) for
any window length, with no Python loop over windows.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..errors import FgsVerifyError

Placement = Literal["sliding", "disjoint"]
PLACEMENTS = ("sliding", "disjoint")


#: Windows this short always use the direct sums (see :func:`moments_of`).
DIRECT_MAX_SAMPLES = 256


class PointingError(FgsVerifyError, ValueError):
    """Invalid input to a pointing computation (the CLI exits 2 with the message)."""

    exit_code = 2


class WindowError(PointingError):
    """A window that does not fit the data (too long, shorter than a sample, bad step)."""


@dataclass(frozen=True)
class WindowSpec:
    """How windows are placed: ``window_s`` (Δt, s, > 0); ``placement``; ``step_s`` (s,
    sliding only; None = one sample)."""

    window_s: float
    placement: Placement = "disjoint"
    step_s: float | None = None

    def __post_init__(self) -> None:
        if not (np.isfinite(self.window_s) and self.window_s > 0):
            raise WindowError(f"window_s must be a positive number of seconds, got "
                              f"{self.window_s!r}")
        if self.placement not in PLACEMENTS:
            raise WindowError(f"placement must be one of {', '.join(PLACEMENTS)}, got "
                              f"{self.placement!r}")
        if self.step_s is not None:
            if self.placement != "sliding":
                raise WindowError("step_s applies to sliding windows only (disjoint windows "
                                  "step by window_s)")
            if not (np.isfinite(self.step_s) and self.step_s > 0):
                raise WindowError(f"step_s must be a positive number of seconds, got "
                                  f"{self.step_s!r}")

    def describe(self) -> str:
        if self.placement == "disjoint":
            return f"disjoint {self.window_s:g} s windows"
        step = "one sample" if self.step_s is None else f"{self.step_s:g} s"
        return f"sliding {self.window_s:g} s windows, step {step}"


@dataclass(frozen=True)
class WindowSet:
    """Windows as sample index ranges: window ``j`` is ``e[lo[j]:hi[j]]`` (``hi``
    exclusive), starting at time ``start_s[j]`` (s, on the data's time axis). ``dropped``:
    windows left out for holding fewer than two samples (irregular data only)."""

    lo: np.ndarray
    hi: np.ndarray
    start_s: np.ndarray
    window_s: float
    dropped: int = 0

    @property
    def count(self) -> int:
        return int(self.lo.shape[0])


@dataclass(frozen=True)
class WindowMoments:
    """Per-window ``mean`` (J, 2) and population ``std`` (J, 2) about the window mean, in
    the unit of the series; ``windows`` says where each window lies."""

    mean: np.ndarray
    std: np.ndarray
    windows: WindowSet


def window_length(rate_hz: float, window_s: float) -> int:
    """Samples in a closed window of ``window_s`` at ``rate_hz``: ``round(Δt f_s) + 1``."""
    return round(window_s * rate_hz) + 1


def check_rate(rate_hz) -> float:
    """``rate_hz`` as a float; :class:`WindowError` unless it is a positive number."""
    if rate_hz is None or not (np.isfinite(rate_hz) and rate_hz > 0):
        raise WindowError(f"rate_hz must be a positive sample rate, got {rate_hz!r}")
    return float(rate_hz)


def window_starts(n_samples: int, rate_hz: float, spec: WindowSpec) -> tuple[np.ndarray, int]:
    """Start indices (J,) of the windows on a uniform grid and their length ``L`` (samples).

    See the module docstring for the placement rules. Raises :class:`WindowError` when no
    window fits (the window is longer than the data) or the window or step is shorter than
    one sample interval.
    """
    rate = check_rate(rate_hz)
    n = int(n_samples)
    L = window_length(rate, spec.window_s)
    if L < 2:
        raise WindowError(f"window_s = {spec.window_s:g} s is shorter than one sample "
                          f"interval ({1.0 / rate:g} s at {rate:g} Hz)")
    if L > n:
        have = max(n - 1, 0) / rate
        raise WindowError(f"window_s = {spec.window_s:g} s is longer than the data "
                          f"({have:g} s, {n} samples at {rate:g} Hz)")
    if spec.placement == "disjoint":
        step = L - 1
    elif spec.step_s is None:
        step = 1
    else:
        step = round(spec.step_s * rate)
        if step < 1:
            raise WindowError(f"step_s = {spec.step_s:g} s is shorter than one sample "
                              f"interval ({1.0 / rate:g} s)")
    return np.arange(0, n - L + 1, step, dtype=np.int64), L


def uniform_windows(n_samples: int, rate_hz: float, spec: WindowSpec) -> WindowSet:
    """:func:`window_starts` as a :class:`WindowSet` (time 0 at the first sample)."""
    starts, L = window_starts(n_samples, rate_hz, spec)
    return WindowSet(starts, starts + L, starts / float(rate_hz), spec.window_s)


def _check_times(t_s) -> np.ndarray:
    t = np.asarray(t_s, dtype=float)
    if t.ndim != 1 or t.shape[0] < 2:
        raise WindowError(f"need at least two sample times, got shape {t.shape}")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise WindowError("sample times must be finite and strictly increasing")
    return t


def _tolerance_s(t: np.ndarray) -> float:
    """Slack for time comparisons: a millionth of the median sample interval."""
    return 1e-6 * float(np.median(np.diff(t)))


def _timed_starts(t: np.ndarray, spec: WindowSpec, extra_s: float) -> np.ndarray:
    """Window start times on ``t`` such that ``[s, s + extra_s + Δt]`` lies in the data."""
    dt = spec.window_s
    tol = _tolerance_s(t)
    span = float(t[-1] - t[0])
    if dt + extra_s > span + tol:
        what = f" plus the separation {extra_s:g} s" if extra_s else ""
        raise WindowError(f"window_s = {dt:g} s{what} is longer than the data ({span:g} s, "
                          f"{t.shape[0]} samples)")
    last = t[-1] - dt - extra_s + tol
    if spec.placement == "disjoint":
        return t[0] + dt * np.arange(int(np.floor((last - t[0]) / dt)) + 1)
    if spec.step_s is None:
        return t[t <= last]
    return t[0] + spec.step_s * np.arange(int(np.floor((last - t[0]) / spec.step_s)) + 1)


def _timed_bounds(t: np.ndarray, starts: np.ndarray, dt: float) -> tuple[np.ndarray, ...]:
    tol = _tolerance_s(t)
    lo = np.searchsorted(t, starts - tol, side="left").astype(np.int64)
    hi = np.searchsorted(t, starts + dt + tol, side="right").astype(np.int64)
    return lo, hi


def timed_windows(t_s: np.ndarray, spec: WindowSpec) -> WindowSet:
    """Windows in time on irregular sample times ``t_s`` (n,) strictly increasing, s.

    Window ``j`` holds the samples in ``[s_j, s_j + Δt]`` with ``s_j`` as in the module
    docstring. Windows with fewer than two samples are dropped (counted in ``dropped``).
    """
    t = _check_times(t_s)
    starts = _timed_starts(t, spec, 0.0)
    lo, hi = _timed_bounds(t, starts, spec.window_s)
    ok = hi - lo >= 2
    return WindowSet(lo[ok], hi[ok], starts[ok], spec.window_s, int(np.count_nonzero(~ok)))


def make_windows(n_samples: int, rate_hz: float | None, spec: WindowSpec, *,
                 t_s: np.ndarray | None = None) -> WindowSet:
    """Uniform windows at ``rate_hz`` (``t_s`` None) or windows in time on ``t_s`` (n,)."""
    if t_s is None:
        return uniform_windows(n_samples, check_rate(rate_hz), spec)
    if np.asarray(t_s).shape != (n_samples,):
        raise WindowError(f"t_s has shape {np.asarray(t_s).shape}, the series "
                          f"{n_samples} samples")
    return timed_windows(t_s, spec)


def window_pairs(n_samples: int, rate_hz: float | None, spec: WindowSpec, separation_s: float,
                 *, t_s: np.ndarray | None = None) -> tuple[WindowSet, WindowSet]:
    """Aligned window pairs for PDE: ``first[j]`` as placed by ``spec``, ``second[j]`` the
    same window ``separation_s`` later (start to start); only pairs whose second window lies
    in the data (uniform: the separation rounded to whole samples)."""
    if not (np.isfinite(separation_s) and separation_s > 0):
        raise WindowError(f"separation_s must be a positive number of seconds, got "
                          f"{separation_s!r}")
    if t_s is None:
        rate = check_rate(rate_hz)
        sep = round(separation_s * rate)
        L = window_length(rate, spec.window_s)
        if L + sep > n_samples:
            raise WindowError(f"window_s = {spec.window_s:g} s plus the separation "
                              f"{separation_s:g} s is longer than the data "
                              f"({max(n_samples - 1, 0) / rate:g} s)")
        first = uniform_windows(n_samples, rate, spec)
        keep = first.hi + sep <= n_samples
        a = WindowSet(first.lo[keep], first.hi[keep], first.start_s[keep], spec.window_s)
        b = WindowSet(a.lo + sep, a.hi + sep, a.start_s + sep / rate, spec.window_s)
        return a, b
    t = _check_times(t_s)
    if t.shape[0] != n_samples:
        raise WindowError(f"t_s has {t.shape[0]} samples, the series {n_samples}")
    starts = _timed_starts(t, spec, float(separation_s))
    lo1, hi1 = _timed_bounds(t, starts, spec.window_s)
    lo2, hi2 = _timed_bounds(t, starts + separation_s, spec.window_s)
    ok = (hi1 - lo1 >= 2) & (hi2 - lo2 >= 2)
    dropped = int(np.count_nonzero(~ok))
    return (WindowSet(lo1[ok], hi1[ok], starts[ok], spec.window_s, dropped),
            WindowSet(lo2[ok], hi2[ok], starts[ok] + separation_s, spec.window_s, dropped))


NOT_FINITE = "the error series contains NaN or infinite values"


def as_series(e, *, check_finite: bool = True) -> np.ndarray:
    """``e`` as a C-contiguous float64 (n, 2) array; :class:`PointingError` otherwise.
    ``check_finite=False`` leaves the NaN / inf check to the caller (who checks its
    results instead, saving a pass over the data)."""
    arr = np.ascontiguousarray(e, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise PointingError(f"the error series must have shape (n, 2) (x, y), got {arr.shape}")
    if check_finite and not np.all(np.isfinite(arr)):
        raise PointingError(NOT_FINITE)
    return arr


def moments_of(e: np.ndarray, windows: WindowSet) -> WindowMoments:
    """Mean and std of ``e`` (n, 2) over ``windows`` (compiled; see the module docstring)."""
    from . import _kernels

    arr = as_series(e, check_finite=False)
    J = windows.count
    mean = np.empty((J, 2))
    std = np.empty((J, 2))
    if J:
        lengths = windows.hi - windows.lo
        # direct when the windows barely overlap or are short (there prefix sums would
        # lose the small windowed variance to the rounding of the running sums)
        direct = (int(np.sum(lengths)) <= 2 * arr.shape[0]
                  or int(lengths.min()) <= DIRECT_MAX_SAMPLES)
        fn = _kernels.window_stats_direct if direct else _kernels.window_stats_sweep
        fn(arr, np.ascontiguousarray(windows.lo), np.ascontiguousarray(windows.hi), mean, std)
        # a NaN / inf sample makes its window's mean non-finite (the sweep: every later one)
        if not np.all(np.isfinite(mean)):
            raise PointingError(NOT_FINITE)
    return WindowMoments(mean, std, windows)


def moments_numpy(e: np.ndarray, windows: WindowSet) -> WindowMoments:
    """Same as :func:`moments_of` with numpy ``cumsum`` prefix sums (shifted by the series
    mean, not compensated): the vectorised reference the benchmark compares against."""
    arr = as_series(e)
    shift = arr.mean(axis=0)
    d = arr - shift
    s1 = np.concatenate([np.zeros((1, 2)), np.cumsum(d, axis=0)])
    s2 = np.concatenate([np.zeros((1, 2)), np.cumsum(d * d, axis=0)])
    m = (windows.hi - windows.lo)[:, None].astype(float)
    mu = (s1[windows.hi] - s1[windows.lo]) / m
    var = np.maximum((s2[windows.hi] - s2[windows.lo]) / m - mu * mu, 0.0)
    return WindowMoments(mu + shift, np.sqrt(var), windows)


def window_moments(e: np.ndarray, rate_hz: float | None, spec: WindowSpec, *,
                   t_s: np.ndarray | None = None) -> WindowMoments:
    """Per-window mean (J, 2) and population std (J, 2) of ``e`` (n, 2).

    Uniform samples at ``rate_hz`` (time 0 = first sample), or, with ``t_s`` (n,), windows
    in time on the actual sample times (``rate_hz`` then unused). See the module docstring.
    """
    arr = as_series(e)
    return moments_of(arr, make_windows(arr.shape[0], rate_hz, spec, t_s=t_s))
