"""The robust section's figure: Sobol indices per assumption as a bar chart (issue 22).

Registered as the figure kind ``sobol`` by :mod:`.plots` (so the drawing process knows it
too; this module imports nothing of it). One panel for the metric and, when some
sensitivity runs pass and some fail, one for the failure indicator, side by side and sharing
the assumption axis (stacked, 25 assumptions made a figure taller than a page, which the PDF
cut): first-order (S1) and total (ST) index of every assumption, with their bootstrap
intervals as error bars.
"""

from __future__ import annotations

_S1, _ST = "#4c78a8", "#f58518"
#: In the payload, so a change of this drawing is a new figure for the figure cache.
DRAWING_VERSION = 3


def sobol_payload(record: dict | None) -> dict | None:
    """The chart's data from a robust record (None without a sensitivity design)."""
    sens = (record or {}).get("sensitivity")
    if not sens:
        return None
    labels = sens.get("labels", {})
    panels = []
    for key, title in (("metric", f"of the metric ({record.get('unit', '')})"),
                       ("failure", "of the failure indicator")):
        idx = sens[key]
        if idx["variance"] <= 0:
            continue
        panels.append({"title": title, "names": [labels.get(n, n) for n in idx["names"]],
                       "first": idx["first"], "first_conf": idx["first_conf"],
                       "total": idx["total"], "total_conf": idx["total_conf"],
                       "conf_level": idx["conf_level"]})
    if not panels:
        return None
    return {"case": record["case"], "panels": panels, "runs": sens["runs"],
            "drawing": DRAWING_VERSION}


#: Height per assumption row and the most rows' height, inches (the rows shrink past it so
#: that the figure always fits a page of the PDF).
ROW_IN, ROWS_MAX_IN = 0.26, 7.0


def sobol_size_in(p: dict) -> tuple[float, float]:
    """The chart's design size, inches (at most ``ROWS_MAX_IN`` + 1.4 high)."""
    n = max(len(q["names"]) for q in p["panels"])
    return 7.0, min(ROW_IN * n, ROWS_MAX_IN) + 1.4


def draw_sobol(p: dict):
    """Horizontal grouped bars: S1 and ST per assumption, bootstrap intervals as whiskers."""
    import numpy as np
    from matplotlib.figure import Figure

    names = max((q["names"] for q in p["panels"]), key=len)
    width, height = sobol_size_in(p)
    left = min(2.8, 0.3 + 0.065 * max(len(s) for s in names))
    fig = Figure(figsize=(width, height))
    axes = fig.subplots(1, len(p["panels"]), sharey=True, squeeze=False)[0]
    fig.subplots_adjust(left=left / width, right=1.0 - 0.15 / width, bottom=0.85 / height,
                        top=1.0 - 0.4 / height, wspace=0.08)
    label_pt = 7 if len(names) > 16 else 8
    for i, (ax, q) in enumerate(zip(axes, p["panels"], strict=True)):
        y = np.arange(len(q["names"]))[::-1]
        h = 0.38
        ax.barh(y + h / 2, q["first"], h, xerr=q["first_conf"], color=_S1, label="first order S1",
                error_kw={"lw": 0.8, "capsize": 2})
        ax.barh(y - h / 2, q["total"], h, xerr=q["total_conf"], color=_ST, label="total ST",
                error_kw={"lw": 0.8, "capsize": 2})
        if i == 0:
            ax.set_yticks(y, q["names"], fontsize=label_pt)
            ax.legend(loc="lower right", fontsize=7)
        ax.set_ylim(-0.7, len(q["names"]) - 0.3)
        ax.axvline(0.0, color="black", lw=0.6)
        ax.set_xlim(min(-0.1, ax.get_xlim()[0]), max(1.05, ax.get_xlim()[1]))
        ax.tick_params(axis="x", labelsize=7)
        ax.set_title(f"Sobol indices {q['title']}", fontsize=8)
    fig.text(0.5 * (1 + left / width), 0.2 / height,
             f"Sobol index (whiskers: {100 * p['panels'][0]['conf_level']:g} % bootstrap "
             f"interval; {p['runs']} runs)", ha="center", fontsize=8)
    return fig


__all__ = ["draw_sobol", "sobol_payload", "sobol_size_in"]
