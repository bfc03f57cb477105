"""Figures of a trade, drawn from the ``trade.json`` document alone (PNG bytes).

* two numeric factors on a grid: ``map.png``, the statistic as a colour map with the
  threshold contour, each point's verdict as a marker and the interpolated boundary;
* otherwise a grid with a numeric factor and at most :data:`MAX_CURVES` combinations of the
  other factors (e.g. the controller): ``curve.png``, the statistic against the factor with
  the most values, with its bootstrap confidence band and the deciding statistic, one curve
  per combination;
* otherwise (many factors, sampled designs): ``pairs.png``, pair plots of the points
  coloured by the statistic, marked by verdict.

matplotlib is imported inside the functions (Agg backend).
"""

from __future__ import annotations

import math

from ..plotting import png_bytes, pyplot

#: Marker and colour per verdict (the legend names the verdict too).
MARKERS = {"pass": "o", "fail": "x", "inconclusive": "^", "error": "s", "not_run": "s"}
VERDICT_COLOURS = {"pass": "#1a7f37", "fail": "#c62828", "inconclusive": "#b26a00",
                   "error": "#6a1b9a", "not_run": "#757575"}
THRESHOLD_COLOUR = "#c62828"
#: Curve colours (no red or green: those mean the threshold and a pass).
CURVE_COLOURS = ["#1f77b4", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                 "#bcbd22", "#17becf"]
STYLE = {"font.size": 8, "axes.grid": True, "grid.alpha": 0.3, "legend.fontsize": 6.5,
         "figure.facecolor": "white", "savefig.facecolor": "white"}


def _numeric(values) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)


def _label(f: dict) -> str:
    return f"{f['label']} [{f['unit']}]" if f["unit"] else f["label"]


def _threshold(doc: dict) -> dict:
    return next(c for c in doc["criteria"] if c["binding"])


def _verdict_markers(ax, xs, ys, verdicts) -> None:
    for v in dict.fromkeys(verdicts):
        pts = [(x, y) for x, y, w in zip(xs, ys, verdicts, strict=True) if w == v]
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], marker=MARKERS.get(v, "s"),
                   color=VERDICT_COLOURS.get(v, "k"), s=28, zorder=5, label=v,
                   edgecolors="white" if MARKERS.get(v) != "x" else None, linewidths=0.6)


def draw_map(doc: dict) -> bytes:
    """Statistic map of two numeric grid factors with the threshold contour."""
    import numpy as np

    plt = pyplot()
    fx, fy = doc["factors"][:2]
    xs = sorted({p["factors"][fx["name"]] for p in doc["points"]})
    ys = sorted({p["factors"][fy["name"]] for p in doc["points"]})
    z = np.full((len(ys), len(xs)), np.nan)
    for p in doc["points"]:
        if p["value"] is not None:
            z[ys.index(p["factors"][fy["name"]]), xs.index(p["factors"][fx["name"]])] = p["value"]
    thr = _threshold(doc)
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.0, 4.6))
        mesh = ax.pcolormesh(xs, ys, z, shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, label=f"{doc['base']['statistic']} of "
                                        f"{doc['base']['metric']} [{doc['base']['unit']}]")
        if len(xs) > 1 and len(ys) > 1 and np.isfinite(z).sum() > 3:
            cs = ax.contour(xs, ys, z, levels=[thr["threshold"]], colors=THRESHOLD_COLOUR,
                            linewidths=1.4)
            ax.clabel(cs, fmt=f"{thr['threshold']:g} {thr['unit']}", fontsize=6)
        _verdict_markers(ax, [p["factors"][fx["name"]] for p in doc["points"]],
                         [p["factors"][fy["name"]] for p in doc["points"]],
                         [p["verdict"] for p in doc["points"]])
        for b in doc["boundary"]:
            rows = [r for r in b["rows"] if r["limit"] is not None]
            if len(rows) < 2:
                continue
            limit = [r["limit"] for r in rows]
            if b["factor"] == fy["name"]:
                ax.plot([r["at"][fx["name"]] for r in rows], limit, "k--", lw=1.0,
                        label=f"limit of {fy['label']} (pass edge)")
            elif b["factor"] == fx["name"]:
                ax.plot(limit, [r["at"][fy["name"]] for r in rows], "k:", lw=1.2,
                        label=f"limit of {fx['label']} (pass edge)")
        for spec, axis, scale in ((fx, ax.xaxis, ax.set_xscale), (fy, ax.yaxis, ax.set_yscale)):
            if spec["spacing"] == "log":
                scale("log")
                _plain_log_labels(axis)
        ax.set_xlabel(_label(fx))
        ax.set_ylabel(_label(fy))
        ax.set_title(f"{doc['title']}\n{thr['requirement']} {thr['operator']} "
                     f"{thr['threshold_text']} at {_pct(doc)}")
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3, fontsize=6,
                  frameon=False)
        return png_bytes(fig, dpi=130)


def _plain_log_labels(axis) -> None:
    """Plain numbers on a log axis (30, 50, 100 rather than 3 x 10^1)."""
    from matplotlib.ticker import FuncFormatter

    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    lo, hi = sorted(axis.get_view_interval())
    decades = math.log10(hi / lo) if lo > 0 else 0.0
    keep = "235" if decades < 1.5 else ("3" if decades < 2.5 else "")   # room for labels
    axis.set_minor_formatter(FuncFormatter(
        lambda v, _: f"{v:g}" if keep and f"{v:.0e}"[0] in keep else ""))


def _pct(doc: dict) -> str:
    r = doc["verdict_rule"]
    return f"{100 * r['probability']:g} %/{100 * r['confidence']:g} %"


