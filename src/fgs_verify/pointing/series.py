"""Error series to compute pointing indices on: a saved simulation or FSC telemetry.

**Saved simulation** (``fgs-verify simulate ... --save FILE.npz``; format
``fgs-verify simulation v1``), written atomically by :func:`save_simulation`:

==========================  =========  =====================================================
array                       shape      meaning
==========================  =========  =====================================================
``format``                  ()         the magic string :data:`SIM_MAGIC`
``time_s``                  (N,)       tick times ``k / base_rate_hz``, s
``residual_arcsec``         (N, 2)     true LOS residual (FGS on): the performance error
``estimate_arcsec``         (N, 2)     the controller's estimate of that residual
``knowledge_error_arcsec``  (N, 2)     ``estimate - residual``: the knowledge error
``input_arcsec``            (N, 2)     the jitter with the FGS off
``base_rate_hz``            ()         tick rate, Hz
``settle_s``, ``duration_s``  ()       exposure window ``[settle_s, duration_s]``
``metadata_json``           ()         model, controller, sensors, seed, elevation_deg,
                                       disturbance, controller_rate_hz, warnings, metrics
==========================  =========  =====================================================

In the kernel the estimate is ``ed + y`` and the residual ``d + y`` (``y`` the FSM image
shift, taken as known), so the knowledge error is ``ed - d``, the error of the estimated
FGS-off star position: 0 for ``sensors=ideal``, the held-frame error for ``fsc``, the
Kalman estimate's error for ``fsc+gyro``.

**Telemetry** (``fgs-verify telemetry v1``): one FSC's centroid in sky arcsec (px times the
file's plate scale). No target is recorded in the file, so the pointing error is the
centroid minus its mean over the file (stated in :attr:`ErrorSeries.reference`); the MPE of
a window spanning the whole file is then 0 by construction. FSC frame times are irregular,
so windows are placed in time on the actual samples (:mod:`.windows`).
"""

from __future__ import annotations

import json
import os
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..file_modes import follow_umask
from .windows import PointingError

SIM_MAGIC = "fgs-verify simulation v1"
_PAIRS = ("residual_arcsec", "estimate_arcsec", "knowledge_error_arcsec", "input_arcsec")

ERRORS = ("performance", "knowledge", "input")


@dataclass(frozen=True)
class ErrorSeries:
    """An error time series: ``e_arcsec`` (n, 2) (x, y) arcsec; ``rate_hz`` for uniform
    samples (``t_s`` then the tick times) or None for irregular ones at ``t_s`` (n,) s;
    ``source`` ``simulation`` | ``telemetry``; ``error`` performance | knowledge | input;
    ``reference`` what the error is relative to; ``label`` for titles."""

    e_arcsec: np.ndarray
    t_s: np.ndarray
    rate_hz: float | None
    source: str
    error: str
    reference: str
    label: str
    metadata: dict = field(default_factory=dict)

    @property
    def samples(self) -> int:
        return int(self.e_arcsec.shape[0])

    @property
    def duration_s(self) -> float:
        return float(self.t_s[-1] - self.t_s[0]) if self.samples > 1 else 0.0


