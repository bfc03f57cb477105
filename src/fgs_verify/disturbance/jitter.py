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
  drift's variance to the window mean). Realisations scatter about it (~10 % for a Q = 30
  line over 300 s), which is what a Monte Carlo verification must see.
* ``exact``: the gains are fitted per realisation, so the std of the returned series at the
  calibration elevation equals the target exactly (reproduces the paper's single
  0.200"/0.400" case, but hides realisation-to-realisation spread).

The source is then projected at the requested elevation (:mod:`projection`), so another
elevation gives a different focal-plane RMS. ``rate_arcsec_per_s`` is the time derivative
(exact derivative of the cubic spline that carries the base-rate series to ``rate_hz``).
Cost: filters at the base rate (~50 Hz) plus one vectorised spline evaluation, no Python
per-sample loops.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..spec.disturbance import DisturbanceSpec, GondolaWeights
from ..units import deg_to_rad
from .processes import (
    StationaryFilter,
    butterworth_lowpass,
    draw_stationary,
    first_order_lowpass,
    resonator,
)
from .projection import AXIS_MAPS, project_gondola


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class JitterSeries:
    """One jitter realisation on the uniform time base ``t_s = k / rate_hz``, k = 0..N-1.

    Attributes (arrays are read-only):
        t_s: (N,) s.
        focal_plane_arcsec: (N, 2) LOS error = star motion on the focal plane, FGS off, sky
            arcsec, columns (x, y).
        rate_arcsec_per_s: (N, 2) time derivative of ``focal_plane_arcsec``.
        field_rotation_arcsec: (N,) rotation about the boresight (not correctable by the FSM).
        gondola_arcsec: (N, 3) the source, columns (yaw, pitch, roll).
        elevation_deg: the elevation used for the projection.
        rate_hz: sample rate.
        gains: (pitch gain, yaw/roll gain) that scaled the unit-weight components, arcsec.
    """

    t_s: np.ndarray
    focal_plane_arcsec: np.ndarray
    rate_arcsec_per_s: np.ndarray
    field_rotation_arcsec: np.ndarray
    gondola_arcsec: np.ndarray
    elevation_deg: float
    rate_hz: float
    gains: tuple[float, float]


def n_samples(duration_s: float, rate_hz: float) -> int:
    """Samples covering [0, duration_s] inclusive at rate_hz: round(duration * rate) + 1."""
    return round(float(duration_s) * float(rate_hz)) + 1


def component_filters(spec: DisturbanceSpec, rate_hz: float
                      ) -> list[tuple[str, StationaryFilter, GondolaWeights]]:
    """(name, unit-variance filter, weights) of every component, in generation order."""
    comps = [(ln.name, resonator(ln.frequency_hz, ln.quality_factor, rate_hz), ln.weight)
             for ln in spec.lines]
    if spec.drift is not None:
        comps.append(("drift", first_order_lowpass(spec.drift.corner_hz, rate_hz),
                      spec.drift.weight))
    if spec.broadband is not None:
        comps.append(("broadband", butterworth_lowpass(spec.broadband.bandwidth_hz, rate_hz),
                      spec.broadband.weight))
    return comps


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


def _spline_upsample(y_base: np.ndarray, base_hz: float, m: int, n: int
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Cubic-spline values and time derivatives at k / (m base_hz), k < n; y_base (n_b, c).

    Evaluated as one batched matrix product: the power basis of the m sub-sample offsets
    (m, 4) times each interval's spline coefficients (4, c).
    """
    from scipy.interpolate import CubicSpline

    cs = CubicSpline(np.arange(y_base.shape[0]) / base_hz, y_base, axis=0)
    coef = np.ascontiguousarray(cs.c.transpose(1, 0, 2))                 # (n_b-1, 4, c)
    u = np.arange(m) / m / base_hz
    basis = np.stack([u ** 3, u ** 2, u, np.ones(m)], axis=1)[None]      # (1, m, 4)
    dbasis = np.stack([3.0 * u ** 2, 2.0 * u, np.ones(m), np.zeros(m)], axis=1)[None]
    nch = y_base.shape[1]
    val = np.matmul(basis, coef).reshape(-1, nch)
    der = np.matmul(dbasis, coef).reshape(-1, nch)
    val = np.concatenate([val, y_base[-1:]], axis=0)[:n]
    der = np.concatenate([der, np.asarray(cs(cs.x[-1], 1))[None, :]], axis=0)[:n]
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
    ``focal_plane_arcsec``. Same spec, arguments and generator state give bit-identical output.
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
        fp_cal, _ = project_gondola(raw, spec.calibration_elevation, "x_el_y_xel")
        t_el, t_xel = _targets_el_xel(spec)
        s_el, s_xel = np.std(fp_cal, axis=0)
        gains = (t_el / s_el, t_xel / s_xel)
    else:
        gains = expected_gains(spec, base_hz)
    raw *= np.array([gains[1], gains[0], gains[1]])
    gondola, gondola_rate = _spline_upsample(raw, base_hz, m, n)
    fp, rot = project_gondola(gondola, elev, spec.focal_plane_axes)
    rate, _ = project_gondola(gondola_rate, elev, spec.focal_plane_axes)
    if spec.rms_normalisation == "exact":
        # re-impose the exact std after interpolation (spline changes it by < 1e-4)
        fp_chk, _ = project_gondola(gondola, spec.calibration_elevation, "x_el_y_xel")
        corr = np.array(_targets_el_xel(spec)) / np.std(fp_chk, axis=0)
        scale3 = np.array([corr[1], corr[0], corr[1]])
        gondola, gondola_rate = gondola * scale3, gondola_rate * scale3
        fp, rot = project_gondola(gondola, elev, spec.focal_plane_axes)
        rate, _ = project_gondola(gondola_rate, elev, spec.focal_plane_axes)
        gains = (gains[0] * corr[0], gains[1] * corr[1])
    t = np.arange(n, dtype=float) / rate_hz
    return JitterSeries(t_s=_frozen(t), focal_plane_arcsec=_frozen(fp),
                        rate_arcsec_per_s=_frozen(rate), field_rotation_arcsec=_frozen(rot),
                        gondola_arcsec=_frozen(gondola), elevation_deg=elev,
                        rate_hz=float(rate_hz), gains=(float(gains[0]), float(gains[1])))