def draw_curve(doc: dict, numeric: dict, others: list[dict]) -> bytes:
    """Statistic against one numeric factor, one curve per combination of the others, with
    its bootstrap band and the deciding statistic."""
    plt = pyplot()
    thr = _threshold(doc)
    groups: dict[tuple, list[dict]] = {}
    for p in doc["points"]:
        key = tuple(p["factors"][f["name"]] for f in others)
        groups.setdefault(key, []).append(p)
    with plt.rc_context({**STYLE, "axes.prop_cycle": plt.cycler(color=CURVE_COLOURS)}):
        fig, ax = plt.subplots(figsize=(6.0, 4.0))
        for key, pts in groups.items():
            pts = sorted(pts, key=lambda p: p["factors"][numeric["name"]])
            x = [p["factors"][numeric["name"]] for p in pts]
            y = [p["value"] for p in pts]
            name = ", ".join(f"{f['label']} = {v:g}" if isinstance(v, float) else
                             f"{f['label']} = {v}" for f, v in zip(others, key, strict=True))
            line, = ax.plot(x, y, "-", lw=1.2, label=name or doc["base"]["statistic"])
            band = [p["value_interval"] for p in pts]
            if all(b is not None for b in band):
                ax.fill_between(x, [b[0] for b in band], [b[1] for b in band],
                                color=line.get_color(), alpha=0.18, lw=0)
            ax.plot(x, [p["bound_value"] for p in pts], "--", lw=0.8, color=line.get_color())
            _verdict_markers(ax, x, y, [p["verdict"] for p in pts])
        ax.axhline(thr["threshold"], color=THRESHOLD_COLOUR, lw=1.0,
                   label=f"{thr['requirement']} {thr['operator']} {thr['threshold_text']}")
        if numeric["spacing"] == "log":
            ax.set_xscale("log")
        ax.set_yscale("log")
        _plain_log_labels(ax.yaxis)
        ax.set_xlabel(_label(numeric))
        ax.set_ylabel(f"{doc['base']['metric']} [{doc['base']['unit']}]")
        ax.set_title(f"{doc['title']}\nsolid: {doc['base']['statistic']} with its bootstrap "
                     f"band; dashed: the run deciding the verdict at {_pct(doc)}")
        handles, labels = ax.get_legend_handles_labels()
        uniq = dict(zip(labels, handles, strict=True))
        ax.legend(uniq.values(), uniq.keys(), loc="upper center", bbox_to_anchor=(0.5, -0.14),
                  ncol=3, fontsize=6, frameon=False)
        return png_bytes(fig, dpi=130)


def draw_pairs(doc: dict) -> bytes:
    """Pair plots of the points (colour: statistic; marker: verdict)."""
    plt = pyplot()
    fs = doc["factors"]
    d = len(fs)

    def col(f):
        vals = [p["factors"][f["name"]] for p in doc["points"]]
        if _numeric(vals):
            return vals
        cats = list(dict.fromkeys(vals))
        return [cats.index(v) for v in vals]

    cols = [col(f) for f in fs]
    values = [p["value"] for p in doc["points"]]
    verdicts = [p["verdict"] for p in doc["points"]]
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(d, d, figsize=(2.1 * d + 1, 2.1 * d), squeeze=False)
        sc = None
        for i in range(d):
            for j in range(d):
                ax = axes[i][j]
                if i == j:
                    ax.scatter(cols[j], values, c=[VERDICT_COLOURS.get(v, "k")
                                                   for v in verdicts], s=8)
                    ax.set_ylabel(doc["base"]["unit"] if j == 0 else "")
                elif i > j:
                    sc = ax.scatter(cols[j], cols[i], c=values, cmap="viridis", s=10)
                    for v in ("fail",):
                        pts = [k for k, w in enumerate(verdicts) if w == v]
                        ax.scatter([cols[j][k] for k in pts], [cols[i][k] for k in pts],
                                   marker="x", color=VERDICT_COLOURS[v], s=8)
                else:
                    ax.axis("off")
                    continue
                if fs[j]["spacing"] == "log":
                    ax.set_xscale("log")
                if i != j and fs[i]["spacing"] == "log":
                    ax.set_yscale("log")
                if i == d - 1:
                    ax.set_xlabel(_label(fs[j]))
                if j == 0 and i != j:
                    ax.set_ylabel(_label(fs[i]))
        if sc is not None:
            fig.colorbar(sc, ax=axes, label=f"{doc['base']['statistic']} "
                                            f"[{doc['base']['unit']}]")
        fig.suptitle(f"{doc['title']} (x: fail at {_pct(doc)})")
        return png_bytes(fig, dpi=130)


#: Most curves in one curve figure (one per combination of the other factors).
MAX_CURVES = 8


def trade_figures(doc: dict) -> dict[str, bytes]:
    """``{file name: PNG bytes}`` for the trade (see the module docstring)."""
    if not doc["points"]:
        return {}
    fs = doc["factors"]

    def values(f):
        return list(dict.fromkeys(p["factors"][f["name"]] for p in doc["points"]))

    numeric = [f for f in fs if _numeric(values(f)) and len(values(f)) > 1]
    if doc["design"] == "grid" and len(fs) == 2 and len(numeric) == 2 and \
            min(len(values(f)) for f in fs) >= 3:
        return {"map.png": draw_map(doc)}
    if doc["design"] == "grid" and numeric:
        x = max(numeric, key=lambda f: len(values(f)))
        others = [f for f in fs if f is not x]
        if math.prod(len(values(f)) for f in others) <= MAX_CURVES:
            return {"curve.png": draw_curve(doc, x, others)}
    return {"pairs.png": draw_pairs(doc)}
