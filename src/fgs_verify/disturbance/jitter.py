"""Seeded synthetic balloon jitter (telescope residual attitude, FGS off).

Recipe (domain-notes §7.2), per gondola axis (yaw, pitch, roll), a sum of independent
stationary components, each unit white noise through a discrete filter
(:mod:`fgs_verify.disturbance.processes`):

* ``lines``: 2nd-order band-pass resonators (centre f, -3 dB width f/Q), i.e. narrowband
  random processes, not tones;
* ``drift``: first-order low-pass of white noise (random walk, 1/f^2, above ``corner_hz``);
* ``broadband``: 2nd-order Butterworth low-pass of white noise (a floor up to ``bandwidth_hz``).

Each component has unit variance scaled by its ``weight`` per axis; then a pitch gain and a
common yaw/roll gain scale the source so that the focal-plane standard deviation at
``calibration_elevation`` (default: ``default_elevation_deg``) equals ``target_rms_arcsec``:

* ``rms_normalisation: expected`` (default): the gains make the *expected* std over
  ``calibration_window_s`` equal to the target (closed form, including the loss of the slow
  drift's variance to the window mean). Realisations scatter about it (shipped models, 300 s:
  std of x 0.15-0.26", of y 0.32-0.50" between the 5th and 95th percentile over seeds), which
  is what a Monte Carlo verification must see.
* ``exact``: the gains are fitted per realisation, so the std of the returned series at the
  calibration elevation equals the target exactly (reproduces the paper's single
  0.200"/0.400" case, but hides realisation-to-realisation spread).

The source is then projected at the requested elevation (:mod:`projection`), so another
elevation gives a different focal-plane RMS. ``rate_arcsec_per_s`` is the time derivative
(exact derivative of the cubic spline that carries the base-rate series to ``rate_hz``).
Cost: filters at the base rate (~50 Hz, ``scipy.signal.lfilter``) plus a compiled (numba)
spline evaluation, no Python per-sample loops.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import numpy as np
from numba import njit

from ..spec.disturbance import DisturbanceSpec, GondolaWeights
from ..units import deg_to_rad
from .processes import (
    StationaryFilter,
    butterworth_lowpass,
    draw_stationary,
    first_order_lowpass,
    resonator,
)
from .projection import AXIS_MAPS, projection_matrix
from ..arrays import frozen_array




@dataclass(frozen=True)
class JitterSeries:
    """One jitter realisation on the uniform time base ``t_s = k / rate_hz``, k = 0..N-1.

    Attributes (arrays are read-only):
        t_s: (N,) s.
        focal_plane_arcsec: (N, 2) LOS error = star motion on the focal plane, FGS off, sky
            arcsec, columns (x, y).
        rate_arcsec_per_s: (N, 2) time derivative of ``focal_plane_arcsec``.
        field_rotation_arcsec: (N,) rotation about the boresight (not correctable by the FSM).
        gondola_arcsec: (N, 3) the source, columns (yaw, pitch, roll); evaluated on first
            access (the simulator does not need it).
        elevation_deg: the elevation used for the projection.
        rate_hz: sample rate.
        gains: (pitch gain, yaw/roll gain) that scaled the unit-weight components, arcsec.
    """

    t_s: np.ndarray
    focal_plane_arcsec: np.ndarray
    rate_arcsec_per_s: np.ndarray
    field_rotation_arcsec: np.ndarray
    elevation_deg: float
    rate_hz: float
    gains: tuple[float, float]
    _source: _Spline = field(repr=False, compare=False)

    @cached_property
    def gondola_arcsec(self) -> np.ndarray:
        return frozen_array(self._source.evaluate(self.t_s.shape[0])[0])


def n_samples(duration_s: float, rate_hz: float) -> int:
    """Samples covering [0, duration_s] inclusive at rate_hz: round(duration * rate) + 1."""
    return round(float(duration_s) * float(rate_hz)) + 1


def component_filters(spec: DisturbanceSpec, rate_hz: float
                      ) -> list[tuple[str, StationaryFilter, GondolaWeights]]:
    """(name, unit-variance filter, weights) of every component, in generation order.

    Cached per (spec content, rate): the filters and their stationary laws are pure functions
    of both, and a Monte Carlo batch asks for the same ones every run.
    """
    return list(_component_filters_cached(spec.model_dump_json(), float(rate_hz)))


@lru_cache(maxsize=32)
def _component_filters_cached(spec_json: str, rate_hz: float
                              ) -> tuple[tuple[str, StationaryFilter, GondolaWeights], ...]:
    spec = DisturbanceSpec.model_validate_json(spec_json)
    comps = [(ln.name, resonator(ln.frequency_hz, ln.quality_factor, rate_hz), ln.weight)
             for ln in spec.lines]
    if spec.drift is not None:
        comps.append(("drift", first_order_lowpass(spec.drift.corner_hz, rate_hz),
                      spec.drift.weight))
    if spec.broadband is not None:
        comps.append(("broadband", butterworth_lowpass(spec.broadband.bandwidth_hz, rate_hz),
                      spec.broadband.weight))
    return tuple(comps)


def _targets_el_xel(spec: DisturbanceSpec) -> tuple[float, float]:
    ax_x, _ = AXIS_MAPS[spec.focal_plane_axes]
    tx, ty = spec.target_rms_arcsec.x, spec.target_rms_arcsec.y
    return (tx, ty) if ax_x == "el" else (ty, tx)


def expected_gains(spec: DisturbanceSpec, rate_hz: float) -> tuple[float, float]:
    """(pitch gain, yaw/roll gain) for ``rms_normalisation: expected``, arcsec.

    Expected window std^2 of the elevation axis = g_p^2 sum_c w_pitch^2 v_c and of the
    cross-elevation axis = g_yr^2 sum_c (w_yaw^2 cos^2 E + w_roll^2 sin^2 E) v_c, with v_c the
    expected window variance of unit component c over ``calibration_window_s``.
    """
    return _expected_gains_cached(spec.model_dump_json(), float(rate_hz))


@lru_cache(maxsize=32)
def _expected_gains_cached(spec_json: str, rate_hz: float) -> tuple[float, float]:
    spec = DisturbanceSpec.model_validate_json(spec_json)
    e = deg_to_rad(spec.calibration_elevation)
    n_win = n_samples(spec.calibration_window_s, rate_hz)
    var_el = var_xel = 0.0
    for _, filt, w in component_filters(spec, rate_hz):
        v = filt.expected_window_variance(n_win)
        var_el += w.pitch ** 2 * v
        var_xel += (w.yaw ** 2 * math.cos(e) ** 2 + w.roll ** 2 * math.sin(e) ** 2) * v
    t_el, t_xel = _targets_el_xel(spec)
    return t_el / math.sqrt(var_el), t_xel / math.sqrt(var_xel)


def base_rate_hz(spec: DisturbanceSpec, rate_hz: float) -> tuple[float, int]:
    """(base rate, integer factor m) with base = rate_hz / m >= the generator's minimum rate.

    The components are generated at the base rate (>= 20x the highest line frequency and
    >= 10x the broadband bandwidth, at least 20 Hz) and interpolated by a cubic spline to
    ``rate_hz``; m = 1 when ``rate_hz`` is already that slow.
    """
    f_min = 20.0
    if spec.lines:
        f_min = max(f_min, 20.0 * max(ln.frequency_hz for ln in spec.lines))
    if spec.broadband is not None:
        f_min = max(f_min, 10.0 * spec.broadband.bandwidth_hz)
    m = max(1, int(rate_hz // f_min))
    return rate_hz / m, m


@dataclass(frozen=True)
class _Spline:
    """Cubic spline through base-rate samples, evaluated on the m-times finer grid.

    ``coef`` (n_b - 1, 4, c): per-interval power coefficients (u^3, u^2, u, 1), u = t - knot;
    ``last`` / ``last_der`` (c,): value and slope at the final knot. Evaluation is a compiled
    (numba) Horner loop written straight into the (n, c) output: the output size, not Python,
    sets the cost.
    """

    coef: np.ndarray
    last: np.ndarray
    last_der: np.ndarray
    base_hz: float
    m: int

    @classmethod
    def fit(cls, y_base: np.ndarray, base_hz: float, m: int) -> _Spline:
        from scipy.interpolate import CubicSpline

        cs = CubicSpline(np.arange(y_base.shape[0]) / base_hz, y_base, axis=0)
        return cls(np.ascontiguousarray(cs.c.transpose(1, 0, 2)), y_base[-1].copy(),
                   np.asarray(cs(cs.x[-1], 1)), base_hz, m)

    def mapped(self, matrix: np.ndarray) -> _Spline:
        """The spline of ``y @ matrix.T`` (a linear map of the channels)."""
        # elementwise sums, not ``@``: a BLAS call here starts OpenBLAS threads that fight
        # over the cores when Monte Carlo workers run in parallel (measured 2.3x slower)
        coef = sum(self.coef[..., k, None] * matrix[:, k] for k in range(matrix.shape[1]))
        return _Spline(coef, matrix @ self.last, matrix @ self.last_der, self.base_hz, self.m)

    def evaluate(self, n: int, derivative: bool = False
                 ) -> tuple[np.ndarray, np.ndarray | None]:
        """(n, c) values at k / (m base_hz), k = 0..n-1, and their time derivatives (or None)."""
        u = np.arange(self.m) / self.m / self.base_hz
        val, der = _eval_spline(self.coef, u, self.last, self.last_der, n, derivative)
        return val, (der if derivative else None)


@njit(cache=True)
def _eval_spline(coef, u, last, last_der, n, derivative):  # pragma: no cover - compiled
    """Horner evaluation of per-interval cubics; row k = i m + j uses interval i, offset u[j]."""
    n_int, _, nch = coef.shape
    m = u.shape[0]
    val = np.empty((n, nch))
    der = np.empty((n if derivative else 0, nch))
    for i in range(n_int):
        k0 = i * m
        j_end = min(m, n - k0)
        if j_end <= 0:
            break
        for c in range(nch):
            a3, a2, a1, a0 = coef[i, 0, c], coef[i, 1, c], coef[i, 2, c], coef[i, 3, c]
            for j in range(j_end):
                uu = u[j]
                val[k0 + j, c] = ((a3 * uu + a2) * uu + a1) * uu + a0
            if derivative:
                b2, b1 = 3.0 * a3, 2.0 * a2
                for j in range(j_end):
                    uu = u[j]
                    der[k0 + j, c] = (b2 * uu + b1) * uu + a1
    k = n_int * m
    if k < n:
        for c in range(nch):
            val[k, c] = last[c]
            if derivative:
                der[k, c] = last_der[c]
    return val, der


def generate_jitter(spec: DisturbanceSpec, *, duration_s: float, rate_hz: float,
                    elevation_deg: float | None, rng: np.random.Generator) -> JitterSeries:
    """Generate one jitter realisation over [0, duration_s] at ``rate_hz``.

    Args:
        spec: the model's ``disturbance`` section.
        duration_s: length, s (> 0); N = round(duration_s * rate_hz) + 1 samples.
        rate_hz: sample rate, Hz.
        elevation_deg: telescope elevation for the projection; None = spec.default_elevation_deg.
        rng: the ``"jitter"`` stream of :func:`fgs_verify.seeds.random_streams`.

    The components are drawn at :func:`base_rate_hz` and spline-interpolated to ``rate_hz``;
    ``rate_arcsec_per_s`` is the spline's exact derivative, so integrating it reproduces
    ``focal_plane_arcsec``. In ``exact`` mode the std of the returned (interpolated) series is
    the target. Same spec, arguments and generator state give bit-identical output.
    """
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise ValueError(f"duration_s must be > 0, got {duration_s!r}")
    if not (math.isfinite(rate_hz) and rate_hz > 0):
        raise ValueError(f"rate_hz must be > 0, got {rate_hz!r}")
    elev = spec.default_elevation_deg if elevation_deg is None else float(elevation_deg)
    if not 0.0 <= elev <= 90.0:
        raise ValueError(f"elevation_deg must be within [0, 90] deg, got {elev}")
    n = n_samples(duration_s, rate_hz)
    base_hz, m = base_rate_hz(spec, rate_hz)
    n_base = -(-(n - 1) // m) + 1
    raw = np.zeros((n_base, 3))
    for _, filt, w in component_filters(spec, base_hz):
        y = draw_stationary(filt, n_base, 3, rng)  # always 3 channels: fixed stream use
        raw += y.T * np.asarray(w.as_tuple())
    if spec.rms_normalisation == "exact":
        spline = _Spline.fit(raw, base_hz, m)
        cal = projection_matrix(spec.calibration_elevation, "x_el_y_xel")[:2]
        # std per channel on a transposed (contiguous) copy: 3x faster than axis=0 on (n, 2)
        s_el, s_xel = np.std(np.ascontiguousarray(spline.mapped(cal).evaluate(n)[0].T), axis=1)
        t_el, t_xel = _targets_el_xel(spec)
        gains = (t_el / s_el, t_xel / s_xel)
        spline = spline.mapped(np.diag([gains[1], gains[0], gains[1]]))
    else:
        gains = expected_gains(spec, base_hz)
        raw *= np.array([gains[1], gains[0], gains[1]])
        spline = _Spline.fit(raw, base_hz, m)
    proj = projection_matrix(elev, spec.focal_plane_axes)
    fp, rate = spline.mapped(proj[:2]).evaluate(n, derivative=True)
    rot = spline.mapped(proj[2:]).evaluate(n)[0][:, 0]
    t = np.arange(n, dtype=float) / rate_hz
    return JitterSeries(t_s=frozen_array(t), focal_plane_arcsec=frozen_array(fp),
                        rate_arcsec_per_s=frozen_array(rate),
                        field_rotation_arcsec=frozen_array(rot),
                        elevation_deg=elev, rate_hz=float(rate_hz),
                        gains=(float(gains[0]), float(gains[1])), _source=spline)
