"""Pointing indices of one simulated run, for the verification runner.

:func:`sim_index_values` takes a ``SimResult`` (duck-typed: ``metrics``, ``signals``,
``time_s``, ``settle_s``, ``base_rate_hz``) and returns the per-window values of an index
over its exposure window ``[settle_s, duration_s]``.

**Fast path**: the kernel already accumulates the residual's mean and std over the exposure
window (``residual_mean_mas_*``, ``residual_std_mas_*``). When the index is RPE or MPE on
the performance error and the window *is* the exposure (the same ``round(Δt f_s) + 1``
samples, one window), those metrics are the answer: no stored signals, no pass over the
data. This is the case of the shipped 310 s requirements. Every other window needs the run
made with ``store_signals=True``.
"""

from __future__ import annotations

import numpy as np

from ..units import MAS_PER_ARCSEC
from .indices import AXES, IndexValues, evaluate_index, formula_of, is_knowledge
from .series import from_result
from .windows import PointingError, WindowSpec, window_length


def exposure_samples(result) -> int | None:
    """Samples in the run's exposure window, from its ``exposure_window_s`` metric."""
    m = getattr(result, "metrics", {}) or {}
    if "exposure_window_s" not in m:
        return None
    return round(float(m["exposure_window_s"]) * float(result.base_rate_hz)) + 1


def _fast(result, index: str, spec: WindowSpec, axes) -> IndexValues | None:
    kind = formula_of(index)
    if is_knowledge(index) or kind not in ("RPE", "MPE"):
        return None
    n = exposure_samples(result)
    if n is None or window_length(result.base_rate_hz, spec.window_s) != n:
        return None
    stem = "residual_std_mas" if kind == "RPE" else "residual_mean_mas"
    try:
        v = np.array([[result.metrics[f"{stem}_x"], result.metrics[f"{stem}_y"]]],
                     dtype=float) / MAS_PER_ARCSEC
    except KeyError:
        return None
    v = np.abs(v)
    x, y = v[:, 0], v[:, 1]
    values = {"x": x, "y": y, "radial": np.sqrt(x * x + y * y), "both-max": np.maximum(x, y)}
    return IndexValues(index, {a: values[a] for a in axes}, np.array([float(result.settle_s)]),
                       spec.window_s)


def sim_index_values(result, index: str, spec: WindowSpec, *,
                     separation_s: float | None = None, axes=AXES) -> IndexValues:
    """Per-window values of ``index`` over ``result``'s exposure window, in arcsec;
    knowledge indices on ``estimate - residual``. Window start times are on the run's time
    axis (s). Uses the kernel's exposure statistics when the window is the exposure (module
    docstring); otherwise the run must carry its signals."""
    axes = tuple(axes)
    fast = _fast(result, index, spec, axes)
    if fast is not None:
        return fast
    series = from_result(result, error="knowledge" if is_knowledge(index) else "performance")
    iv = evaluate_index(index, series.e_arcsec, series.rate_hz, spec,
                        separation_s=separation_s, axes=axes)
    if iv.n_windows == 0:
        raise PointingError(f"{index}: no window fits the exposure")
    return IndexValues(iv.index, iv.values, iv.start_s + float(series.t_s[0]), iv.window_s,
                       iv.dropped)
