"""Validation against FGS-on telemetry: the closed loop's simulated counterpart of a record.

An FGS-on record (``meta fgs: on``) holds what the sensors saw with the loop closed: the
FSC centroids are the *residual* star position under control (camera mean as delivered,
noise and quantisation included) and the gyro the FGS-off sky rate. Its configuration is the
record's metadata (``controller``: p | pid | lqr, ``sensors``: fsc | fsc+gyro,
``elevation_deg``) unless a flag or the case's ``configuration`` says otherwise.

The simulation runs the same configuration closed loop for the record's span plus the
model's ``control.settle_s`` through :func:`fgs_verify.campaign.montecarlo.simulate_batch`
(the executors and the result cache), and each run's product (:func:`closed_loop_metrics`,
computed in the worker, cached with the run) is the record it would have written
(:func:`closed_loop_telemetry`: the kernel's delivered FSC centroids after the settling time,
and an ideal gyro: the true FGS-off rate at :data:`GYRO_RATE_HZ`), measured by the same
:func:`~fgs_verify.validation.metrics.record_metrics` as the data: per-axis RMS, ECSS RPE
over the record's windows, spectral peaks, band RMS and the FSC-gyro lag (under control the
lag is that of the residual against the FGS-off motion in 0.5-5 Hz: the loop's phase plus
the FSC latency, measured the same way on both sides). ``identify --example-data`` writes a
synthetic FGS-on record with the same function from one seed of the base model.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ..disturbance.telemetry_model import SensorSeries, Telemetry, _frozen
from ..errors import BuildError
from .metrics import record_metrics

#: Sample rate of the simulated record's ideal gyro (the true FGS-off rate, no noise), Hz.
GYRO_RATE_HZ = 100.0
#: Controllers and sensor modes an FGS-on record may name (meta ``controller``/``sensors``).
CONTROLLERS = ("p", "pid", "lqr")
SENSORS = ("fsc", "fsc+gyro")
#: Under control the residual is close to white: its strongest "peak" between 0.05 and 2 Hz
#: is a noise bin (~3x the band's median amplitude in 840 s records) unless a line survives
#: the loop. A record's peak is compared only when it stands this many times above the band's
#: median amplitude (lines of an FGS-off record stand 80-160x above it).
PEAK_MIN_PROMINENCE = 10.0
#: The FSC-gyro lag is compared only when the record's correlation at the lag is at least
#: this (under control it is ~0.02: the residual hardly correlates with the FGS-off motion).
LAG_MIN_CORRELATION = 0.5
#: Default tolerance of the lag of an FGS-on record, s: under control it is the phase of the
#: residual against the FGS-off motion (the loop plus the FSC latency), whose record-to-record
#: scatter is ~10 ms (840 s, P control); 50 ms catches a timing error that matters, not the
#: scatter (the FGS-off lag, the FSC latency itself, keeps its 5 ms).
LAG_TOLERANCE_S = 0.05
#: The configuration of ``identify --example-data``'s FGS-on record: SuperBIT's flight (its
#: proportional control on the fused FSC + gyro estimate; validation/VAL-SB-001.yaml).
EXAMPLE_CONTROLLER = "p"
EXAMPLE_SENSORS = "fsc+gyro"
#: Version of the product below (part of its cache name).
PRODUCT_VERSION = 1
FSC_NAME = "FSC"
GYRO_NAME = "GYRO"


def closed_loop_telemetry(result, *, pixel_scale_arcsec_per_px: float,
                          metadata: dict[str, str] | None = None) -> Telemetry:
    """The FGS-on record of one closed-loop run (``result``: a ``SimResult`` with stored
    signals and FSC frames): ``FSC`` (camera-mean centroid as delivered, px) at the delivery
    times after ``result.settle_s``, ``GYRO`` the true FGS-off rate (arcsec/s) at
    :data:`GYRO_RATE_HZ` over the same span."""
    if "delivery_s" not in result.frames:
        raise BuildError("an FGS-on record needs FSC frames: simulate with sensors fsc or "
                         "fsc+gyro")
    t = np.asarray(result.frames["delivery_s"].values, dtype=float)
    z = np.asarray(result.frames["centroid_arcsec"].values, dtype=float)
    keep = (t >= result.settle_s) & np.all(np.isfinite(z), axis=1)
    t, z = t[keep], z[keep]
    d = np.asarray(result.signals["input_arcsec"].values, dtype=float)
    rate = result.base_rate_hz
    step = max(1, round(rate / GYRO_RATE_HZ))
    k0 = math.ceil(result.settle_s * rate)
    ks = np.arange(k0, d.shape[0] - 1, step)
    g = (d[ks + 1] - d[ks]) * rate                    # the rate over each sampled tick
    sensors = (SensorSeries(FSC_NAME, "fsc", _frozen(t), _frozen(z / pixel_scale_arcsec_per_px)),
               SensorSeries(GYRO_NAME, "gyro", _frozen(ks / rate), _frozen(g)))
    return Telemetry(sensors=sensors, pixel_scale_arcsec_per_px=pixel_scale_arcsec_per_px,
                     synthetic=True, metadata=dict(metadata or {}))


def closed_loop_metrics(result, *, window_s: float, pixel_scale_arcsec_per_px: float
                        ) -> dict[str, float | None]:
    """The validation metrics of ``result``'s FGS-on record (a campaign product: JSON,
    NaN as None)."""
    tel = closed_loop_telemetry(result, pixel_scale_arcsec_per_px=pixel_scale_arcsec_per_px)
    return {k: (float(v) if math.isfinite(v) else None)
            for k, v in record_metrics(tel, window_s=window_s).items()}


def metrics_product(window_s: float, pixel_scale_arcsec_per_px: float):
    """The campaign product computing :func:`closed_loop_metrics` in the worker."""
    from ..campaign.tasks import Product

    fn = functools.partial(closed_loop_metrics, window_s=float(window_s),
                           pixel_scale_arcsec_per_px=float(pixel_scale_arcsec_per_px))
    return Product(f"validation_fgs_on_v{PRODUCT_VERSION}_w{window_s:g}_px"
                   f"{pixel_scale_arcsec_per_px:.17g}", fn)


def uninformative_metrics(tel: Telemetry) -> dict[str, str]:
    """The metrics an FGS-on record cannot inform (:data:`PEAK_MIN_PROMINENCE`,
    :data:`LAG_MIN_CORRELATION`), each with the reason; the others are compared."""
    from ..disturbance.analysis import (_mean_fsc, find_peaks, fsc_gyro_lag,
                                        sensor_angle_arcsec, windowed_amplitude_spectrum)

    out: dict[str, str] = {}
    t, xy = _mean_fsc(tel)
    spec = windowed_amplitude_spectrum(t, xy, (t.size - 1) / float(t[-1] - t[0]))
    f = spec.frequency_hz
    band = (f >= 0.05) & (f <= 2.0)
    for i, ax in enumerate("xy"):
        pk = find_peaks(spec, i)
        floor = float(np.median(spec.amplitude_arcsec[band, i])) if band.any() else 0.0
        ratio = pk[0].amplitude_arcsec / floor if pk and floor > 0 else 0.0
        if ratio < PEAK_MIN_PROMINENCE:
            out[f"peak_{ax}_hz"] = (f"no spectral line in the record: its strongest peak is "
                                    f"{ratio:.3g}x the 0.05-2 Hz median amplitude (< "
                                    f"{PEAK_MIN_PROMINENCE:g}x: a noise bin under control)")
    if tel.gyros:
        g = tel.gyros[0]
        try:
            corr = abs(float(fsc_gyro_lag(t, xy, g.t_s, sensor_angle_arcsec(tel, g))[2]))
        except Exception:      # too short an overlap: record_metrics has no lag either
            corr = float("nan")
        if not corr >= LAG_MIN_CORRELATION:
            out["lag_s"] = (f"the record's FSC-gyro correlation at the lag is {corr:.3g} (< "
                            f"{LAG_MIN_CORRELATION:g}): under control the residual does not "
                            "follow the FGS-off motion, the lag is not defined")
    return out


def record_configuration(tel: Telemetry, path, *, controller: str | None,
                         sensors: str | None, default_sensors: str) -> tuple[str, str]:
    """(controller, sensors) of an FGS-on record: the flags, else its metadata; a missing or
    unknown value is a located error naming the file and the field."""
    meta = tel.metadata
    ctl = controller if controller is not None else meta.get("controller", "").strip().lower()
    if not ctl:
        raise BuildError(f"{path}: meta controller: an FGS-on record must say which controller "
                         f"flew ({', '.join(CONTROLLERS)}), in its metadata or with "
                         "--controller")
    if ctl not in CONTROLLERS:
        raise BuildError(f"{path}: meta controller {ctl!r}: use one of {', '.join(CONTROLLERS)}")
    sen = sensors if sensors is not None else meta.get("sensors", "").strip().lower()
    sen = sen or (default_sensors if default_sensors in SENSORS else "fsc")
    if sen not in SENSORS:
        raise BuildError(f"{path}: meta sensors {sen!r}: an FGS-on record is closed through "
                         f"its FSCs: use one of {', '.join(SENSORS)}")
    if not tel.fsc:
        raise BuildError(f"{path}: no FSC sensor; an FGS-on record compares FSC centroids")
    return ctl, sen


def simulate_records(loaded, *, controller: str, sensors: str, span_s: float,
                     elevation_deg: float | None, seeds, window_s: float, executor=None,
                     cache=None) -> list[dict[str, float]]:
    """Each seed's :func:`closed_loop_metrics` of ``loaded`` under the record's configuration,
    through :func:`~fgs_verify.campaign.montecarlo.simulate_batch`."""
    from ..campaign.montecarlo import MonteCarloFailed, simulate_batch
    from ..sim.scenario import Scenario

    spec = loaded.spec if hasattr(loaded, "spec") else loaded
    settle = float(spec.control.settle_s)
    scenario = Scenario(controller=controller, sensors=sensors, duration_s=float(span_s + settle),
                        settle_s=settle, elevation_deg=elevation_deg)
    product = metrics_product(window_s, spec.sensors.fsc.pixel_scale_arcsec_per_px)
    try:
        recs = simulate_batch(loaded, scenario, seeds, executor=executor, cache=cache,
                              products=(product,))
    except MonteCarloFailed as exc:
        raise BuildError(f"the validation's closed-loop simulation failed: {exc}") from None
    return [{k: (math.nan if v is None else float(v)) for k, v in r.products[product.name].items()}
            for r in recs]


def synthetic_fgs_on_record(spec, *, duration_s: float, seed: int, controller: str | None = None,
                            sensors: str | None = None) -> Telemetry:
    """A synthetic FGS-on record of ``spec`` (``synthetic: true``): one closed-loop run of
    ``duration_s`` after the settling time under ``controller`` / ``sensors`` (default
    :data:`EXAMPLE_CONTROLLER`, :data:`EXAMPLE_SENSORS`), written by
    :func:`closed_loop_telemetry`; the metadata names the configuration and the truth."""
    from ..sim.api import simulate_scenario

    ctl = controller or EXAMPLE_CONTROLLER
    sen = sensors or EXAMPLE_SENSORS
    settle = float(spec.control.settle_s)
    res = simulate_scenario(spec, controller=ctl, sensors=sen, duration_s=duration_s + settle,
                            settle_s=settle, seed=seed)
    meta = {"generator": "fgs-verify identify example (FGS-on flight, closed loop)",
            "model": spec.name, "seed": str(seed), "fgs": "on", "controller": ctl,
            "sensors": sen, "elevation_deg": repr(res.elevation_deg),
            "duration_s": repr(float(duration_s)), "use": "validation",
            "truth_residual_std_mas_x": repr(res.metrics["residual_std_mas_x"]),
            "truth_residual_std_mas_y": repr(res.metrics["residual_std_mas_y"]),
            "gyro": f"ideal: the true FGS-off rate at {GYRO_RATE_HZ:g} Hz, no noise"}
    return closed_loop_telemetry(res, pixel_scale_arcsec_per_px=spec.sensors.fsc
                                 .pixel_scale_arcsec_per_px, metadata=meta)


__all__ = [
    "CONTROLLERS",
    "EXAMPLE_CONTROLLER",
    "EXAMPLE_SENSORS",
    "GYRO_RATE_HZ",
    "LAG_MIN_CORRELATION",
    "LAG_TOLERANCE_S",
    "PEAK_MIN_PROMINENCE",
    "SENSORS",
    "closed_loop_metrics",
    "closed_loop_telemetry",
    "metrics_product",
    "record_configuration",
    "simulate_records",
    "synthetic_fgs_on_record",
    "uninformative_metrics",
]
