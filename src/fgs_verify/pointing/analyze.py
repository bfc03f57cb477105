"""``pointing analyze``: indices of one error series, summarised per axis (JSON-ready)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from .indices import AXES, evaluate_index, is_knowledge, summarize
from .series import ErrorSeries
from .windows import PointingError, WindowSpec


def _sampling(s: ErrorSeries) -> str:
    if s.rate_hz is not None:
        return f"uniform, {s.rate_hz:g} Hz"
    dt = np.diff(s.t_s)
    return (f"irregular, mean {1.0 / float(np.mean(dt)):.4g} Hz (intervals "
            f"{float(dt.min()):.4g} .. {float(dt.max()):.4g} s)")


def analyze_series(series: dict[str, ErrorSeries], *, window_s: float | None,
                   indices: tuple[str, ...], placement: str = "disjoint",
                   step_s: float | None = None, separation_s: float | None = None,
                   axes: tuple[str, ...] = AXES, plot_dir: str | Path | None = None) -> dict:
    """Per index and axis ``{n_windows, mean, p50, p95, p99, max}`` in arcsec.

    ``series["performance"]`` is the error the performance indices use; knowledge indices
    (AKE, MKE, RKE, KDE) use ``series["knowledge"]`` (a :class:`PointingError` when absent).
    ``window_s`` None: one window over the whole performance series. ``plot_dir``: write
    :func:`~fgs_verify.pointing.plots.plot_index` figures there.
    """
    perf = series["performance"]
    if perf.samples < 2:
        raise PointingError(f"{perf.label}: fewer than two samples")
    win = perf.duration_s if window_s is None else float(window_s)
    spec = WindowSpec(win, placement, step_s)
    out_indices: dict[str, dict] = {}
    notes = []
    figures: list[str] = []
    for name in dict.fromkeys(indices):
        kind = "knowledge" if is_knowledge(name) else "performance"
        s = series.get(kind)
        if s is None:
            raise PointingError(f"{name} is a knowledge index: it needs the estimation error, "
                                f"which only a simulation saved with 'fgs-verify simulate "
                                f"--save' carries ({perf.source} has none)")
        iv = evaluate_index(name, s.e_arcsec, s.rate_hz, spec, separation_s=separation_s,
                            t_s=None if s.rate_hz is not None else s.t_s, axes=axes)
        if s.rate_hz is not None:       # uniform windows count from 0: put them on run time
            iv = dataclasses.replace(iv, start_s=iv.start_s + float(s.t_s[0]))
        if iv.n_windows == 0:
            raise PointingError(f"{name}: no window holds two samples or more (gaps in the "
                                f"data longer than the {win:g} s window)")
        if iv.dropped:
            notes.append(f"{name}: {iv.dropped} window(s) with fewer than two samples left "
                         "out (data gaps)")
        out_indices[name] = {a: summarize(v) for a, v in iv.values.items()}
        if plot_dir is not None:
            from .plots import plot_index

            stem = f"pointing_{Path(perf.label.replace(' ', '_')).name}_{name}"
            figures += [str(p) for p in plot_index(iv, plot_dir, stem, title=s.label)]
    if window_s is None:
        notes.append(f"window = the whole series ({win:g} s)")
    if perf.source == "telemetry":
        notes.append("telemetry records no target: the error is the centroid minus its mean "
                     "over the file, so MPE over the whole file is 0 by construction")
    sep = None
    if any(n in ("PDE", "KDE") for n in out_indices):
        sep = win if separation_s is None else float(separation_s)
    return {"source": perf.source, "label": perf.label, "error": perf.error,
            "reference": perf.reference,
            "knowledge_reference": (series["knowledge"].reference
                                    if series.get("knowledge") is not None else None),
            "samples": perf.samples, "duration_s": perf.duration_s,
            "sampling": _sampling(perf), "window_s": win, "placement": placement,
            "step_s": step_s, "separation_s": sep, "windows": spec.describe(),
            "unit": "arcsec", "indices": out_indices, "notes": notes, "figures": figures,
            "metadata": perf.metadata}
