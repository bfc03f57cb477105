"""The report's figures: one small pair of functions per figure kind (matplotlib, Agg).

A kind is registered with :func:`kind` and has

* a **payload** builder, ``*_payload(source) -> dict | None``: picks from the results
  document exactly the data the figure shows (JSON values only), or None when there is
  nothing to draw;
* a **draw** function, ``draw(payload) -> matplotlib.figure.Figure``: draws from the payload
  alone, at the figure's design size in inches (text is 8 pt at that size);
* that **design size**, given to :func:`kind` (fixed, or a function of the payload): the PDF
  lays each figure out at it before the figure is drawn.

Because a drawing reads nothing but its payload, ``(kind, payload, STYLE_VERSION)``
identifies the picture: :mod:`.figures` draws each distinct one once, rasterises it and can
cache it by that content. Bump :data:`STYLE_VERSION` whenever a draw function or
:data:`STYLE` changes what is painted. matplotlib is imported only inside the draw
functions (importing it costs ~0.5 s).

To add a figure kind (e.g. an empirical CDF of a pointing case): write ``cdf_payload`` and
a ``@kind("cdf", TALL_IN) def draw_cdf(p)``, then ask for it in the view builder with
``book.add("cdf", cdf_payload(...), caption)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

#: Version of the drawing code and style; part of every figure's cache key.
STYLE_VERSION = 7

#: The one matplotlib style of the report (applied with ``rc_context`` while drawing).
STYLE: dict[str, Any] = {
    "font.family": "DejaVu Sans", "font.size": 8, "axes.titlesize": 9,
    "axes.titley": 1.0,   # a fixed title position: no search for overlapping tick labels
    "axes.grid": True, "grid.alpha": 0.3, "legend.fontsize": 6.5,
    "figure.facecolor": "white", "axes.facecolor": "white", "savefig.facecolor": "white",
    "path.simplify": True,
    # the PDF's SVG: text as text (Typst typesets it with matplotlib's own DejaVu fonts,
    # figures.FONT_DIR: a quarter faster to write than glyph paths, half the bytes, and
    # searchable in the PDF), fixed element ids
    "svg.fonttype": "none", "svg.hashsalt": "fgs-verify", "svg.image_inline": True,
}

#: Design sizes of the one-panel figures, inches.
SMALL_IN = (6.0, 2.4)
TALL_IN = (6.0, 2.6)
WIDE_IN = (7.0, 2.6)

#: Verdict colours (the report also prints the verdict as text).
VERDICT_COLOURS = {"pass": "#1a7f37", "fail": "#c62828", "inconclusive": "#b26a00",
                   "error": "#6a1b9a", "not_run": "#757575"}
THRESHOLD_COLOUR = "#c62828"

#: Most points drawn per line of a time series (min-max envelope beyond; about two per
#: pixel column of a 7-inch axes at 150 dpi, so the picture does not change).
MAX_LINE_POINTS = 2000

#: A figure's design size, (width, height) in inches, as a function of its payload.
SizeIn = Callable[[dict], tuple[float, float]]


@dataclass(frozen=True)
class Kind:
    """A registered figure kind: its draw function and its design size (known before it is
    drawn, so a document can lay the figure out while it is being drawn)."""

    draw: Callable[[dict], Any]
    size_in: SizeIn


#: Registered kinds by name.
KINDS: dict[str, Kind] = {}


def kind(name: str, size_in: SizeIn | tuple[float, float]
         ) -> Callable[[Callable[[dict], Any]], Callable[[dict], Any]]:
    """Register ``draw(payload) -> Figure`` as the figure kind ``name``, drawn at
    ``size_in`` inches (a fixed ``(width, height)`` or a function of the payload; the draw
    function must make its figure that size)."""
    size = size_in if callable(size_in) else (lambda _p, fixed=tuple(size_in): fixed)

    def register(draw: Callable[[dict], Any]) -> Callable[[dict], Any]:
        if name in KINDS:
            raise ValueError(f"figure kind {name!r} registered twice")
        KINDS[name] = Kind(draw, size)
        return draw
    return register


def design_size_in(kind_name: str, payload: dict) -> tuple[float, float]:
    """(width, height) in inches at which ``kind_name`` draws ``payload``."""
    return KINDS[kind_name].size_in(payload)


def _figure(width_in: float, height_in: float, nrows: int = 1, sharex: bool = False,
            left_in: float = 0.85):
    """A bare (pyplot-free, so nothing to close) figure and its axes array (nrows,).

    The margins (inches) leave room for tick labels, axis labels and the title; the white
    left over is cropped when the figure is rasterised (:func:`.figures.rasterise`), which
    falls back to matplotlib's tight layout should anything reach the figure's edge.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width_in, height_in))
    axes = fig.subplots(nrows, 1, sharex=sharex, squeeze=False)[:, 0]
    panel_in = (height_in - 0.85) / nrows
    fig.subplots_adjust(left=left_in / width_in, right=1.0 - 0.15 / width_in,
                        bottom=0.5 / height_in, top=1.0 - 0.35 / height_in,
                        hspace=0.2 / max(panel_in - 0.2, 0.1))
    return fig, axes


_SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def pow10_label(value: float, _pos=None) -> str:
    """A log-axis tick label as plain text: ``10⁻³`` for a power of ten, else ``%g``
    (matplotlib's default log labels are mathtext, ~10x slower to lay out)."""
    if not (value > 0 and math.isfinite(value)):
        return ""
    e = round(math.log10(value))
    if abs(value - 10.0 ** e) > 1e-9 * value:
        return f"{value:g}"
    return "10" + str(e).translate(_SUPERSCRIPT)


def _plain_log_ticks(ax) -> None:
    """Plain-text labels on the log axes of ``ax``: powers of ten, minor ticks unlabelled."""
    from matplotlib.ticker import FuncFormatter, NullFormatter

    for axis in (ax.xaxis, ax.yaxis):
        if axis.get_scale() == "log":
            axis.set_major_formatter(FuncFormatter(pow10_label))
            axis.set_minor_formatter(NullFormatter())


def _threshold_line(ax, p: dict) -> None:
    if p.get("threshold") is not None:
        ax.axhline(p["threshold"], color=THRESHOLD_COLOUR, lw=1.2,
                   label=f"threshold {p['operator']} {p['threshold']:.4g} {p['unit']}")


def _case_fields(case: dict) -> dict:
    """What every per-case figure shows besides its data. Not the case's id: the figure sits in
    the case's block under a caption that names it, so two cases with the same evidence (a
    case copied under another requirement, the same optics at two places) share one drawing
    (issue 25: 673 cases of 5 distinct simulations drew 565 figures, now about 20)."""
    return {"metric": case["metric"], "unit": case.get("unit") or "-",
            "statistic": case.get("statistic"), "value": case.get("value"),
            "threshold": case.get("threshold"), "operator": case.get("operator")}


# --- margin of every judged case (summary) ---------------------------------------------------

#: Most bars the summary's margin chart shows (0.28 in each: 30 fill a page, 9.3 in). A larger
#: project shows its smallest margins, the ones that bind; every margin is in the matrix.
MARGIN_ROWS_MAX = 30


def margin_payload(cases: Sequence[dict]) -> dict | None:
    """The judged cases' margins in case order; past :data:`MARGIN_ROWS_MAX` judged cases,
    the :data:`MARGIN_ROWS_MAX` smallest, smallest first (ties in case order), and their
    count (``of``)."""
    rows = [{"id": c["id"], "informative": c.get("role") == "informative",
             "margin_pct": c["margin_pct"], "verdict": c["verdict"]}
            for c in cases if c.get("margin_pct") is not None]
    if not rows:
        return None
    if len(rows) <= MARGIN_ROWS_MAX:
        return {"rows": rows}
    worst = sorted(range(len(rows)), key=lambda i: (rows[i]["margin_pct"], i))
    return {"rows": [rows[i] for i in worst[:MARGIN_ROWS_MAX]], "of": len(rows)}


def _margins_size_in(p: dict) -> tuple[float, float]:
    return 7.0, 0.28 * len(p["rows"]) + 0.9


