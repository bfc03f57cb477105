"""Pointing index criteria and confidence-bounded verdicts, for the runner.

A criterion with ``metric: pointing_index`` names an ECSS index (``index``, ``window_s``,
``placement``, ``step_s``, ``separation_s``): every run of its scenario computes the
index's per-window magnitudes in the worker (:func:`pointing_product`, a campaign
:class:`~fgs_verify.campaign.tasks.Product` kept in the run record, cached with it), and the
check reads the criterion's ``axis``. A criterion with ``probability`` and ``confidence``
(pointing or any other Monte Carlo metric, one value per run) is judged by
:func:`judge_statistical`: the one-sided Clopper-Pearson rule of
:mod:`fgs_verify.pointing.statistics` over the runs, counted per ``interpretation``.

The value shown beside the verdict is the empirical P_C-quantile of the population the
interpretation counts (mixed: all windows; temporal: each run's P_C-quantile, then across
runs; ensemble: across runs at each window position, the worst position), so that
``value < threshold`` reads like "P_C of the population meets the bound" — the verdict
itself is the confidence-bounded one.
"""

from __future__ import annotations

import functools
import hashlib
import json
from dataclasses import asdict, dataclass

import numpy as np

from .. import units

#: Runs whose residual PSD feeds the frequency-domain cross-check of a statistical RPE case:
#: runs of the case's own scenario with fresh seeds (none of its Monte Carlo's, see
#: :func:`psd_seeds`), so the prediction can disagree with the Monte Carlo (issue 22).
#: Few: a run costs ~0.1 s and its Welch PSD milliseconds; capped by ``--max-runs``.
PSD_RUNS = 2
#: The fresh seeds start here above the case's first Monte Carlo seed.
PSD_SEED_OFFSET = 1_000_000_000
#: Name prefix of the PSD products in run records.
PSD_PREFIX = "psd:"


@dataclass(frozen=True)
class IndexRequest:
    """What a run must compute for one pointing criterion (all axes at once)."""

    index: str
    window_s: float | None
    placement: str = "disjoint"
    step_s: float | None = None
    separation_s: float | None = None

    @property
    def name(self) -> str:
        """The product name in run records (stable across runs: a digest of the request)."""
        text = json.dumps(asdict(self), sort_keys=True)
        return f"pointing:{hashlib.sha256(text.encode()).hexdigest()[:16]}"

    def describe(self) -> str:
        if self.window_s is None:
            return f"{self.index} (per sample)"
        how = (f"sliding by {self.step_s:g} s" if self.placement == "sliding" and self.step_s
               else self.placement)
        return f"{self.index} over {self.window_s:g} s windows ({how})"


def request_of(criterion) -> IndexRequest | None:
    """The request of a pointing criterion, None for other criteria."""
    if getattr(criterion, "index", None) is None:
        return None
    return IndexRequest(criterion.index, criterion.window_s, criterion.placement,
                        criterion.step_s, criterion.separation_s)


def _window_spec(req: IndexRequest):
    from ..pointing.windows import WindowSpec

    if req.window_s is None:
        return None
    return WindowSpec(req.window_s, req.placement, req.step_s)


def compute_index(req: IndexRequest, result) -> dict[str, np.ndarray]:
    """Per-window magnitudes of ``req`` over the run's exposure, arcsec, for every axis
    (``x``, ``y``, ``radial``, ``both-max``). Module-level: runs in the workers."""
    from ..pointing.simrun import sim_index_values

    iv = sim_index_values(result, req.index, _window_spec(req),
                          separation_s=req.separation_s)
    return {axis: np.ascontiguousarray(v, dtype=float) for axis, v in iv.values.items()}


def uses_exposure_statistics(req: IndexRequest, duration_s: float, settle_s: float,
                             rate_hz: int) -> bool:
    """True when the kernel's exposure statistics answer ``req`` (RPE / MPE on the LOS
    residual over one window that is the exposure): the run need not store its signals."""
    if req.index not in ("RPE", "MPE") or req.window_s is None:
        return False
    from ..pointing.windows import window_length

    return window_length(rate_hz, req.window_s) == window_length(rate_hz, duration_s - settle_s)


def pointing_product(req: IndexRequest, *, needs_signals: bool):
    """The campaign product computing ``req`` in each run."""
    from ..campaign.tasks import Product

    return Product(req.name, functools.partial(compute_index, req), needs_signals)


def psd_seeds(first_seed: int, taken, count: int = PSD_RUNS) -> list[int]:
    """``count`` fresh seeds for the PSD runs of a case whose Monte Carlo starts at
    ``first_seed``: from ``first_seed + PSD_SEED_OFFSET`` up, skipping every seed in
    ``taken`` (the Monte Carlo seeds of the scenario, of every case sharing it)."""
    taken = set(taken)
    out, s = [], int(first_seed) + PSD_SEED_OFFSET
    while len(out) < count:
        if s not in taken:
            out.append(s)
        s += 1
    return out