def save_simulation(result, path: str | Path) -> Path:
    """Write a :class:`~fgs_verify.sim.result.SimResult` run with its signals stored as a
    ``.npz`` (see the module docstring), atomically (temporary file, then rename)."""
    p = Path(path)
    if p.suffix.lower() != ".npz":
        raise PointingError(f"{p}: a saved simulation must be a .npz file")
    sig = getattr(result, "signals", {}) or {}
    missing = [k for k in ("residual_arcsec", "estimate_arcsec", "input_arcsec")
               if k not in sig]
    if missing or np.asarray(result.time_s).size == 0:
        raise PointingError(f"{p}: the run was made without its signals "
                            f"(store_signals=True is needed to save it)")
    res = np.asarray(sig["residual_arcsec"].values, dtype=float)
    est = np.asarray(sig["estimate_arcsec"].values, dtype=float)
    meta = {"model": result.model, "controller": result.controller, "sensors": result.sensors,
            "seed": int(result.seed), "elevation_deg": result.elevation_deg,
            "disturbance": result.disturbance,
            "controller_rate_hz": int(result.controller_rate_hz),
            "warnings": list(result.warnings),
            "metrics": {k: float(v) for k, v in result.metrics.items()}}
    arrays = {"format": np.array(SIM_MAGIC), "time_s": np.asarray(result.time_s, dtype=float),
              "residual_arcsec": res, "estimate_arcsec": est,
              "knowledge_error_arcsec": est - res,
              "input_arcsec": np.asarray(sig["input_arcsec"].values, dtype=float),
              "base_rate_hz": np.array(float(result.base_rate_hz)),
              "settle_s": np.array(float(result.settle_s)),
              "duration_s": np.array(float(result.duration_s)),
              "metadata_json": np.array(json.dumps(meta, allow_nan=True))}
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".tmp")
        follow_umask(fd)
    except OSError as exc:
        raise PointingError(f"{p}: cannot write the saved simulation: {exc}") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **arrays)
        os.replace(tmp, p)
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise PointingError(f"{p}: cannot write the saved simulation: {exc}") from None
        raise
    return p


def _exposure_start(settle_s: float, rate_hz: float) -> int:
    """First tick of the exposure window, as the simulator counts it (``ceil(settle f)``)."""
    return int(np.ceil(settle_s * rate_hz - 1e-9))


_WHAT = {"performance": "true LOS residual", "knowledge": "estimate minus true residual",
         "input": "FGS-off jitter"}


def _sim_series(t: np.ndarray, e: np.ndarray, rate: float, settle: float, error: str,
                meta: dict, exposure_only: bool) -> ErrorSeries:
    k0 = _exposure_start(settle, rate) if exposure_only else 0
    span = f"exposure window t >= {settle:g} s" if exposure_only and k0 > 0 else "whole run"
    label = (f"{meta.get('model', '?')} {meta.get('controller', '?')} "
             f"{meta.get('sensors', '?')} seed {meta.get('seed', '?')}")
    return ErrorSeries(np.ascontiguousarray(e[k0:]), t[k0:], rate, "simulation", error,
                       f"{_WHAT[error]} about the target (0), {span}", label,
                       {**meta, "settle_s": settle, "base_rate_hz": rate})


def from_result(result, *, error: str = "performance",
                exposure_only: bool = True) -> ErrorSeries:
    """The ``error`` series of an in-memory ``SimResult`` run with its signals stored (see
    :func:`read_simulation` for the errors and the window)."""
    if error not in ERRORS:
        raise PointingError(f"error must be one of {', '.join(ERRORS)}, got {error!r}")
    sig = getattr(result, "signals", {}) or {}
    if "residual_arcsec" not in sig or np.asarray(result.time_s).size == 0:
        raise PointingError("the run was made without its signals (store_signals=True is "
                            "needed for windows other than the whole exposure)")
    res = np.asarray(sig["residual_arcsec"].values, dtype=float)
    e = {"performance": lambda: res, "input": lambda: sig["input_arcsec"].values,
         "knowledge": lambda: np.asarray(sig["estimate_arcsec"].values) - res}[error]()
    meta = {"model": result.model, "controller": result.controller,
            "sensors": result.sensors, "seed": int(result.seed)}
    return _sim_series(np.asarray(result.time_s, dtype=float), np.asarray(e, dtype=float),
                       float(result.base_rate_hz), float(result.settle_s), error, meta,
                       exposure_only)


def is_saved_simulation(path: str | Path) -> bool:
    """True when ``path`` is an NPZ whose ``format`` array is :data:`SIM_MAGIC`."""
    p = Path(path)
    if p.suffix.lower() != ".npz" or not p.is_file() or not zipfile.is_zipfile(p):
        return False
    try:
        with np.load(p, allow_pickle=False) as z:
            return "format" in z.files and str(z["format"]) == SIM_MAGIC
    except (OSError, ValueError, EOFError, zipfile.BadZipFile):
        return False