@kind("margins", _margins_size_in)
def draw_margins(p: dict):
    """Horizontal bars: each judged case's binding margin in % (clipped to ±100 %)."""
    rows = p["rows"][::-1]
    labels = [r["id"] + (" (info)" if r["informative"] else "") for r in rows]
    # Room for the case ids left of the axes (DejaVu Sans at 8 pt: ~0.075 in a character).
    fig, (ax,) = _figure(*_margins_size_in(p),
                         left_in=min(3.0, 0.25 + 0.075 * max(len(s) for s in labels)))
    vals = [max(-100.0, min(100.0, r["margin_pct"])) for r in rows]
    ax.barh(range(len(rows)), vals,
            color=[VERDICT_COLOURS.get(r["verdict"], "#757575") for r in rows])
    for i, (v, r) in enumerate(zip(vals, rows, strict=True)):
        ax.text(v + (2 if v >= 0 else -2), i, f"{r['margin_pct']:+.1f} % ({r['verdict']})",
                va="center", ha="left" if v >= 0 else "right", fontsize=7)
    ax.set_yticks(range(len(rows)), labels)
    ax.axvline(0.0, color="black", lw=0.8)
    ax.set_xlim(-185, 160)   # room for the labels of clipped bars
    ax.set_xlabel("margin to threshold, % (positive: meets; bars clipped at ±100 %; "
                  "info: informative case)")
    ax.set_title(f"The {len(rows)} smallest of {p['of']} margins (all in the traceability "
                 "matrix)" if p.get("of") else "Margin of every judged verification case")
    return fig


# --- per-run values of a case ------------------------------------------------------------

def runs_payload(case: dict) -> dict | None:
    runs = [r for r in case.get("runs", []) if r.get("value") is not None]
    if len(runs) < 2:
        return None
    return {**_case_fields(case),
            "runs": [[r.get("seed"), r.get("elevation_deg"), r["value"]] for r in runs]}


@kind("runs", SMALL_IN)
def draw_runs(p: dict):
    """Per-run values of a case with the threshold and the case statistic."""
    from matplotlib.ticker import MaxNLocator

    fig, (ax,) = _figure(*SMALL_IN)
    runs = p["runs"]
    elevs = sorted({e for _, e, _ in runs}, key=lambda e: -1 if e is None else e)
    for j, e in enumerate(elevs):
        sel = [r for r in runs if r[1] == e]
        label = "model default elevation" if e is None else f"elevation {e:g} deg"
        ax.plot([s if s is not None else j for s, _, _ in sel], [v for _, _, v in sel],
                "o", ms=3.5, label=label)
    _threshold_line(ax, p)
    if p.get("value") is not None:
        ax.axhline(p["value"], color="black", lw=1.0, ls="--",
                   label=f"{p['statistic']} = {p['value']:.4g} {p['unit']}")
    ax.set_xlabel("seed")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylabel(f"{p['metric']} [{p['unit']}]")
    ax.set_title(f"Per-run values ({len(runs)} runs)")
    ax.legend(loc="best")
    return fig


# --- value versus elevation (a sweep) ------------------------------------------------------

def elevation_payload(case: dict) -> dict | None:
    runs = [[r["elevation_deg"], r["value"]] for r in case.get("runs", [])
            if r.get("value") is not None and r.get("elevation_deg") is not None]
    if len({e for e, _ in runs}) < 2:
        return None
    return {**_case_fields(case), "runs": runs}


@kind("elevation", SMALL_IN)
def draw_elevation(p: dict):
    """Value versus elevation with the threshold."""
    fig, (ax,) = _figure(*SMALL_IN)
    ax.plot([e for e, _ in p["runs"]], [v for _, v in p["runs"]], "o", ms=3,
            color="#1f77b4", alpha=0.6)
    if p.get("threshold") is not None:
        _threshold_line(ax, p)
        ax.legend()
    ax.set_xlabel("elevation, deg")
    ax.set_ylabel(f"{p['metric']} [{p['unit']}]")
    ax.set_title("Value versus elevation")
    return fig


# --- a metric's evidence curve (e.g. throughput versus wavelength) -------------------------

def curve_payload(case: dict) -> dict | None:
    ev = case.get("evidence") or {}
    if not ev.get("x") or not ev.get("y"):
        return None
    return {**_case_fields(case), "x": ev["x"], "y": ev["y"], "y_ref": ev.get("y_ref"),
            "ref_label": ev.get("ref_label", "reference"), "x_label": ev.get("x_label", ""),
            "title": ev.get("title", "")}


@kind("curve", SMALL_IN)
def draw_curve(p: dict):
    """The metric's evidence curve with the threshold."""
    fig, (ax,) = _figure(*SMALL_IN)
    ax.plot(p["x"], p["y"], "o-", ms=3, lw=1.0, color="#1f77b4", label=p["metric"])
    if p.get("y_ref"):
        ax.plot(p["x"], p["y_ref"], "s--", ms=2.5, lw=0.9, color="#555555",
                label=p["ref_label"])
    _threshold_line(ax, p)
    ax.set_xlabel(p["x_label"])
    ax.set_ylabel(f"{p['metric']} [{p['unit']}]")
    ax.set_title(p["title"] or p["metric"])
    ax.legend(loc="best")
    return fig


