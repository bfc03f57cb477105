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

Varied disturbances (``amplitude_scale``, ``extra_lines``, ``transients``; see
:mod:`fgs_verify.spec.disturbance`) are applied to the source after the calibration: the
scale multiplies both gains (both targets in ``exact`` mode); extra lines draw their noise
from the ``jitter`` stream *after* every calibrated component (so the calibrated part of a
realisation is unchanged) and add their absolute RMS; transients are deterministic
(:mod:`.transients`) and draw nothing. Inactive ones are skipped: same bits.

The source is then projected at the requested elevation (:mod:`projection`), so another
elevation gives a different focal-plane RMS. ``rate_arcsec_per_s`` is the time derivative
(exact derivative of the cubic spline that carries the base-rate series to ``rate_hz``).

Cost: everything that does not depend on the seed (filters, their stationary laws, gains,
base rate) is a :class:`JitterModel`, made once per (spec, rate) and carried by a simulation
plan to its workers; per seed, compiled loops draw and filter the noise at the base rate
(~50 Hz), fit the spline (:mod:`.spline`, scipy's not-a-knot spline, same bits) and evaluate
the projected series straight into the output. ``t_s``, ``rate_arcsec_per_s``,
``field_rotation_arcsec`` and ``gondola_arcsec`` are computed on first access (the
simulator needs none of them: the standard deviations it asks for, the exact normalisation's
and the field rotation's, are numpy's ``np.std`` of the spline's samples computed in compiled
passes that never store them, :meth:`.spline.Spline.window_std`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import numpy as np

from ..arrays import frozen_array
from ..normals import NormalDraws, fill_normals
from ..spec.disturbance import DisturbanceSpec, GondolaWeights
from ..units import deg_to_rad
from .processes import (
    StationaryFilter,
    add_filtered_drawn_noise,
    butterworth_lowpass,
    filter_drawn_noise,
    first_order_lowpass,
    resonator,
)
from .projection import AXIS_MAPS, projection_matrix
from .spline import Spline
from .transients import transient_source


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

    ``t_s``, ``rate_arcsec_per_s``, ``field_rotation_arcsec`` and ``gondola_arcsec`` are
    evaluated on first access.
    """

    focal_plane_arcsec: np.ndarray
    elevation_deg: float
    rate_hz: float
    gains: tuple[float, float]
    _fit: Spline = field(repr=False, compare=False)
    _scale: np.ndarray | None = field(repr=False, compare=False)  # (3, 3) gains, exact mode
    _projection: np.ndarray = field(repr=False, compare=False)    # (3, 3)
    #: (K, 2) ``focal_plane_arcsec`` at the requested points (``np.interp``), or None
    at_points_arcsec: np.ndarray | None = field(default=None, repr=False, compare=False)

    @cached_property
    def _source(self) -> Spline:
        return self._fit if self._scale is None else self._fit.mapped(self._scale)

    @cached_property
    def field_rotation_arcsec(self) -> np.ndarray:
        n = self.focal_plane_arcsec.shape[0]
        return frozen_array(self._fit.evaluate_mapped(n, self._projection[2:], self._scale,
                                                      by_channel=True)[0])

    def field_rotation_std_arcsec(self, start: int = 0) -> float:
        """``np.std(field_rotation_arcsec[start:])`` (the same bits), arcsec, computed from
        the spline without evaluating the series."""
        n = self.focal_plane_arcsec.shape[0]
        return self._fit.window_std(n, self._projection[2:], self._scale, start=start)[0]

    @cached_property
    def t_s(self) -> np.ndarray:
        return frozen_array(np.arange(self.focal_plane_arcsec.shape[0], dtype=float)
                            / self.rate_hz)

    @cached_property
    def rate_arcsec_per_s(self) -> np.ndarray:
        n = self.focal_plane_arcsec.shape[0]
        return frozen_array(self._source.mapped(self._projection[:2]).evaluate(n, True)[1])

    @cached_property
    def gondola_arcsec(self) -> np.ndarray:
        return frozen_array(self._source.evaluate(self.focal_plane_arcsec.shape[0])[0])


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
    # active varied disturbances only (an inactive one must not move the base rate)
    for ln in spec.extra_lines:
        if ln.active:
            f_min = max(f_min, 20.0 * ln.frequency_hz)
    for t in spec.transients:
        if t.active and t.duration_s is not None:   # a gust: >= 20 base samples per pulse
            f_min = max(f_min, 20.0 / t.duration_s)
    m = max(1, int(rate_hz // f_min))
    return rate_hz / m, m


@dataclass(frozen=True)
class JitterModel:
    """The seed-independent part of a jitter generator for one (spec, output rate).

    ``components``: per component ``(b, a, sqrt_P, weights (3,))`` of its unit-variance
    filter at ``base_hz`` (see :mod:`.processes`) and its (yaw, pitch, roll) weights;
    ``gains``: (pitch, yaw/roll) for ``expected`` normalisation, None for ``exact``
    (fitted per realisation against ``targets`` = (elevation axis, cross-elevation axis)
    std at the calibration elevation). Small, picklable arrays: a simulation plan carries it
    to its workers, which then never build filters (nor import scipy).
    """

    rate_hz: float
    base_hz: float
    m: int
    components: tuple[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray], ...]
    gains: tuple[float, float] | None
    targets: tuple[float, float]
    calibration_elevation_deg: float
    default_elevation_deg: float
    focal_plane_axes: str
    #: active extra lines: ``(b, a, sqrt_P, rms (3,) arcsec)`` of each unit-variance filter
    extras: tuple[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray], ...] = ()
    #: active transients: ``(kind, start_s, amplitude (3,) arcsec, frequency_hz, decay_s,
    #: duration_s)`` (see :func:`.transients.transient_source`)
    transients: tuple[tuple, ...] = ()

    def n_base(self, n: int) -> int:
        """Base-rate samples covering ``n`` output samples."""
        return -(-(n - 1) // self.m) + 1


def jitter_model(spec: DisturbanceSpec, rate_hz: float) -> JitterModel:
    """The :class:`JitterModel` of ``spec`` at ``rate_hz`` (cached per spec content and rate)."""
    return _jitter_model_cached(spec.model_dump_json(), float(rate_hz))


@lru_cache(maxsize=32)
def _jitter_model_cached(spec_json: str, rate_hz: float) -> JitterModel:
    spec = DisturbanceSpec.model_validate_json(spec_json)
    base_hz, m = base_rate_hz(spec, rate_hz)
    comps = tuple((f.b, f.a, f.sqrt_P, np.asarray(w.as_tuple(), dtype=float))
                  for _, f, w in component_filters(spec, base_hz))
    scale = float(spec.amplitude_scale)
    gains = None if spec.rms_normalisation == "exact" else expected_gains(spec, base_hz)
    targets = _targets_el_xel(spec)
    if scale != 1.0:
        targets = (targets[0] * scale, targets[1] * scale)
        gains = None if gains is None else (gains[0] * scale, gains[1] * scale)
    extras = []
    for ln in spec.extra_lines:
        if ln.active:
            f = resonator(ln.frequency_hz, ln.quality_factor, base_hz)
            extras.append((f.b, f.a, f.sqrt_P, np.asarray(ln.rms_arcsec.as_tuple(),
                                                           dtype=float)))
    events = []
    for t in spec.transients:
        if not t.active:
            continue
        freq = decay = None
        if t.kind == "pendulation_kick":
            line = spec.line_named(t.line)
            freq = float(line.frequency_hz)
            decay = (float(t.decay_s) if t.decay_s is not None
                     else float(line.quality_factor) / (math.pi * freq))
        events.append((t.kind, float(t.start_s),
                       np.asarray(t.amplitude_arcsec.as_tuple(), dtype=float), freq, decay,
                       None if t.duration_s is None else float(t.duration_s)))
    return JitterModel(rate_hz, base_hz, m, comps, gains, targets,
                       float(spec.calibration_elevation), float(spec.default_elevation_deg),
                       spec.focal_plane_axes, tuple(extras), tuple(events))


def _add_varied(model: JitterModel, raw: np.ndarray, rng: np.random.Generator,
                channel_gain: np.ndarray | None) -> bool:
    """Add the active extra lines (noise drawn from ``rng`` now, after the calibrated
    components) and transients to ``raw`` (n_base, 3) in place, arcsec; divided by
    ``channel_gain`` (3,) when ``raw`` is still unscaled (exact mode). False: none."""
    if not model.extras and not model.transients:
        return False
    n_base = raw.shape[0]
    div = np.ones(3) if channel_gain is None else channel_gain
    for b, a, sqrt_p, rms in model.extras:
        draws = NormalDraws(rng, 3 * (sqrt_p.shape[0] + n_base))
        z0 = np.empty((3, sqrt_p.shape[0]))
        fill_normals(draws.state, draws.buf, z0.reshape(-1))
        add_filtered_drawn_noise(draws.state, draws.buf, b, a, z0 @ sqrt_p.T, rms / div, raw)
        draws.finish()
    if model.transients:
        t_s = np.arange(n_base, dtype=float) / model.base_hz
        raw += transient_source(model.transients, t_s) / div
    return True


def _draw_source(model: JitterModel, n: int, rng: np.random.Generator
                 ) -> tuple[Spline, np.ndarray | None, tuple[float, float]]:
    """The fitted source spline, the (3, 3) gain map still to apply (exact mode, else None)
    and the gains, for ``n`` output samples; all of ``rng``'s use for one realisation."""
    n_base = model.n_base(n)
    raw = np.zeros((n_base, 3))
    # always 3 channels: fixed stream use; per component the states first, then the noise
    draws = NormalDraws(rng, sum(3 * (sqrt_p.shape[0] + n_base)
                                 for _, _, sqrt_p, _ in model.components))
    for b, a, sqrt_p, w in model.components:
        z0 = np.empty((3, sqrt_p.shape[0]))
        fill_normals(draws.state, draws.buf, z0.reshape(-1))
        z0 = z0 @ sqrt_p.T
        if a.shape[0] <= 3:   # orders 1 and 2: every component spec can make
            add_filtered_drawn_noise(draws.state, draws.buf, b, a, z0, w, raw)
        else:
            y = np.empty((3, raw.shape[0]))
            filter_drawn_noise(draws.state, draws.buf, b, a, z0, y)
            raw += y.T * w
    draws.finish()
    if model.gains is None:
        fit = Spline.fit(raw, model.base_hz, model.m)
        cal = projection_matrix(model.calibration_elevation_deg, "x_el_y_xel")[:2]
        s_el, s_xel = fit.window_std(n, cal)   # np.std of the series, never stored
        t_el, t_xel = model.targets
        gains = (t_el / s_el, t_xel / s_xel)
        channel = np.array([gains[1], gains[0], gains[1]])
        if _add_varied(model, raw, rng, channel):   # calibrated on the model's spectrum only
            fit = Spline.fit(raw, model.base_hz, model.m)
        return fit, np.diag(channel), gains
    gains = model.gains
    raw *= np.array([gains[1], gains[0], gains[1]])
    _add_varied(model, raw, rng, None)
    return Spline.fit(raw, model.base_hz, model.m), None, gains


def jitter_from_model(model: JitterModel, *, duration_s: float, elevation_deg: float | None,
                      rng: np.random.Generator,
                      points: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                      ) -> JitterSeries:
    """One realisation of ``model`` over [0, duration_s] (see :func:`generate_jitter`);
    ``points`` = ``(j, h, dx)`` (K,) each: times between the samples (sample j plus dx s,
    sample spacing h there, h = 0 for a sample's own value) at which the focal plane is also
    wanted, linearly interpolated as ``np.interp`` does (``at_points_arcsec`` (K, 2))."""
    elev = model.default_elevation_deg if elevation_deg is None else float(elevation_deg)
    if not 0.0 <= elev <= 90.0:
        raise ValueError(f"elevation_deg must be within [0, 90] deg, got {elev}")
    n = n_samples(duration_s, model.rate_hz)
    fit, scale, gains = _draw_source(model, n, rng)
    proj = projection_matrix(elev, model.focal_plane_axes)
    fp, at = fit.evaluate_plane(n, proj[:2], scale, points)
    return JitterSeries(focal_plane_arcsec=frozen_array(fp), elevation_deg=elev,
                        rate_hz=float(model.rate_hz),
                        gains=(float(gains[0]), float(gains[1])), _fit=fit, _scale=scale,
                        _projection=proj, at_points_arcsec=at)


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
    return jitter_from_model(jitter_model(spec, rate_hz), duration_s=duration_s,
                             elevation_deg=elevation_deg, rng=rng)