def _sim_error(p: Path, array: str | None, msg: str) -> PointingError:
    where = f"{p}: array '{array}':" if array else f"{p}:"
    return PointingError(f"{where} {msg}")


def read_simulation(path: str | Path, *, error: str = "performance",
                    exposure_only: bool = True) -> ErrorSeries:
    """The ``error`` series (performance: the residual; knowledge: estimate - residual;
    input: the FGS-off jitter) of a saved simulation, over the exposure window
    ``t >= settle_s`` (the simulator's metric window) unless ``exposure_only`` is False."""
    if error not in ERRORS:
        raise PointingError(f"error must be one of {', '.join(ERRORS)}, got {error!r}")
    p = Path(path)
    try:
        with np.load(p, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except FileNotFoundError:
        raise _sim_error(p, None, "file not found") from None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise _sim_error(p, None, f"cannot read the saved simulation: {exc}") from None
    if str(arrays.get("format", "")) != SIM_MAGIC:
        raise _sim_error(p, "format", f"not a saved simulation (expected {SIM_MAGIC!r})")
    for key in ("time_s", "base_rate_hz", "settle_s", *_PAIRS):
        if key not in arrays:
            raise _sim_error(p, key, "missing (write the file with fgs-verify simulate "
                                     "--save)")
    t = np.asarray(arrays["time_s"], dtype=float)
    rate = float(arrays["base_rate_hz"])
    settle = float(arrays["settle_s"])
    if t.ndim != 1 or t.shape[0] < 2:
        raise _sim_error(p, "time_s", f"expected (N,) with N >= 2, got {t.shape}")
    if not (np.isfinite(rate) and rate > 0):
        raise _sim_error(p, "base_rate_hz", f"must be a positive rate, got {rate!r}")
    key = {"performance": "residual_arcsec", "knowledge": "knowledge_error_arcsec",
           "input": "input_arcsec"}[error]
    e = np.asarray(arrays[key], dtype=float)
    if e.shape != (t.shape[0], 2):
        raise _sim_error(p, key, f"shape {e.shape} does not match time_s {t.shape} "
                                 "(expected (N, 2))")
    bad = ~np.isfinite(e).all(axis=1)
    if bad.any():
        raise _sim_error(p, key, f"non-finite value at row {int(np.flatnonzero(bad)[0])}")
    try:
        meta = json.loads(str(arrays.get("metadata_json", "{}")))
    except json.JSONDecodeError as exc:
        raise _sim_error(p, "metadata_json", f"invalid JSON: {exc}") from None
    if _exposure_start(settle, rate) >= t.shape[0] - 1:
        raise _sim_error(p, "settle_s", f"settle_s = {settle:g} s leaves no exposure window")
    return _sim_series(t, e, rate, settle, error, meta, exposure_only)


def from_telemetry(telemetry, *, sensor: str | None = None) -> ErrorSeries:
    """One FSC of a :class:`~fgs_verify.disturbance.telemetry.Telemetry` (``sensor`` None:
    the first FSC) as an error series in arcsec relative to its mean over the file."""
    cams = telemetry.fsc
    if not cams:
        raise PointingError(f"no FSC sensor in the file (declared: "
                            f"{', '.join(telemetry.names) or 'none'})")
    name = cams[0].name if sensor is None else sensor
    if name not in [c.name for c in cams]:
        raise PointingError(f"--sensor {name!r} is not an FSC of the file; FSC sensors: "
                            f"{', '.join(c.name for c in cams)}")
    s = telemetry.sensor(name)
    xy = np.asarray(telemetry.fsc_arcsec(name), dtype=float)
    e = np.ascontiguousarray(xy - xy.mean(axis=0))
    meta = {"sensor": name, "synthetic": bool(telemetry.synthetic),
            "pixel_scale_arcsec_per_px": telemetry.pixel_scale_arcsec_per_px,
            **{f"meta.{k}": v for k, v in telemetry.metadata.items()}}
    return ErrorSeries(e, np.asarray(s.t_s, dtype=float), None, "telemetry", "performance",
                       f"{name} centroid minus its mean over the file (no target is "
                       "recorded in telemetry)", name, meta)
