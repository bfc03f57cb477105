"""View builders of the report's pointing-statistics blocks and "Trade studies" section.

* :func:`statistics_rows` — per check of a confidence-bounded case: criterion, ECSS
  interpretation, k/n units meeting the bound, the estimate, the one-sided Clopper-Pearson
  interval, P_C and confidence, and the runs that would decide an inconclusive case;
* :func:`cross_check_lines` — the frequency-domain cross-check (PSD-predicted windowed RMS
  beside the Monte Carlo one, per axis, with the > 25 % warning);
* :func:`trades_view` — every trade study whose results were found, with its answer and
  figures; a trade whose inputs changed since it ran is labelled stale, never shown as
  current;
* :func:`guidance_view` — the "Design guidance" lines: one per trade spec and per robust
  case of the project, its answer and its freshness (fresh, stale, never run).

The robust cases' own section is :func:`fgs_verify.report.robust_view.robust_view`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from . import plots
from .figures import FigureBook


@dataclass(frozen=True)
class StatisticsRow:
    criterion: str
    interpretation: str
    units: str            # "k of n (runs r)"
    estimate: str         # fraction meeting, %
    interval: str         # one-sided bounds, %
    requirement: str      # P_C at confidence
    runs_needed: str
    verdict: str


def _pct(x: float | None) -> str:
    return "—" if x is None else f"{100.0 * x:.4g} %"


def statistics_rows(case: dict) -> list[StatisticsRow]:
    """One row per statistical check of ``case`` (empty for other cases)."""
    rows = []
    for ch in case.get("checks", []):
        st = ch.get("statistics")
        if not st:
            continue
        k, n = st["units_meeting"], st["n_units"]
        units = (f"{k:g} of {n:g}" + (f" (effective, {st['runs']} runs)"
                                      if st["interpretation"] == "mixed" and n != st["runs"]
                                      else " runs" if n == st["runs"] else ""))
        need = st.get("runs_needed")
        needed = ("decided" if st["verdict"] in ("pass", "fail") else
                  f"{need} more" if need is not None else "not within reach")
        if st.get("capped_at_runs"):
            needed += f" (capped at {st['capped_at_runs']} runs)"
        rows.append(StatisticsRow(
            f"{ch['requirement']}#{ch['criterion']}", st["interpretation"], units,
            _pct(st["fraction"]),
            f"[{_pct(st['fraction_lower'])}, {_pct(st['fraction_upper'])}]",
            f"P_C {_pct(st['probability'])} at {_pct(st['confidence'])} confidence",
            needed, ch["verdict"]))
    return rows


def cross_check_lines(case: dict) -> tuple[list[str], bool]:
    """(lines, any warning) of the case's frequency-domain cross-check."""
    lines, warn = [], False
    for c in case.get("cross_check") or []:
        warn = warn or c["warning"]
        per = "; ".join(f"{a}: PSD {1e3 * v['predicted']:.4g} mas vs Monte Carlo "
                        f"{1e3 * v['monte_carlo']:.4g} mas (ratio {v['ratio']:.3f})"
                        for a, v in c["axes"].items())
        lines.append(f"RPE over {c['window_s']:g} s ({', '.join(c.get('criteria', []))}): "
                     f"{per}. {c['message']}; PSD from {c.get('psd_runs', 1)} run(s), "
                     f"E[σ²] = ∫ S(f) [1 − sinc²(π f Δt)] df.")
    return lines, warn


def pointing_figures(case: dict, book: FigureBook) -> list[tuple[str, str]]:
    """(figure key, caption) of a statistical case: the empirical CDF and the PSD."""
    out = []
    key = book.add("cdf", plots.cdf_payload(case))
    if key:
        out.append((key, "Empirical CDF of the per-window statistic over all runs and "
                         "windows, with the bound, P_C and the Clopper-Pearson interval"))
    key = book.add("psd", plots.psd_payload(case))
    if key:
        out.append((key, "Frequency-domain cross-check: the residual PSD and the windowed "
                         "RMS it predicts beside the Monte Carlo one"))
    return out


@dataclass(frozen=True)
class TradeView:
    name: str
    title: str
    answer: str
    stale: bool
    stale_reasons: list[str]
    quick_look: bool
    summary: str
    figures: list[tuple[str, str]] = field(default_factory=list)   # (key, caption)


def trades_view(results: dict, book: FigureBook) -> list[TradeView]:
    """The trade studies attached to ``results`` (``results["trades"]``, see
    :func:`fgs_verify.trade.report.load_trade_results`)."""
    out = []
    for t in results.get("trades") or []:
        if t.get("never_run") or t.get("kind") == "robust":   # robust: robust_view
            continue
        figs = []
        for f in t.get("figures", []):
            png = f.get("png")
            if png:
                key = book.add("image", plots.image_payload(png))
                figs.append((key, f"{t['name']}: {f['name']}"))
        summary = f"{t.get('points', '?')} point(s), {t.get('feasible', '?')} feasible"
        if t.get("generated_at"):
            summary += f"; run {t['generated_at']}"
        out.append(TradeView(t["name"], t.get("title", t["name"]), t.get("answer", ""),
                             bool(t.get("stale")), list(t.get("stale_reasons", [])),
                             bool(t.get("quick_look")), summary, figs))
    return out


@dataclass(frozen=True)
class GuidanceLine:
    name: str
    title: str
    freshness: str        # "fresh", "stale" or "never run"
    answer: str           # one line
    note: str             # when it ran / why stale / how to run it


def guidance_view(results: dict) -> list[GuidanceLine]:
    """One line per trade of the project (``results["trades"]``, see
    :func:`fgs_verify.trade.report.load_trade_results`): the latest answer and whether it
    still holds for the current inputs."""
    out = []
    for t in results.get("trades") or []:   # trades and robust cases (their own "rerun")
        name = t["name"]
        rerun = t.get("rerun") or f"fgs-verify trade run {name}"
        if t.get("never_run"):
            out.append(GuidanceLine(name, t.get("title") or name, "never run", "",
                                    f"run: {rerun}"))
            continue
        answer = " ".join(str(t.get("answer") or "no answer recorded").split())
        if t.get("stale"):
            reasons = "; ".join(t.get("stale_reasons", [])) or "inputs changed"
            note = f"{reasons}; re-run: {rerun}"
        else:
            note = f"run {t.get('generated_at') or '?'}" + (
                " (quick look: --points/--runs)" if t.get("quick_look") else "")
        out.append(GuidanceLine(name, t.get("title") or name,
                                "stale" if t.get("stale") else "fresh", answer, note))
    return out
