"""Figures for the report, drawn from the results document only (matplotlib, Agg).

Each function returns a PNG ``data:`` URI (inline, so the report is readable offline) or
None when there is nothing to draw.
"""

from __future__ import annotations

import base64
import io
from collections.abc import Sequence

#: Verdict colours (the report also prints the verdict as text).
VERDICT_COLOURS = {"pass": "#1a7f37", "fail": "#c62828", "inconclusive": "#b26a00",
                   "error": "#6a1b9a", "not_run": "#757575"}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    plt.rcParams.update({"font.size": 8, "axes.titlesize": 9, "axes.grid": True,
                         "grid.alpha": 0.3})
    return plt


#: Raster resolution of the figures, dots per inch.
DPI = 130


def _to_uri(fig) -> str:
    """PNG data URI (a raster keeps the HTML light and WeasyPrint fast; SVG paths took
    ~1 s per figure to paint in the PDF)."""
    plt = _pyplot()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def margin_chart(cases: Sequence[dict]) -> str | None:
    """Horizontal bars: each judged case's binding margin in % (clipped to ±100 %)."""
    rows = [c for c in cases if c.get("margin_pct") is not None]
    if not rows:
        return None
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 0.28 * len(rows) + 0.9))
    labels = [c["id"] + (" (info)" if c.get("role") == "informative" else "")
              for c in rows][::-1]
    vals = [max(-100.0, min(100.0, c["margin_pct"])) for c in rows][::-1]
    colours = [VERDICT_COLOURS.get(c["verdict"], "#757575") for c in rows][::-1]
    ax.barh(range(len(rows)), vals, color=colours)
    for i, (v, c) in enumerate(zip(vals, rows[::-1], strict=True)):
        ax.text(v + (2 if v >= 0 else -2), i, f"{c['margin_pct']:+.1f} % ({c['verdict']})",
                va="center", ha="left" if v >= 0 else "right", fontsize=7)
    ax.set_yticks(range(len(rows)), labels)
    ax.axvline(0.0, color="black", lw=0.8)
    ax.set_xlim(-185, 160)   # room for the labels of clipped bars
    ax.set_xlabel("margin to threshold, % (positive: meets; bars clipped at ±100 %; "
                  "info: informative case)")
    ax.set_title("Margin of every judged verification case")
    return _to_uri(fig)


def runs_chart(case: dict) -> str | None:
    """Per-run values of a case with the threshold and the case statistic."""
    runs = [r for r in case.get("runs", []) if r.get("value") is not None]
    if len(runs) < 2:
        return None
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.0, 2.4))
    elevs = sorted({r["elevation_deg"] for r in runs}, key=lambda e: -1 if e is None else e)
    for j, e in enumerate(elevs):
        sel = [r for r in runs if r["elevation_deg"] == e]
        label = "model default elevation" if e is None else f"elevation {e:g} deg"
        ax.plot([r["seed"] if r["seed"] is not None else j for r in sel],
                [r["value"] for r in sel], "o", ms=3.5, label=label)
    unit = case.get("unit") or "-"
    if case.get("threshold") is not None:
        ax.axhline(case["threshold"], color="#c62828", lw=1.2,
                   label=f"threshold {case['operator']} {case['threshold']:.4g} {unit}")
    if case.get("value") is not None:
        ax.axhline(case["value"], color="black", lw=1.0, ls="--",
                   label=f"{case['statistic']} = {case['value']:.4g} {unit}")
    ax.set_xlabel("seed")
    from matplotlib.ticker import MaxNLocator
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylabel(f"{case['metric']} [{unit}]")
    ax.set_title(f"{case['id']}: per-run values ({len(runs)} runs)")
    ax.legend(fontsize=6.5, loc="best")
    return _to_uri(fig)


