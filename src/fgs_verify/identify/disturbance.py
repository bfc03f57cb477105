"""The jitter spectrum from FGS-off telemetry: Whittle likelihood in the model's structure.

Data: the mean of the FSC centroids (sky arcsec), linearly resampled at the mean frame rate
fs, mean removed; the one-sided periodogram I_a(f_k) = 2 |X_k|^2 / (fs N) per axis a, at
f_k in (0, f_max], f_max = min(2.5 Hz, 0.4 fs). Model PSD per focal-plane axis::

    S_a(f) = T(f) sum_c v_ca s_c(f) + n_a,    T(f) = sinc^2(f t_exp) sinc^4(f / fs)

with s_c the unit-variance one-sided PSD of each component of the model
(:mod:`fgs_verify.disturbance.jitter`: a line is a 2nd-order band-pass of centre f0 and
-3 dB width f0/Q, the drift a first-order low-pass at its corner, the floor a 2nd-order
Butterworth low-pass, its bandwidth kept from the base model), v_ca its variance on axis a,
n_a the white measurement floor (centroid noise, not written to the model) and T the
FSC exposure average and the linear resampling. Negative log-likelihood (Whittle)
sum_a sum_k [log S_a + I_a / S_a], minimised over log-parameters (line f0, Q, drift corner,
every v_ca, n_a) by L-BFGS-B; covariance = the inverse Fisher information of the Whittle
likelihood, F = sum_k (d log S / d theta)(d log S / d theta)^T.

Written back into the model's structure: line frequencies and Q, drift corner, the weights
(elevation axis -> pitch; cross-elevation axis -> yaw and roll, keeping the base model's
roll/yaw ratio: one elevation cannot separate them, a named assumption), and
``target_rms_arcsec`` = the fitted model's expected std over ``calibration_window_s`` at the
record's elevation (``calibration_elevation_deg`` is set to it). A line of quality Q has a
correlation time ~ Q / (pi f0): an 840 s record holds a few dozen of it, so the record's own
RMS (quality ``record_std_arcsec``) scatters ~15 % about the model's expectation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from ..disturbance.analysis import _mean_fsc
from ..disturbance.jitter import base_rate_hz, expected_gains
from ..disturbance.projection import AXIS_MAPS
from ..disturbance.telemetry_model import Telemetry
from ..spec.disturbance import DisturbanceSpec
from ..spec.model import ModelSpec
from .result import Z95, Identified, IdentificationError

#: Shortest FGS-off record, s (a few pendulation correlation times).
MIN_RECORD_S = 120.0
#: Widest log half-width of a weight's interval (beyond it the record does not bound it).
MAX_LOG_HALF_WIDTH = 20.0


def unit_psd(kind: str, f: np.ndarray, a: float, b: float = 0.0) -> np.ndarray:
    """Unit-variance one-sided PSD (1/Hz) of a component: ``line`` (a = f0, b = Q),
    ``drift`` (a = corner), ``broadband`` (a = bandwidth)."""
    w = 2.0 * np.pi * f
    if kind == "line":
        w0, bw = 2.0 * np.pi * a, 2.0 * np.pi * a / b
        h2 = (bw * w) ** 2 / ((w0 * w0 - w * w) ** 2 + (bw * w) ** 2)
        return 2.0 * h2 / (bw / 2.0)
    wc = 2.0 * np.pi * a
    if kind == "drift":
        return 2.0 / (1.0 + (w / wc) ** 2) / (wc / 2.0)
    h2 = wc ** 4 / ((wc * wc - w * w) ** 2 + 2.0 * (wc * w) ** 2)
    return 2.0 * h2 / (wc / (2.0 * math.sqrt(2.0)))


@dataclass(frozen=True)
class _Layout:
    """Which entries of the parameter vector are what."""

    n_lines: int
    has_drift: bool
    has_floor: bool

    @property
    def n_comp(self) -> int:
        return self.n_lines + int(self.has_drift) + int(self.has_floor)

    @property
    def n_shape(self) -> int:
        return 2 * self.n_lines + int(self.has_drift)

    def v_index(self, comp: int, axis: int) -> int:
        return self.n_shape + axis * self.n_comp + comp

    def noise_index(self, axis: int) -> int:
        return self.n_shape + 2 * self.n_comp + axis

    @property
    def size(self) -> int:
        return self.n_shape + 2 * self.n_comp + 2


@dataclass(frozen=True)
class WhittleFit:
    theta: np.ndarray          # log-parameters
    cov: np.ndarray
    layout: _Layout
    bandwidth_hz: float
    record_std_arcsec: tuple[float, float]
    frequencies: int
    nll: float


def _shapes(theta, layout: _Layout, f, bandwidth_hz) -> np.ndarray:
    """(C, F) unit PSDs of the components for log-parameters ``theta``."""
    p = np.exp(theta[:layout.n_shape])
    shapes = []
    for i in range(layout.n_lines):
        shapes.append(unit_psd("line", f, p[2 * i], p[2 * i + 1]))
    if layout.has_drift:
        shapes.append(unit_psd("drift", f, p[2 * layout.n_lines]))
    if layout.has_floor:
        shapes.append(unit_psd("broadband", f, bandwidth_hz))
    return np.array(shapes)


def _shapes_moved(theta, j: int, sh: np.ndarray, layout: _Layout, f) -> np.ndarray:
    """:func:`_shapes` of ``theta`` when only its shape parameter ``j`` (< ``n_shape``)
    differs from the parameters ``sh`` was computed for: ``sh`` with the one row ``j`` drives
    computed again (bit for bit what :func:`_shapes` gives; the other rows are not)."""
    p = np.exp(theta[:layout.n_shape])
    out = sh.copy()
    if j < 2 * layout.n_lines:
        i = j // 2
        out[i] = unit_psd("line", f, p[2 * i], p[2 * i + 1])
    else:
        out[layout.n_lines] = unit_psd("drift", f, p[2 * layout.n_lines])
    return out


def _psd(theta, layout: _Layout, f, transfer, bandwidth_hz, sh=None) -> np.ndarray:
    """(2, F) model PSD for log-parameters ``theta``."""
    p = np.exp(theta)
    if sh is None:
        sh = _shapes(theta, layout, f, bandwidth_hz)
    out = np.empty((2, f.size))
    for a in range(2):
        v = p[layout.v_index(0, a):layout.v_index(0, a) + layout.n_comp]
        out[a] = transfer * (v @ sh) + p[layout.noise_index(a)]
    return out


def fit_whittle(path, tel: Telemetry, base: DisturbanceSpec, *, exposure_s: float,
                f_max_hz: float = 2.5) -> WhittleFit:
    """Whittle fit of the FSC mean of an FGS-off record (module docstring)."""
    if not tel.fsc:
        raise IdentificationError(f"{path}: no FSC sensor; the disturbance needs FGS-off "
                                  "FSC centroids")
    t, xy = _mean_fsc(tel)
    span = float(t[-1] - t[0])
    if span < MIN_RECORD_S:
        raise IdentificationError(f"{path}: the FSC record spans {span:.3g} s; the "
                                  f"disturbance spectrum needs at least {MIN_RECORD_S:g} s")
    fs = (t.size - 1) / span
    n = t.size
    grid = t[0] + np.arange(n) / fs
    y = np.stack([np.interp(grid, t, xy[:, i]) for i in range(2)], axis=1)
    y = y - y.mean(axis=0)
    rec_std = tuple(float(v) for v in y.std(axis=0))
    spec = np.fft.rfft(y, axis=0)
    f = np.fft.rfftfreq(n, 1.0 / fs)
    per = 2.0 * np.abs(spec) ** 2 / (fs * n)
    sel = (f > 0) & (f <= min(f_max_hz, 0.4 * fs))
    f, per = f[sel], per[sel].T                       # (F,), (2, F)
    if f.size < 50:
        raise IdentificationError(f"{path}: only {f.size} periodogram frequencies below "
                                  f"{min(f_max_hz, 0.4 * fs):.3g} Hz; the record is too short")
    transfer = np.sinc(f * exposure_s) ** 2 * np.sinc(f / fs) ** 4
    lay = _Layout(len(base.lines), base.drift is not None, base.broadband is not None)
    bw = base.broadband.bandwidth_hz if base.broadband is not None else 1.0
    x_axis, _ = AXIS_MAPS[base.focal_plane_axes]
    el, xel = (0, 1) if x_axis == "el" else (1, 0)
    theta0 = np.zeros(lay.size)
    weights = []
    for i, ln in enumerate(base.lines):
        theta0[2 * i], theta0[2 * i + 1] = math.log(ln.frequency_hz), math.log(ln.quality_factor)
        weights.append(ln.weight)
    if base.drift is not None:
        theta0[2 * lay.n_lines] = math.log(base.drift.corner_hz)
        weights.append(base.drift.weight)
    if base.broadband is not None:
        weights.append(base.broadband.weight)
    for a, var in ((el, rec_std[el] ** 2), (xel, rec_std[xel] ** 2)):
        w2 = np.array([w.pitch ** 2 if a == el else w.yaw ** 2 + w.roll ** 2 for w in weights])
        w2 = np.maximum(w2 / max(w2.sum(), 1e-300), 1e-3)
        for c in range(lay.n_comp):
            theta0[lay.v_index(c, a)] = math.log(var * w2[c])
        theta0[lay.noise_index(a)] = math.log(max(float(np.median(per[a, -20:])), 1e-12))
    lo = np.full(lay.size, -60.0)
    hi = np.full(lay.size, 20.0)
    for i, ln in enumerate(base.lines):     # each line stays near its own frequency
        lo[2 * i], hi[2 * i] = math.log(ln.frequency_hz / 1.3), math.log(ln.frequency_hz * 1.3)
        lo[2 * i + 1], hi[2 * i + 1] = math.log(0.5), math.log(1000.0)
    if base.drift is not None:
        k = 2 * lay.n_lines
        lo[k], hi[k] = math.log(1e-4), math.log(10.0)

    def nll(theta):
        """Whittle NLL and its gradient: analytic in the (linear) variances and floors,
        forward differences of the unit shapes for f0, Q and the corner."""
        sh = _shapes(theta, lay, f, bw)
        s = _psd(theta, lay, f, transfer, bw, sh)
        r = 1.0 / s - per / (s * s)                       # d nll / d S, (2, F)
        p = np.exp(theta)
        g = np.empty_like(theta)
        for a in range(2):
            for c in range(lay.n_comp):
                k = lay.v_index(c, a)
                g[k] = p[k] * float(np.dot(r[a], transfer * sh[c]))
            g[lay.noise_index(a)] = p[lay.noise_index(a)] * float(r[a].sum())
        for j in range(lay.n_shape):
            t2 = theta.copy()
            t2[j] += 1e-7
            ds = (_psd(t2, lay, f, transfer, bw, _shapes_moved(t2, j, sh, lay, f)) - s) / 1e-7
            g[j] = float(np.sum(r * ds))
        return float(np.sum(np.log(s) + per / s)), g

    sol = scipy.optimize.minimize(nll, theta0, jac=True, method="L-BFGS-B", bounds=list(zip(lo, hi,
                                                                                 strict=True)),
                                  options={"maxiter": 3000, "maxfun": 100000})
    if not np.isfinite(sol.fun) or not (sol.success or "ABNORMAL" in str(sol.message)):
        raise IdentificationError(f"{path}: the Whittle fit of the disturbance did not "
                                  f"converge ({sol.message})")
    theta = sol.x
    # Fisher information of the Whittle likelihood from d log S / d theta
    h = 1e-5
    base_log = np.log(_psd(theta, lay, f, transfer, bw))
    grads = np.empty((lay.size, 2, f.size))
    for j in range(lay.size):
        th = theta.copy()
        th[j] += h
        grads[j] = (np.log(_psd(th, lay, f, transfer, bw)) - base_log) / h
    g = grads.reshape(lay.size, -1)
    fisher = g @ g.T
    cov = np.linalg.pinv(fisher)
    return WhittleFit(theta, cov, lay, bw, rec_std, int(f.size), float(sol.fun))


def _weights_from_variances(fit: WhittleFit, base: DisturbanceSpec, elevation_deg: float,
                            theta: np.ndarray) -> list[dict[str, float]]:
    """Per component {yaw, pitch, roll} (arcsec) from the fitted per-axis variances."""
    lay = fit.layout
    x_axis, _ = AXIS_MAPS[base.focal_plane_axes]
    el, xel = (0, 1) if x_axis == "el" else (1, 0)
    comps = [ln.weight for ln in base.lines]
    comps += [c.weight for c in (base.drift, base.broadband) if c is not None]
    c2, s2 = math.cos(math.radians(elevation_deg)) ** 2, math.sin(math.radians(elevation_deg)) ** 2
    out = []
    for c, w in enumerate(comps):
        v_el, v_xel = math.exp(theta[lay.v_index(c, el)]), math.exp(theta[lay.v_index(c, xel)])
        if w.yaw > 0:
            rho = w.roll / w.yaw
            yaw = math.sqrt(v_xel / (c2 + rho * rho * s2))
            roll = rho * yaw
        elif w.roll > 0 and s2 > 0:
            yaw, roll = 0.0, math.sqrt(v_xel / s2)
        else:
            yaw, roll = math.sqrt(v_xel / c2), 0.0
        out.append({"yaw": yaw, "pitch": math.sqrt(v_el), "roll": roll})
    return out


def _targets(fit, base: DisturbanceSpec, elevation_deg: float, theta) -> tuple[float, float]:
    """Expected per-axis std over the calibration window of the fitted model, arcsec."""
    data = base.model_dump(mode="json")
    ws = _weights_from_variances(fit, base, elevation_deg, theta)
    for i, ln in enumerate(data["lines"]):
        ln["weight"] = ws[i]
    k = len(data["lines"])
    if data.get("drift") is not None:
        data["drift"]["weight"] = ws[k]
        k += 1
    if data.get("broadband") is not None:
        data["broadband"]["weight"] = ws[k]
    data["target_rms_arcsec"] = {"x": 1.0, "y": 1.0}
    data["calibration_elevation_deg"] = elevation_deg
    spec = DisturbanceSpec.model_validate(data)
    g_el, g_xel = expected_gains(spec, base_rate_hz(spec, 1000.0)[0])
    x_axis, _ = AXIS_MAPS[base.focal_plane_axes]
    return (1.0 / g_el, 1.0 / g_xel) if x_axis == "el" else (1.0 / g_xel, 1.0 / g_el)


def disturbance_parameters(path, fit: WhittleFit, model: ModelSpec, elevation_deg: float
                           ) -> list[Identified]:
    """The fit at the model's ``disturbance.*`` paths (module docstring)."""
    base = model.disturbance
    lay, th, sd = fit.layout, fit.theta, np.sqrt(np.maximum(np.diag(fit.cov), 0.0))
    q = {"frequencies": fit.frequencies, "whittle_nll": round(fit.nll, 3),
         "record_std_arcsec_x": fit.record_std_arcsec[0],
         "record_std_arcsec_y": fit.record_std_arcsec[1],
         "noise_floor_arcsec2_per_hz_x": math.exp(th[lay.noise_index(0)]),
         "noise_floor_arcsec2_per_hz_y": math.exp(th[lay.noise_index(1)])}
    m = "Whittle likelihood of the FSC periodogram in the model's spectral structure, " \
        "inverse Fisher information"

    def logged(path_, i, unit):
        v = math.exp(th[i])
        half = min(Z95 * sd[i], MAX_LOG_HALF_WIDTH)
        lq = q if half < MAX_LOG_HALF_WIDTH else dict(q, determined="no")
        return Identified(path_, v, unit, (math.exp(th[i] - half), math.exp(th[i] + half)),
                          m, lq)

    out = []
    for i in range(len(base.lines)):
        out.append(logged(f"disturbance.lines.{i}.frequency_hz", 2 * i, "Hz"))
        out.append(logged(f"disturbance.lines.{i}.quality_factor", 2 * i + 1, ""))
    if base.drift is not None:
        out.append(logged("disturbance.drift.corner_hz", 2 * lay.n_lines, "Hz"))
    # weights: arcsec on the gondola axes (relative in the model; the level is the target)
    ws = _weights_from_variances(fit, base, elevation_deg, th)
    names = [f"lines.{i}" for i in range(lay.n_lines)]
    names += [n for n, c in (("drift", base.drift), ("broadband", base.broadband))
              if c is not None]
    for c, (name, w) in enumerate(zip(names, ws, strict=True)):
        for gax in ("yaw", "pitch", "roll"):
            axis = 0 if gax == "pitch" else 1
            x_axis, _ = AXIS_MAPS[base.focal_plane_axes]
            fp = axis if x_axis == "el" else 1 - axis
            rel = Z95 * sd[lay.v_index(c, fp)] / 2.0          # std of log sqrt(v)
            val = w[gax]
            note = "" if gax == "pitch" else "yaw and roll keep the base model's roll/yaw ratio"
            wq = q
            if rel > MAX_LOG_HALF_WIDTH:      # the record does not bound this weight
                rel = MAX_LOG_HALF_WIDTH
                wq = dict(q, determined="no")
                note = (note + "; " if note else "") + ("not determined by the record: the "
                                                        "interval is clipped to a factor "
                                                        f"e^{MAX_LOG_HALF_WIDTH:g}")
            out.append(Identified(f"disturbance.{name}.weight.{gax}", val, "arcsec",
                                  (val * math.exp(-rel), val * math.exp(rel)), m, wq,
                                  note=note))
    tx, ty = _targets(fit, base, elevation_deg, th)
    # delta method for the targets: numerical gradient along the covariance
    grads = []
    for j in range(lay.size):
        t2 = th.copy()
        t2[j] += 1e-4
        a2 = _targets(fit, base, elevation_deg, t2)
        grads.append(((a2[0] - tx) / 1e-4, (a2[1] - ty) / 1e-4))
    gm = np.array(grads)
    var_t = np.einsum("ia,ij,ja->a", gm, fit.cov, gm)
    for ax, val, v in (("x", tx, var_t[0]), ("y", ty, var_t[1])):
        s = math.sqrt(max(v, 0.0))
        out.append(Identified(f"disturbance.target_rms_arcsec.{ax}", val, "arcsec",
                              (max(1e-6, val - Z95 * s), val + Z95 * s), m, q,
                              note="expected std over calibration_window_s at the record's "
                                   "elevation"))
    out.append(Identified("disturbance.calibration_elevation_deg", float(elevation_deg), "deg",
                          (float(elevation_deg), float(elevation_deg)),
                          "the record's elevation (metadata elevation_deg, else the base "
                          "model's default)", {}))
    return out


__all__ = ["WhittleFit", "disturbance_parameters", "fit_whittle", "unit_psd"]
