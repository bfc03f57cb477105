"""Validation comparisons (ASME V&V 20-2009): E = S - D, u_val, verdict.

For each metric: S the simulation's value (the mean over Monte Carlo runs), D the data's,
E = S - D, and u_val = sqrt(u_num^2 + u_input^2 + u_D^2):

* u_num: the Monte Carlo scatter of S. Against one measured record (itself one
  realisation of a random process) it is the std of the metric over the runs (how far one
  record of that length falls from the expectation); against a published average it is
  the standard error of the mean over runs;
* u_input: the identified parameters' intervals propagated, one at a time (sigma = the 95 %
  half-width / 1.96), with common random numbers (:data:`DRIVERS`: the parameters the
  metrics depend on most); "not assessed" (0, with a note) when the model has none;
* u_D: the measurement's own resolution (the quantisation of a centroid, the frequency
  resolution of the record, the gyro sample period, the stated digits of a published figure).

Verdict with k = 2: ``pass`` when |E| + k u_val <= tolerance (the model error is within
the tolerance), ``fail`` when |E| - k u_val > tolerance, else ``inconclusive``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import BuildError
from ..spec.loader import LoadedModel
from .metrics import metric_unit, record_metrics

K_COVERAGE = 2.0
#: Default tolerances: ("relative", fraction of D) or ("absolute", value in the metric's unit).
DEFAULT_TOLERANCES = {"rms": ("relative", 0.30), "rpe": ("relative", 0.30),
                      "band": ("relative", 0.50), "peak": ("absolute", 0.01),
                      "lag": ("absolute", 0.005)}
#: Identified parameters propagated into u_input (record validation), by --set path prefix.
DRIVERS = ("disturbance.target_rms_arcsec.x", "disturbance.target_rms_arcsec.y",
           "disturbance.lines.0.frequency_hz", "disturbance.lines.0.quality_factor",
           "disturbance.lines.1.frequency_hz", "disturbance.lines.2.frequency_hz",
           "sensors.fsc.latency_s")


@dataclass(frozen=True)
class MetricComparison:
    """One metric's comparison (module docstring); values in ``unit``."""

    metric: str
    unit: str
    simulated: float
    measured: float
    u_num: float
    u_input: float
    u_data: float
    tolerance: float
    notes: tuple[str, ...] = field(default_factory=tuple)

    @property
    def error(self) -> float:
        return self.simulated - self.measured

    @property
    def u_val(self) -> float:
        return math.sqrt(self.u_num ** 2 + self.u_input ** 2 + self.u_data ** 2)

    @property
    def verdict(self) -> str:
        return verdict_of(self.error, self.u_val, self.tolerance)

    def to_json(self) -> dict:
        return {"metric": self.metric, "unit": self.unit, "simulated": self.simulated,
                "measured": self.measured, "error": self.error,
                "uncertainty": self.u_val, "u_num": self.u_num, "u_input": self.u_input,
                "u_data": self.u_data, "k": K_COVERAGE, "tolerance": self.tolerance,
                "verdict": self.verdict, "notes": list(self.notes)}


def verdict_of(error: float, u_val: float, tolerance: float, k: float = K_COVERAGE) -> str:
    """pass / fail / inconclusive (module docstring); a non-finite value is inconclusive."""
    if not all(math.isfinite(v) for v in (error, u_val, tolerance)):
        return "inconclusive"
    if abs(error) + k * u_val <= tolerance:
        return "pass"
    if abs(error) - k * u_val > tolerance:
        return "fail"
    return "inconclusive"


def overall_verdict(rows) -> str:
    """fail if any metric fails, inconclusive if any is, else pass (no metric: inconclusive)."""
    vs = [r.verdict for r in rows]
    if not vs:
        return "inconclusive"
    return "fail" if "fail" in vs else "inconclusive" if "inconclusive" in vs else "pass"


def tolerance_for(metric: str, measured: float, overrides: dict[str, float] | None = None
                  ) -> float:
    """The tolerance of ``metric`` (``overrides`` by metric name or family win)."""
    fam = metric.split("_", 1)[0]
    for key in (metric, fam):
        if overrides and key in overrides:
            return float(overrides[key])
    kind, v = DEFAULT_TOLERANCES.get(fam, ("relative", 0.3))
    return v * abs(measured) if kind == "relative" else v


def _identified_sigmas(spec) -> dict[str, float]:
    out = {}
    for path, rec in spec.pedigree.parameters.items():
        if rec.pedigree == "identified" and rec.interval_95 and path in DRIVERS:
            lo, hi = rec.interval_95
            if hi > lo:
                out[path] = (hi - lo) / (2 * 1.959963984540054)
    return out