# --- time series of a scenario's first run -------------------------------------------------

def series_payload(scenario: dict) -> dict | None:
    ev = scenario.get("evidence") or {}
    sigs = ev.get("signals") or {}
    if not sigs:
        return None
    from ..verify.evidence import signal_order   # the order survives a cache round trip

    signals = [{"name": name, "panel": f"{s.get('group', name)} [{s.get('unit') or '-'}]",
                "t_s": s.get("t_s", ev.get("t_s")), "values": s["values"]}
               for name, s in sorted(sigs.items(), key=lambda kv: signal_order(kv[0]))]
    return {"id": scenario["id"], "label": scenario["label"],
            "seed": (scenario.get("seeds") or ["?"])[0],
            "settle_s": scenario.get("settle_s") or 0.0, "signals": signals}


def _finite(values: Sequence[float | None]) -> list[float]:
    return [math.nan if v is None else float(v) for v in values]


def _series_panels(p: dict) -> dict[str, list[dict]]:
    """The signals of a series payload by panel (signal group), in order."""
    panels: dict[str, list[dict]] = {}
    for s in p["signals"]:
        panels.setdefault(s["panel"], []).append(s)
    return panels


def _series_size_in(p: dict) -> tuple[float, float]:
    return 7.0, 1.6 * len(_series_panels(p)) + 0.5


@kind("series", _series_size_in)
def draw_series(p: dict):
    """The evidence signals, one panel per signal group, scaled to the evaluation window."""
    import numpy as np

    from ..decimate import envelope_indices

    panels = _series_panels(p)
    fig, axes = _figure(*_series_size_in(p), nrows=len(panels), sharex=True)
    settle = p["settle_s"]
    for ax, (panel, sigs) in zip(axes, panels.items(), strict=True):
        lo, hi = math.inf, -math.inf
        for s in sigs:
            t, y = np.asarray(s["t_s"], dtype=float), np.asarray(_finite(s["values"]))
            keep = envelope_indices(y, MAX_LINE_POINTS)
            ax.plot(t[keep], y[keep], lw=0.7, label=s["name"])
            inside = y[(t >= settle) & np.isfinite(y)]
            if inside.size:
                lo, hi = min(lo, float(inside.min())), max(hi, float(inside.max()))
        ax.set_ylabel(panel)
        ax.legend(loc="upper right")
        if settle:
            ax.axvline(settle, color="grey", ls=":", lw=0.8)
        if lo <= hi:   # scale to the window so the start-up transient does not hide it
            pad = 0.08 * (hi - lo) or 1.0
            ax.set_ylim(lo - pad, hi + pad)
    axes[-1].set_xlabel("time, s (dotted: end of settling, start of the window)")
    axes[0].set_title(f"{p['id']}: {p['label']} (seed {p['seed']})")
    return fig


# --- pointing cases (ECSS indices with confidence-bounded verdicts) -----------------------

def cdf_payload(case: dict) -> dict | None:
    """Empirical CDF of a statistical case's per-window values, with the bound and P_C."""
    stats = case.get("statistics")
    values = case.get("window_values") or []
    if not stats or len(values) < 2:
        return None
    return {**_case_fields(case), "values": values, "probability": stats["probability"],
            "confidence": stats["confidence"], "interpretation": stats["interpretation"],
            "k": stats["units_meeting"], "n": stats["n_units"], "runs": stats["runs"],
            "lower": stats["fraction_lower"], "upper": stats["fraction_upper"],
            "verdict": case["verdict"]}


