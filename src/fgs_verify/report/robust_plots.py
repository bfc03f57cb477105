"""The robust section's figure: Sobol indices per assumption as a bar chart (issue 22).

Registered as the figure kind ``sobol`` by :mod:`.plots` (so the drawing process knows it
too; this module imports nothing of it). One panel for the metric and, when some
sensitivity runs pass and some fail, one for the failure indicator: first-order (S1) and
total (ST) index of every assumption, with their bootstrap intervals as error bars.
"""

from __future__ import annotations

_S1, _ST = "#4c78a8", "#f58518"
#: In the payload, so a change of this drawing is a new figure for the figure cache.
DRAWING_VERSION = 2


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


def sobol_size_in(p: dict) -> tuple[float, float]:
    """The chart's design size, inches."""
    n = max(len(q["names"]) for q in p["panels"])
    return 7.0, len(p["panels"]) * (0.32 * n + 0.9) + 0.6


def draw_sobol(p: dict):
    """Horizontal grouped bars: S1 and ST per assumption, bootstrap intervals as whiskers."""
    import numpy as np
    from matplotlib.figure import Figure

    names = max((q["names"] for q in p["panels"]), key=len)
    width, height = sobol_size_in(p)
    left = min(3.0, 0.3 + 0.07 * max(len(s) for s in names))
    fig = Figure(figsize=(width, height))
    axes = fig.subplots(len(p["panels"]), 1, squeeze=False)[:, 0]
    n, gap_in = len(p["panels"]), 0.75   # room for the x ticks and the next panel's title
    axes_in = (height - 0.85 - (n - 1) * gap_in) / n
    fig.subplots_adjust(left=left / width, right=1.0 - 0.15 / width, bottom=0.5 / height,
                        top=1.0 - 0.35 / height, hspace=gap_in / axes_in)
    for ax, q in zip(axes, p["panels"], strict=True):
        y = np.arange(len(q["names"]))[::-1]
        h = 0.38
        ax.barh(y + h / 2, q["first"], h, xerr=q["first_conf"], color=_S1, label="first order S1",
                error_kw={"lw": 0.8, "capsize": 2})
        ax.barh(y - h / 2, q["total"], h, xerr=q["total_conf"], color=_ST, label="total ST",
                error_kw={"lw": 0.8, "capsize": 2})
        ax.set_yticks(y, q["names"])
        ax.axvline(0.0, color="black", lw=0.6)
        ax.set_xlim(min(-0.1, ax.get_xlim()[0]), max(1.05, ax.get_xlim()[1]))
        ax.set_title(f"Sobol indices {q['title']}", fontsize=9)
        ax.legend(loc="lower right", fontsize=7)
    axes[-1].set_xlabel(f"Sobol index (whiskers: {100 * p['panels'][0]['conf_level']:g} % "
                        f"bootstrap interval; {p['runs']} runs)")
    return fig


__all__ = ["draw_sobol", "sobol_payload", "sobol_size_in"]
