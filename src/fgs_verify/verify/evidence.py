"""Evidence kept from a simulation: a few decimated signals for the report's plots.

Only the first run of each scenario is kept, reduced to at most :data:`MAX_POINTS` samples
and 6 significant digits, so ``results.json`` stays small and deterministic.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .. import units

#: Most samples kept per signal.
MAX_POINTS = 1200
#: Signals kept, by name fragment, in order of preference.
PREFERRED = ("residual", "input", "command")
#: Most signals kept.
MAX_SIGNALS = 6


def _round(values: np.ndarray) -> list[float | None]:
    return [float(f"{v:.6g}") if math.isfinite(v) else None for v in values.tolist()]


def _columns(name: str, values: np.ndarray) -> list[tuple[str, np.ndarray]]:
    if values.ndim == 1:
        return [(name, values)]
    if values.ndim == 2 and values.shape[1] in (2, 3):
        labels = ("x", "y", "z")
        return [(f"{name}_{labels[j]}", values[:, j]) for j in range(values.shape[1])]
    return []


def _rank(name: str) -> int:
    for i, frag in enumerate(PREFERRED):
        if frag in name:
            return i
    return len(PREFERRED)


def signal_order(name: str) -> tuple[int, str]:
    """Where a signal goes in the evidence figure: by :data:`PREFERRED`, then by name (a
    record read back from the cache has its keys sorted, so order must not rest on them)."""
    return _rank(name), name


def extract_series(sim: Any) -> dict | None:
    """``{"t_s": [...], "signals": {name: {"unit", "group", "values"}}}`` from a SimResult
    (``t_s`` per signal instead when the signals have different time bases), or None."""
    signals = getattr(sim, "signals", None)
    if not signals:
        return None
    t_all = getattr(sim, "time_s", None)
    chosen: dict[str, dict] = {}
    for name in sorted(signals, key=signal_order):
        if _rank(name) == len(PREFERRED) or len(chosen) >= MAX_SIGNALS:
            continue
        sig = signals[name]
        values, unit = units.display_angle_mas(
            np.asarray(getattr(sig, "values", sig), dtype=float), str(getattr(sig, "unit", "")))
        group = name.removesuffix("_arcsec").removesuffix("_mrad")
        sig_t = getattr(sig, "time_s", None)
        if sig_t is None:
            sig_t = t_all if t_all is not None else np.arange(values.shape[0])
        t = np.asarray(sig_t, dtype=float)
        if t.shape[0] != values.shape[0]:
            continue
        step = max(1, math.ceil(values.shape[0] / MAX_POINTS))
        t_kept = _round(t[::step])
        for col_name, col in _columns(group, values):
            chosen[col_name] = {"unit": unit, "group": group, "t_s": t_kept,
                                "values": _round(col[::step])}
    if not chosen:
        return None
    t_common = next(iter(chosen.values()))["t_s"]
    if all(s["t_s"] == t_common for s in chosen.values()):
        for s in chosen.values():
            del s["t_s"]
        return {"t_s": t_common, "signals": chosen}
    return {"signals": chosen}
