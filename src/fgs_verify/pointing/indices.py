"""ECSS pointing error indices on an error time series, per window.

The indices of ECSS-E-ST-60-10C (glossary) and ESSB-HB-E-003, on ``e`` (n, 2) (x, y) in any
angle unit (the result is in the same unit):

* **APE** absolute performance error: ``|e(t)|`` per sample (a "window" per sample);
* **MPE** mean performance error: ``|mean of e over the window|``;
* **RPE** relative performance error, ``e(t) - mean over the window``; per window its RMS,
  i.e. the windowed population std (:mod:`.windows`);
* **PDE** performance drift error: ``|mean(W at s + sep) - mean(W at s)|``, two windows
  ``separation_s`` apart start to start (default: one window length, adjacent windows);
* the **knowledge** counterparts AKE, MKE, RKE, KDE: the same formulas applied to the
  knowledge (estimation) error; the caller passes that series instead.

Axes: ``x``, ``y`` (absolute value per axis), ``radial`` (the 2-D magnitude: for RPE
``sqrt(σx² + σy²)``, for APE / MPE / PDE the length of the vector), ``both-max`` (the larger
of the two per-axis magnitudes, i.e. "in both axes").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .windows import (NOT_FINITE, PointingError, WindowSpec, as_series, check_rate, make_windows,
                      moments_of, window_pairs)

INDICES = ("APE", "MPE", "RPE", "PDE", "AKE", "MKE", "RKE", "KDE")
#: Knowledge index -> the performance index with the same formula.
KNOWLEDGE = {"AKE": "APE", "MKE": "MPE", "RKE": "RPE", "KDE": "PDE"}
AXES = ("x", "y", "radial", "both-max")

DESCRIPTIONS = {
    "APE": "absolute error |e| per sample",
    "MPE": "|mean of e over the window|",
    "RPE": "RMS of e about its window mean (windowed std)",
    "PDE": "|difference of two window means separation_s apart|",
}


def formula_of(index: str) -> str:
    """The performance index whose formula ``index`` uses (AKE -> APE, ...)."""
    if index not in INDICES:
        raise PointingError(f"unknown pointing index {index!r}; choose one of "
                            f"{', '.join(INDICES)}")
    return KNOWLEDGE.get(index, index)


def is_knowledge(index: str) -> bool:
    """True for the knowledge indices (applied to the estimation error)."""
    return formula_of(index) != index


@dataclass(frozen=True)
class IndexValues:
    """Per-window magnitudes of one index: ``values[axis]`` (J,) in the series' unit;
    ``start_s`` (J,) window start times (APE: sample times), s; ``window_s`` (APE: None);
    ``dropped`` windows with fewer than two samples (irregular data)."""

    index: str
    values: dict[str, np.ndarray]
    start_s: np.ndarray
    window_s: float | None
    dropped: int = 0

    @property
    def n_windows(self) -> int:
        return int(self.start_s.shape[0])


def _magnitudes(v: np.ndarray, axes) -> dict:
    """Per-axis magnitudes of (J, 2) ``v``: ``|v_x|``, ``|v_y|``, the vector length, the
    larger of the two (compiled, one pass)."""
    from ._kernels import magnitudes

    rows, finite = magnitudes(np.ascontiguousarray(v, dtype=np.float64),
                              np.array([a in axes for a in AXES]))
    if not finite:
        raise PointingError(NOT_FINITE)
    return {a: rows[AXES.index(a)] for a in axes}


def _check_axes(axes) -> tuple[str, ...]:
    axes = tuple(axes)
    bad = [a for a in axes if a not in AXES]
    if bad or not axes:
        raise PointingError(f"unknown axis {bad[0] if bad else None!r}; choose from "
                            f"{', '.join(AXES)}")
    return axes


def evaluate_index(index: str, e: np.ndarray, rate_hz: float | None, spec: WindowSpec | None,
                   *, separation_s: float | None = None, t_s: np.ndarray | None = None,
                   axes=AXES) -> IndexValues:
    """Per-window magnitudes of ``index`` on ``e`` (n, 2).

    Uniform samples at ``rate_hz`` (time 0 = first sample), or irregular ones at ``t_s``
    (n,) s. ``spec`` places the windows (unused by APE/AKE); ``separation_s`` is PDE/KDE's
    start-to-start separation (None: ``spec.window_s``). ``axes``: a subset of :data:`AXES`.
    """
    kind = formula_of(index)
    axes = _check_axes(axes)
    arr = as_series(e, check_finite=False)    # checked on the results (one pass less)
    n = arr.shape[0]
    if kind == "APE":
        start = (np.asarray(t_s, dtype=float) if t_s is not None
                 else np.arange(n) / check_rate(rate_hz))
        return IndexValues(index, _magnitudes(arr, axes), start, None)
    if spec is None:
        raise PointingError(f"{index} needs a window (window_s)")
    if kind == "PDE":
        sep = spec.window_s if separation_s is None else float(separation_s)
        first, second = window_pairs(n, rate_hz, spec, sep, t_s=t_s)
        diff = moments_of(arr, second).mean - moments_of(arr, first).mean
        return IndexValues(index, _magnitudes(diff, axes), first.start_s, spec.window_s,
                           first.dropped)
    windows = make_windows(n, rate_hz, spec, t_s=t_s)
    mom = moments_of(arr, windows)
    if kind == "MPE":
        vals = _magnitudes(mom.mean, axes)
    else:
        vals = _magnitudes(mom.std, axes)     # radial: sqrt(σx² + σy²), the vector length
    return IndexValues(index, vals, windows.start_s, spec.window_s, windows.dropped)


def index_values(index: str, e: np.ndarray, rate_hz: float | None, spec: WindowSpec | None,
                 *, separation_s: float | None = None, t_s: np.ndarray | None = None,
                 axes=AXES) -> dict[str, np.ndarray]:
    """``{axis: per-window magnitudes (J,)}`` of ``index``; see :func:`evaluate_index`."""
    return evaluate_index(index, e, rate_hz, spec, separation_s=separation_s, t_s=t_s,
                          axes=axes).values


def summarize(values: np.ndarray) -> dict:
    """``n_windows, mean, p50, p95, p99, max`` of per-window magnitudes (percentiles by
    linear interpolation between order statistics, numpy's default)."""
    v = np.asarray(values, dtype=float).ravel()
    if v.size == 0:
        raise PointingError("no windows to summarise")
    p50, p95, p99 = np.percentile(v, [50.0, 95.0, 99.0])
    return {"n_windows": int(v.size), "mean": float(np.mean(v)), "p50": float(p50),
            "p95": float(p95), "p99": float(p99), "max": float(np.max(v))}