def compute_psd(window_s: tuple[float, ...], result) -> dict[str, np.ndarray]:
    """The run's residual PSD over its exposure (Welch, segments shorter than the run:
    :func:`fgs_verify.pointing.psd.segment_samples`) and, for each ``window_s``, the
    expected windowed variance and windowed-mean variance it implies (arcsec², per axis
    x, y; a closed window of ``round(Δt f_s) + 1`` samples enters as its span ``L / f_s``).
    The integrals use the full resolution; ``f_hz`` / ``psd_arcsec2_per_hz`` are log-binned
    (<= 200 points) for the figure; ``segment_s`` / ``segments`` say what was averaged.
    Module-level: runs in the workers."""
    from ..pointing import psd
    from ..pointing.series import from_result
    from ..pointing.windows import window_length

    try:
        s = from_result(result, error="performance")
        n = s.e_arcsec.shape[0]
        seg = psd.segment_samples(n, s.rate_hz, max(window_s))
        f, S = psd.welch_psd([s.e_arcsec], s.rate_hz, nperseg=seg)
    except ValueError:   # no series to analyse: the cross-check is evidence, never a verdict
        return {}
    spans = [window_length(s.rate_hz, w) / s.rate_hz for w in window_s]
    fb, Sb = _log_bins(f, S)
    welch = dict(periodogram=True)   # Welch bins: Parseval's sum, not a sampled density
    return {"window_s": np.asarray(window_s, dtype=float),
            "span_s": np.asarray(spans, dtype=float),
            "expected_var": np.array([psd.expected_windowed_variance(f, S, w, **welch)
                                      for w in spans], dtype=float),
            "expected_mean_var": np.array([psd.expected_window_mean_variance(f, S, w, **welch)
                                           for w in spans], dtype=float),
            "f_hz": fb, "psd_arcsec2_per_hz": Sb,
            "segment_s": np.array([seg / s.rate_hz], dtype=float),
            "segments": np.array([(n - seg) // (seg - seg // 2) + 1], dtype=float)}


def _log_bins(f: np.ndarray, S: np.ndarray, n: int = 200) -> tuple[np.ndarray, np.ndarray]:
    keep = f > 0
    f, S = f[keep], S[keep]
    if f.size <= n:
        return f, S
    edges = np.geomspace(f[0], f[-1] * (1 + 1e-12), n + 1)
    idx = np.clip(np.searchsorted(edges, f, side="right") - 1, 0, n - 1)
    counts = np.bincount(idx, minlength=n)
    ok = counts > 0
    fb = np.bincount(idx, weights=f, minlength=n)[ok] / counts[ok]
    Sb = np.stack([np.bincount(idx, weights=S[:, a], minlength=n)[ok] / counts[ok]
                   for a in range(S.shape[1])], axis=1)
    return fb, Sb


def psd_product(window_s: tuple[float, ...]):
    """The campaign product of the PSD cross-check (made by the :data:`PSD_RUNS` fresh-seed
    runs of a statistical RPE case; it needs the run's signals)."""
    from ..campaign.tasks import Product

    ws = tuple(sorted(set(float(w) for w in window_s)))
    name = PSD_PREFIX + hashlib.sha256(json.dumps(ws).encode()).hexdigest()[:12]
    return Product(name, functools.partial(compute_psd, ws), True)


# --- judging -----------------------------------------------------------------------------

def _quantile(values: np.ndarray, q: float) -> float:
    return float(np.quantile(values, q, method="inverted_cdf"))


def population_value(per_run: list[np.ndarray], interpretation: str, probability: float,
                     upper: bool) -> float:
    """The empirical P_C-quantile the interpretation counts (module docstring); for a lower
    limit (``>``, ``>=``) the (1 - P_C)-quantile."""
    q = probability if upper else 1.0 - probability
    worst = max if upper else min
    if interpretation == "mixed":
        return _quantile(np.concatenate(per_run), q)
    if interpretation == "temporal":
        return _quantile(np.array([_quantile(v, q) for v in per_run]), q)
    stacked = np.stack(per_run)                       # ensemble: (runs, positions)
    return worst(_quantile(stacked[:, j], q) for j in range(stacked.shape[1]))


@dataclass(frozen=True)
class StatisticalCheck:
    """A statistical criterion judged: verdict, value (metric unit), the statistics record
    (results.json ``statistics``) and the pooled per-window values for the report's CDF."""

    verdict: str
    value: float
    statistics: dict
    window_values: list[float]


#: Most per-window values kept per check for the report's empirical CDF.
MAX_CDF_POINTS = 2000


def judge_statistical(per_run: list[np.ndarray], link, *, capped_at: int | None = None
                      ) -> StatisticalCheck:
    """Judge ``link`` (a :class:`~fgs_verify.verify.project.ResolvedLink` with a
    statistical criterion) on each run's per-window values (metric unit)."""
    from ..pointing.statistics import verdict_from_windows

    crit = link.criterion
    runs = [np.asarray(v, dtype=float).ravel() for v in per_run]
    sv = verdict_from_windows(runs, link.threshold, link.operator, crit.interpretation,
                              crit.probability, crit.confidence)
    stats = sv.to_dict()
    if capped_at is not None:
        stats["capped_at_runs"] = int(capped_at)
    upper = link.operator in ("<", "<=")
    value = population_value(runs, crit.interpretation, crit.probability, upper)
    pooled = np.sort(np.concatenate(runs))
    if pooled.size > MAX_CDF_POINTS:
        pooled = np.quantile(pooled, np.linspace(0.0, 1.0, MAX_CDF_POINTS))
    return StatisticalCheck(sv.verdict, value, stats,
                            [float(f"{v:.6g}") for v in pooled])


def in_metric_unit(values_arcsec: np.ndarray, unit: str) -> np.ndarray:
    """Pointing values (arcsec) in the metric's unit."""
    return np.asarray(values_arcsec, dtype=float) * units.convert(
        units.parse_quantity("1 arcsec"), unit)


def _psds_with(psd_products, window_s: float) -> list[tuple[dict, int]]:
    """(PSD product, index of ``window_s`` in it) of each PSD run that computed one for it."""
    found = []
    for products in psd_products:
        for p in products or ():
            hit = [i for i, w in enumerate(p.get("window_s", ())) if abs(w - window_s) < 1e-9]
            if hit and "expected_var" in p:
                found.append((p, hit[0]))
                break
    return found


def cross_checks(case, runs, psd_products=()) -> list[dict]:
    """The frequency-domain cross-check of each statistical RPE criterion of ``case``: the
    PSD's expected windowed RMS (mean over the PSD runs: fresh seeds, Welch segments
    shorter than the run) beside the Monte Carlo one (all Monte Carlo runs), per axis, with
    a warning beyond 25 %; plus the mean binned PSD for the figure. ``runs``: the case's
    :class:`~.runner.RunOutcome` records; ``psd_products``: per PSD run, its PSD products
    (see :func:`psd_seeds`)."""
    from ..pointing.psd import compare_variances

    out: list[dict] = []
    done: dict[str, dict] = {}
    for link in case.links:
        req = request_of(link.criterion)
        if req is None or req.index != "RPE" or not link.is_statistical:
            continue
        if req.name in done:   # same index and window: one check, listing every criterion
            done[req.name]["criteria"].append(f"{link.requirement_id}#{link.criterion_id}")
            continue
        psds = _psds_with(psd_products, req.window_s)
        xy = [r.windows.get(("rpe-xy", req.name)) for r in runs if r.windows]
        xy = [v for v in xy if v is not None]
        if not xy or not psds:
            continue
        sx = np.concatenate([np.asarray(x) for x, _ in xy])
        sy = np.concatenate([np.asarray(y) for _, y in xy])
        mc_var = np.array([np.mean(sx ** 2), np.mean(sy ** 2)])
        pred = np.mean([p["expected_var"][i] for p, i in psds], axis=0)
        mean_var = np.mean([p["expected_mean_var"][i] for p, i in psds], axis=0)
        first, i = psds[0]
        record = compare_variances(pred, mc_var, mean_var, req.window_s,
                                   float(first["span_s"][i]), sx.size)
        seg_s = float(np.ravel(first.get("segment_s", [np.nan]))[0])
        n_seg = int(sum(float(np.ravel(p.get("segments", [1]))[0]) for p, _ in psds))
        record["message"] += (f" (PSD of {len(psds)} fresh run(s), not the Monte Carlo's: "
                              f"{n_seg} Welch segments of {seg_s:.4g} s)")
        record.update(criteria=[f"{link.requirement_id}#{link.criterion_id}"],
                      psd_runs=len(psds), psd_independent=True, segment_s=seg_s,
                      segments=n_seg, unit="arcsec",
                      f_hz=[float(f"{v:.6g}") for v in first["f_hz"]],
                      psd_arcsec2_per_hz=[[float(f"{v:.6g}") for v in row] for row in
                                          np.mean([p["psd_arcsec2_per_hz"] for p, _ in psds],
                                                  axis=0)])
        done[req.name] = record
        out.append(record)
    return out