def _perturbed(loaded: LoadedModel, path: str, delta: float):
    from ..spec.model import ModelSpec
    from ..spec.overrides import Override, override_data, parse_path
    from ..spec.validation import validate_document
    from ..spec.yaml_source import YamlDocument

    keys = parse_path(path)
    node = loaded.document.data
    for k in keys:
        node = node[k]
    data = override_data(loaded.document.data, [Override(keys, float(node) + delta)])
    return validate_document(YamlDocument(path=loaded.path, data=data), ModelSpec)


def validate_record(loaded: LoadedModel, data_path, *, runs: int = 8, seed: int = 0,
                    window_s: float = 60.0, tolerances: dict[str, float] | None = None,
                    propagate: bool = True, fgs: str | None = None,
                    controller: str | None = None, sensors: str | None = None,
                    executor=None, cache=None) -> tuple[list[MetricComparison], dict]:
    """Compare ``loaded`` with a telemetry record (module docstring); returns the
    comparisons and the configuration used. ``fgs`` (on | off; None: the record's ``meta
    fgs``, default off), ``controller`` and ``sensors`` (FGS on; None: the record's
    metadata) state the record's configuration; an FGS-on record is simulated closed loop
    (:mod:`.fgs_on`) through the campaign (``executor``, ``cache``)."""
    from ..disturbance.telemetry import read_telemetry

    tel = read_telemetry(data_path).telemetry
    if not tel.fsc:
        raise BuildError(f"{data_path}: no FSC sensor; the validation compares FSC records")
    state = (fgs if fgs is not None else tel.metadata.get("fgs", "off")).strip().lower()
    if state not in ("off", "on", ""):
        raise BuildError(f"{data_path}: meta fgs is {state!r}; use 'on' (closed loop: give "
                         "meta controller and sensors) or 'off' (open loop)")
    if runs < 2:
        raise BuildError(f"--runs must be >= 2 (the Monte Carlo scatter), got {runs}")
    fsc = tel.fsc[0]
    duration = float(fsc.t_s[-1] - fsc.t_s[0])
    if duration < 2.0 * window_s:
        raise BuildError(f"{data_path}: the record spans {duration:.3g} s, shorter than two "
                         f"RPE windows of {window_s:g} s")
    try:
        elev = float(tel.metadata.get("elevation_deg",
                                      loaded.spec.disturbance.default_elevation_deg))
    except ValueError:
        raise BuildError(f"{data_path}: meta elevation_deg "
                         f"{tel.metadata.get('elevation_deg')!r} is not a number of degrees "
                         "(0..90)") from None
    if not 0.0 <= elev <= 90.0:
        raise BuildError(f"{data_path}: meta elevation_deg {elev:g} must be within [0, 90] deg")
    measured = record_metrics(tel, window_s=window_s)
    seeds = [seed + k for k in range(runs)]
    skipped: dict[str, str] = {}
    if state == "on":
        from .fgs_on import record_configuration, simulate_records, uninformative_metrics

        ctl, sen = record_configuration(tel, data_path, controller=controller, sensors=sensors,
                                        default_sensors=loaded.spec.control.default_sensors)
        skipped = {m: why for m, why in uninformative_metrics(tel).items() if m in measured}
        measured = {m: v for m, v in measured.items() if m not in skipped}

        def simulate(model, seeds_):
            return simulate_records(model, controller=ctl, sensors=sen, span_s=duration,
                                    elevation_deg=elev, seeds=seeds_, window_s=window_s,
                                    executor=executor, cache=cache)
        config = {"fgs": "on", "controller": ctl, "sensors": sen}
    else:
        from ..disturbance.synthetic import synthesize_flight

        def simulate(model, seeds_):
            spec = model.spec if hasattr(model, "spec") else model
            return [record_metrics(synthesize_flight(spec, duration_s=duration, seed=s,
                                                     elevation_deg=elev), window_s=window_s)
                    for s in seeds_]
        config = {"fgs": "off"}
    sims = simulate(loaded, seeds)
    sigmas = _identified_sigmas(loaded.spec) if propagate else {}
    n_crn = min(2, runs)
    contrib: dict[str, list[float]] = {m: [] for m in measured}
    for path, sigma in sigmas.items():
        pert = simulate(_perturbed(loaded, path, sigma), seeds[:n_crn])
        for m in measured:
            d = np.mean([p.get(m, np.nan) - s.get(m, np.nan)
                         for p, s in zip(pert, sims[:n_crn], strict=True)])
            contrib[m].append(float(d))
    q_arcsec = loaded.spec.sensors.fsc.quantum_arcsec
    rows = []
    for m, d in measured.items():
        vals = np.array([s.get(m, np.nan) for s in sims])
        vals = vals[np.isfinite(vals)]
        if vals.size < 2 or not math.isfinite(d):
            continue
        notes = []
        if m.startswith("peak"):
            u_d = 1.0 / duration / math.sqrt(12.0)
        elif m == "lag_s":
            g = tel.gyros[0]
            u_d = float(np.median(np.diff(g.t_s))) / math.sqrt(12.0)
        else:
            u_d = q_arcsec / math.sqrt(12.0) / math.sqrt(fsc.samples)
        u_in = math.sqrt(sum(c * c for c in contrib[m] if math.isfinite(c)))
        if not sigmas:
            notes.append("no identified parameter intervals: u_input not assessed")
        tol = tolerance_for(m, d, tolerances)
        stated_lag = bool(tolerances and {"lag", "lag_s"} & set(tolerances))
        if state == "on" and m == "lag_s" and not stated_lag:
            from .fgs_on import LAG_TOLERANCE_S

            tol = LAG_TOLERANCE_S
            notes.append(f"FGS on: the lag is the loop's phase plus the FSC latency; default "
                         f"tolerance {LAG_TOLERANCE_S:g} s")
        rows.append(MetricComparison(m, metric_unit(m), float(vals.mean()), float(d),
                                     float(vals.std(ddof=1)), u_in, u_d, tol, tuple(notes)))
    config.update({"duration_s": duration, "elevation_deg": elev, "runs": runs,
                   "seed": seed, "window_s": window_s, "propagated": sorted(sigmas),
                   "synthetic_data": tel.synthetic, "not_compared": skipped})
    return rows, config