@kind("cdf", TALL_IN)
def draw_cdf(p: dict):
    """Empirical CDF of the per-window statistic over all runs and windows; the threshold
    (vertical) and P_C (horizontal), the one-sided Clopper-Pearson interval on the fraction
    meeting the bound (a bar at the threshold)."""
    import numpy as np

    v = np.sort(np.asarray(p["values"], dtype=float))
    frac = np.arange(1, v.size + 1) / v.size
    fig, (ax,) = _figure(*TALL_IN)
    ax.step(v, frac, where="post", lw=1.2, color="#1f77b4",
            label=f"empirical CDF ({v.size} windows, {p['runs']} runs)")
    if p.get("threshold") is not None:
        ax.axvline(p["threshold"], color=THRESHOLD_COLOUR, lw=1.2,
                   label=f"bound {p['operator']} {p['threshold']:.4g} {p['unit']}")
        ax.errorbar([p["threshold"]], [p["k"] / p["n"] if p["n"] else 0.0],
                    yerr=[[max(0.0, p["k"] / p["n"] - p["lower"])],
                          [max(0.0, p["upper"] - p["k"] / p["n"])]],
                    fmt="o", color=VERDICT_COLOURS.get(p["verdict"], "#757575"), ms=4,
                    capsize=3, label=f"fraction meeting, {100 * p['confidence']:g} % "
                                     "one-sided bounds")
    ax.axhline(p["probability"], color="#555555", ls="--", lw=0.9,
               label=f"P_C = {100 * p['probability']:g} %")
    ax.set_ylim(-0.02, 1.05)
    ax.set_xlabel(f"{p['metric']} per window [{p['unit']}]")
    ax.set_ylabel("fraction of windows <= value")
    # short enough for the 6-inch canvas (the PDF shows the SVG at its design size)
    ax.set_title(f"{p['verdict'].upper()}: {p['k']:g} of {p['n']:g} units meet "
                 f"the bound ({p['interpretation']})")
    ax.legend(loc="lower right")
    return fig


def psd_payload(case: dict) -> dict | None:
    """The residual PSD of a statistical RPE case and its windowed-variance cross-check."""
    checks = case.get("cross_check") or []
    if not checks or not checks[0].get("f_hz"):
        return None
    c = checks[0]
    return {"f_hz": c["f_hz"], "psd": c["psd_arcsec2_per_hz"],
            "window_s": c["window_s"], "warning": c["warning"], "message": c["message"],
            "axes": {a: [v["predicted"], v["monte_carlo"], v["ratio"]]
                     for a, v in c["axes"].items()}, "psd_runs": c.get("psd_runs", 1)}


@kind("psd", WIDE_IN)
def draw_psd(p: dict):
    """The residual's one-sided PSD per axis (log-log) and the window's 1/Δt; the legend gives
    the PSD-predicted windowed RMS beside the Monte Carlo one."""
    import numpy as np

    f = np.asarray(p["f_hz"], dtype=float)
    S = np.asarray(p["psd"], dtype=float)
    fig, (ax,) = _figure(*WIDE_IN)
    for a, col in ((0, "#1f77b4"), (1, "#ff7f0e")):
        name = "xy"[a]
        pred, mc, ratio = p["axes"][name]
        ax.loglog(f, S[:, a], lw=0.9, color=col,
                  label=f"{name}: PSD predicts {1e3 * pred:.3g} mas, Monte Carlo "
                        f"{1e3 * mc:.3g} mas (ratio {ratio:.3f})")
    ax.axvline(1.0 / p["window_s"], color="grey", ls=":", lw=0.8,
               label=f"1/Δt, Δt = {p['window_s']:g} s")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("residual PSD [arcsec²/Hz]")
    _plain_log_ticks(ax)
    flag = "DISAGREE" if p["warning"] else "agree"
    ax.set_title(f"Windowed RMS from the PSD and from the runs {flag} "
                 f"(PSD of {p['psd_runs']} run(s))")
    ax.legend(loc="lower left")
    return fig


# --- a finished picture (a trade study's figure) ---------------------------------------------

def image_payload(png: bytes) -> dict:
    """A PNG made elsewhere (e.g. ``trade run``), shown as is."""
    import base64

    return {"png_b64": base64.b64encode(png).decode("ascii")}


#: Pixels per inch at which a finished picture is shown.
IMAGE_PX_PER_IN = 150.0


def _image_size_in(p: dict) -> tuple[float, float]:
    """From the PNG's header (its first 24 bytes: the first 32 base64 characters)."""
    import base64
    import struct

    w, h = struct.unpack(">II", base64.b64decode(p["png_b64"][:32])[16:24])
    return w / IMAGE_PX_PER_IN, h / IMAGE_PX_PER_IN


@kind("image", _image_size_in)
def draw_image(p: dict):
    """The PNG at its own pixel size (150 px per inch), axes hidden."""
    import base64
    import io

    from matplotlib.figure import Figure
    from matplotlib.image import imread

    img = imread(io.BytesIO(base64.b64decode(p["png_b64"])), format="png")
    fig = Figure(figsize=_image_size_in(p))
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.imshow(img, interpolation="nearest")
    ax.set_axis_off()
    return fig


# The robust section's Sobol chart (issue 22), drawn by its own module.
from .robust_plots import draw_sobol, sobol_size_in  # noqa: E402

kind("sobol", sobol_size_in)(draw_sobol)
