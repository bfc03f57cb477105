"""Figures of a pointing index: the per-window statistic against window start time and its
empirical CDF, PNG and SVG. matplotlib (Agg) is imported on first use."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..decimate import envelope_indices
from ..plotting import pyplot, save_figure
from ..units import MAS_PER_ARCSEC
from .indices import DESCRIPTIONS, IndexValues, formula_of

#: Most points drawn per curve; longer series are drawn as their min-max envelope (the same
#: picture, :mod:`fgs_verify.decimate`) and the CDF at this many quantiles.
MAX_POINTS = 4000


def _ecdf(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    s = np.sort(v)
    p = np.arange(1, s.shape[0] + 1) / s.shape[0]
    if s.shape[0] > MAX_POINTS:
        idx = np.unique(np.linspace(0, s.shape[0] - 1, MAX_POINTS).astype(int))
        s, p = s[idx], p[idx]
    return np.concatenate([s[:1], s]), np.concatenate([[0.0], p])


def plot_index(iv: IndexValues, out_dir: str | Path, stem: str, *, title: str = "",
               threshold_arcsec: float | None = None,
               probability: float | None = None) -> list[Path]:
    """``<stem>.png`` and ``.svg`` in ``out_dir``: left, ``iv``'s per-window values (mas)
    vs window start (s); right, their empirical CDF, with the threshold and P_C marked
    when given."""
    plt = pyplot()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    fig, (ax_t, ax_c) = plt.subplots(1, 2, figsize=(11, 4))
    unit = "mas"
    for axis, values in iv.values.items():
        v = np.asarray(values) * MAS_PER_ARCSEC
        keep = envelope_indices(v, MAX_POINTS)
        t, y = iv.start_s[keep], v[keep]
        ax_t.plot(t, y, lw=0.8, label=axis, marker="o" if t.shape[0] <= 60 else None, ms=3)
        s, p = _ecdf(v)
        ax_c.step(s, p, where="post", lw=1.0, label=axis)
    if threshold_arcsec is not None:
        for ax, vertical in ((ax_t, False), (ax_c, True)):
            line = ax.axvline if vertical else ax.axhline
            line(threshold_arcsec * MAS_PER_ARCSEC, color="k", ls="--", lw=0.8,
                 label="threshold")
    if probability is not None:
        ax_c.axhline(probability, color="0.4", ls=":", lw=0.8, label=f"P_C = {probability:g}")
    kind = formula_of(iv.index)
    what = DESCRIPTIONS[kind]
    xlabel = "sample time, s" if iv.window_s is None else "window start, s"
    ax_t.set_xlabel(xlabel)
    ax_t.set_ylabel(f"{iv.index}, {unit}")
    ax_c.set_xlabel(f"{iv.index}, {unit}")
    ax_c.set_ylabel("fraction of windows <= value")
    ax_c.set_ylim(0.0, 1.02)
    for ax in (ax_t, ax_c):
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=8)
    win = "" if iv.window_s is None else f", window {iv.window_s:g} s"
    fig.suptitle(f"{title + ': ' if title else ''}{iv.index} ({what}{win}), "
                 f"{iv.n_windows} windows", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, out, stem)