READINGS = {
    "radial_rms": lambda sx, sy: math.hypot(sx, sy),
    "per_axis_mean": lambda sx, sy: 0.5 * (sx + sy),
    "per_axis_max": lambda sx, sy: max(sx, sy),
}


def validate_reference(loaded: LoadedModel, *, value_arcsec: float, resolution_arcsec: float,
                       reading: str, tolerance_arcsec: float, controller: str, sensors: str,
                       duration_s: float, runs: int, seed: int,
                       elevation_deg: float | None = None, jobs: int = 1
                       ) -> tuple[list[MetricComparison], dict]:
    """Compare the model's closed-loop "image stability" over the exposure window with a
    published average (the SuperBIT flight figure), under the reading ``reading`` of
    :data:`READINGS` applied to the per-axis residual std of each run."""
    from ..campaign.executors import ExecutorSpec
    from ..campaign.montecarlo import MonteCarloFailed, simulate_batch
    from ..sim.scenario import Scenario

    if reading not in READINGS:
        raise BuildError(f"reading {reading!r}: use one of {', '.join(READINGS)}")
    scenario = Scenario(controller=controller, sensors=sensors, duration_s=duration_s,
                        elevation_deg=elevation_deg)
    executor = ExecutorSpec("processes", jobs) if jobs > 1 else ExecutorSpec()
    try:
        res = simulate_batch(loaded, scenario, [seed + k for k in range(runs)],
                             executor=executor)
    except MonteCarloFailed as exc:
        raise BuildError(f"the validation's simulation failed: {exc}") from None
    vals = np.array([READINGS[reading](r.metrics["residual_std_mas_x"] / 1000.0,
                                       r.metrics["residual_std_mas_y"] / 1000.0) for r in res])
    notes = ["the figure is an average over exposures: u_num is the standard error of the "
             "Monte Carlo mean"]
    ident = [p for p, r in loaded.spec.pedigree.parameters.items() if r.pedigree == "identified"]
    if not ident:
        notes.append("no identified parameter intervals: u_input not assessed")
    row = MetricComparison(f"image_stability_{reading}_arcsec", "arcsec", float(vals.mean()),
                           float(value_arcsec), float(vals.std(ddof=1) / math.sqrt(vals.size)),
                           0.0, resolution_arcsec / math.sqrt(12.0), float(tolerance_arcsec),
                           tuple(notes))
    config = {"fgs": "on", "controller": controller, "sensors": sensors,
              "duration_s": duration_s, "runs": runs, "seed": seed, "reading": reading,
              "exposure_window_s": float(res[0].metrics["exposure_window_s"]),
              "per_run_arcsec": [float(v) for v in vals]}
    return [row], config


__all__ = [
    "DEFAULT_TOLERANCES",
    "K_COVERAGE",
    "READINGS",
    "MetricComparison",
    "overall_verdict",
    "tolerance_for",
    "validate_record",
    "validate_reference",
    "verdict_of",
]
