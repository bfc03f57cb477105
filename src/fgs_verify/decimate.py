"""Fewer points for a plotted line without changing what it looks like: the min-max envelope.

A line of 300 000 samples drawn into an axes 1 000 pixels wide paints, in each pixel column,
the vertical span between the lowest and the highest sample falling into it. Keeping, for
each of ``n_bins`` consecutive runs of samples, only its lowest and its highest sample (in
time order) paints the same spans, so the plot is unchanged while the line has at most
``2 n_bins + 2`` points. A plain stride (every k-th sample) would drop the peaks instead.
"""

from __future__ import annotations

import numpy as np


def envelope_indices(values, max_points: int) -> np.ndarray:
    """Indices (sorted, unique) of the samples of ``values`` (N,) to keep for plotting.

    ``N <= max_points``: all of them. Otherwise the samples are split into
    ``(max_points - 2) // 2`` bins of consecutive indices (sizes differing by at most one)
    and each bin keeps the first occurrence of its minimum and of its maximum; NaN samples
    are ignored for the extremes, but a bin holding a NaN also keeps its first NaN so that a
    gap in the line stays a gap. The first and last samples are always kept.
    """
    y = np.asarray(values, dtype=float)
    if y.ndim != 1:
        raise ValueError(f"values must be one-dimensional, got shape {y.shape}")
    n = y.shape[0]
    if max_points < 4:
        raise ValueError(f"max_points must be at least 4, got {max_points}")
    if n <= max_points:
        return np.arange(n)
    n_bins = (max_points - 2) // 2
    starts = (np.arange(n_bins, dtype=np.int64) * n) // n_bins   # every bin has >= 2
    counts = np.diff(np.append(starts, n))
    idx = np.arange(n)
    nan = np.isnan(y)
    lo = np.where(nan, np.inf, y)
    hi = np.where(nan, -np.inf, y)

    def first_where(mask: np.ndarray) -> np.ndarray:
        return np.minimum.reduceat(np.where(mask, idx, n), starts)

    bin_lo = np.repeat(np.minimum.reduceat(lo, starts), counts)
    bin_hi = np.repeat(np.maximum.reduceat(hi, starts), counts)
    keep = [first_where(lo == bin_lo), first_where(hi == bin_hi), first_where(nan),
            np.array([0, n - 1])]
    out = np.unique(np.concatenate(keep))
    return out[out < n]   # bins without a NaN report n ("none")