def elevation_chart(case: dict) -> str | None:
    """Value versus elevation (a sweep) with the threshold."""
    runs = [r for r in case.get("runs", []) if r.get("value") is not None
            and r.get("elevation_deg") is not None]
    elevs = sorted({r["elevation_deg"] for r in runs})
    if len(elevs) < 2:
        return None
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.0, 2.4))
    unit = case.get("unit") or "-"
    for e in elevs:
        vals = [r["value"] for r in runs if r["elevation_deg"] == e]
        ax.plot([e] * len(vals), vals, "o", ms=3, color="#1f77b4", alpha=0.6)
    if case.get("threshold") is not None:
        ax.axhline(case["threshold"], color="#c62828", lw=1.2,
                   label=f"threshold {case['operator']} {case['threshold']:.4g} {unit}")
        ax.legend(fontsize=6.5)
    ax.set_xlabel("elevation, deg")
    ax.set_ylabel(f"{case['metric']} [{unit}]")
    ax.set_title(f"{case['id']}: value versus elevation")
    return _to_uri(fig)


def curve_chart(case: dict) -> str | None:
    """The metric's evidence curve (e.g. throughput versus wavelength) with the threshold."""
    ev = case.get("evidence") or {}
    if not ev.get("x") or not ev.get("y"):
        return None
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.0, 2.4))
    unit = case.get("unit") or "-"
    ax.plot(ev["x"], ev["y"], "o-", ms=3, lw=1.0, color="#1f77b4", label=case["metric"])
    if ev.get("y_ref"):
        ax.plot(ev["x"], ev["y_ref"], "s--", ms=2.5, lw=0.9, color="#555555",
                label=ev.get("ref_label", "reference"))
    if case.get("threshold") is not None:
        ax.axhline(case["threshold"], color="#c62828", lw=1.2,
                   label=f"threshold {case['operator']} {case['threshold']:.4g} {unit}")
    ax.set_xlabel(ev.get("x_label", ""))
    ax.set_ylabel(f"{case['metric']} [{unit}]")
    ax.set_title(f"{case['id']}: {ev.get('title', '')}")
    ax.legend(fontsize=6.5, loc="best")
    return _to_uri(fig)


def series_chart(scenario: dict) -> str | None:
    """Time series of the evidence signals of a scenario's first run (one panel per unit)."""
    ev = scenario.get("evidence") or {}
    sigs = ev.get("signals") or {}
    if not sigs:
        return None
    by_unit: dict[str, list[str]] = {}   # one panel per signal group (residual, input, ...)
    for name, s in sigs.items():
        by_unit.setdefault(f"{s.get('group', name)} [{s.get('unit') or '-'}]", []).append(name)
    plt = _pyplot()
    n = len(by_unit)
    fig, axes = plt.subplots(n, 1, figsize=(7.0, 1.9 * n + 0.4), sharex=True, squeeze=False)
    for ax, (unit, names) in zip(axes[:, 0], by_unit.items(), strict=True):
        for name in names:
            s = sigs[name]
            ax.plot(s.get("t_s", ev.get("t_s")),
                    [float("nan") if v is None else v for v in s["values"]],
                    lw=0.7, label=name)
        ax.set_ylabel(unit)
        ax.legend(fontsize=6.5, loc="upper right")
        settle = scenario.get("settle_s") or 0.0
        if settle:
            ax.axvline(settle, color="grey", ls=":", lw=0.8)
        # Scale to the evaluation window so the start-up transient does not hide it.
        inside = [v for n in names for t, v in zip(sigs[n].get("t_s", ev.get("t_s")),
                                                    sigs[n]["values"], strict=True)
                  if v is not None and t >= settle]
        if inside:
            lo, hi = min(inside), max(inside)
            pad = 0.08 * (hi - lo) or 1.0
            ax.set_ylim(lo - pad, hi + pad)
    axes[-1, 0].set_xlabel("time, s (dotted: end of settling, start of the window)")
    seed = (scenario.get("seeds") or ["?"])[0]
    axes[0, 0].set_title(f"{scenario['id']}: {scenario['label']} (seed {seed})")
    return _to_uri(fig)
