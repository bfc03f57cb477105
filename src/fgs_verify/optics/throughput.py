"""End-to-end throughput versus wavelength (GB-OTA-070) and spectral coverage (GB-OTA-030).

T(lambda) = prod_mirrors R_coating(lambda) x T_filter(lambda) [x QE(lambda) if
``include_detector_qe``]. Tables are interpolated linearly in wavelength; a wavelength
outside a table is an error (never extrapolated). The band minimum is taken over a 1 nm grid
plus every table knot and both band edges (between knots each factor is linear).
The spectral coverage is where the response reaches a stated fraction of its peak
(:func:`spectral_coverage`), never the tables' extent alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import BuildError
from ..spec.telescope import TelescopeSpec, _Table

#: Grid step of the band minimum search, nm.
MIN_SEARCH_STEP_NM = 1.0


def interpolate_table(table: _Table, wavelength_nm, field: str) -> np.ndarray:
    """Linear interpolation of ``table`` at ``wavelength_nm``; :class:`BuildError` outside it.

    ``field`` names the table in the message (e.g. ``telescope.coatings.al_mcpeak``).
    """
    wl = np.atleast_1d(np.asarray(wavelength_nm, dtype=float))
    lo, hi = table.range_nm
    if wl.min() < lo - 1e-9 or wl.max() > hi + 1e-9:
        raise BuildError(f"{field}: table covers {lo:g}-{hi:g} nm but {wl.min():g}-{wl.max():g} nm "
                         f"was requested; extend {field}.wavelength_nm")
    return np.interp(wl, np.asarray(table.wavelength_nm), np.asarray(table.values))


def mirror_train_reflectance(telescope: TelescopeSpec, wavelength_nm) -> np.ndarray:
    """Product of every mirror's coating reflectance at ``wavelength_nm`` (K,)."""
    out = np.ones(np.atleast_1d(wavelength_nm).shape)
    for m in telescope.mirrors:
        out = out * interpolate_table(telescope.coatings[m.coating], wavelength_nm,
                                      f"telescope.coatings.{m.coating}")
    return out


def system_throughput(telescope: TelescopeSpec, wavelength_nm, include_detector_qe: bool
                      ) -> np.ndarray:
    """End-to-end throughput at ``wavelength_nm`` (K,): mirrors x filter [x detector QE]."""
    t = mirror_train_reflectance(telescope, wavelength_nm)
    if telescope.filter is not None:
        t = t * interpolate_table(telescope.filter, wavelength_nm, "telescope.filter")
    if include_detector_qe:
        if telescope.detector_qe is None:
            raise BuildError("include_detector_qe is set but the model has no "
                             "telescope.detector_qe table")
        t = t * interpolate_table(telescope.detector_qe, wavelength_nm, "telescope.detector_qe")
    return t


def _tables(telescope: TelescopeSpec, include_detector_qe: bool) -> list[_Table]:
    tabs: list[_Table] = [telescope.coatings[m.coating] for m in telescope.mirrors]
    if telescope.filter is not None:
        tabs.append(telescope.filter)
    if include_detector_qe and telescope.detector_qe is not None:
        tabs.append(telescope.detector_qe)
    return tabs


def band_grid_nm(telescope: TelescopeSpec, band_nm: tuple[float, float],
                 include_detector_qe: bool) -> np.ndarray:
    """Sorted wavelengths (nm) where the band minimum is searched."""
    lo, hi = float(band_nm[0]), float(band_nm[1])
    if not (0.0 < lo <= hi):
        raise ValueError(f"band_nm must be (low, high) with 0 < low <= high, got {band_nm}")
    n = max(2, int(np.ceil((hi - lo) / MIN_SEARCH_STEP_NM)) + 1)
    pts = [np.linspace(lo, hi, n)]
    for t in _tables(telescope, include_detector_qe):
        k = np.asarray(t.wavelength_nm)
        pts.append(k[(k >= lo) & (k <= hi)])
    return np.unique(np.concatenate(pts))


def throughput_curve(telescope: TelescopeSpec, band_nm: tuple[float, float],
                     include_detector_qe: bool) -> tuple[np.ndarray, np.ndarray]:
    """(wavelength_nm (K,), throughput (K,)) over ``band_nm`` on the search grid."""
    wl = band_grid_nm(telescope, band_nm, include_detector_qe)
    return wl, system_throughput(telescope, wl, include_detector_qe)


def min_throughput_in_band(telescope: TelescopeSpec, band_nm: tuple[float, float],
                           include_detector_qe: bool) -> tuple[float, float]:
    """(minimum throughput, wavelength of the minimum in nm) over ``band_nm``."""
    wl, t = throughput_curve(telescope, band_nm, include_detector_qe)
    i = int(np.argmin(t))
    return float(t[i]), float(wl[i])


#: Default minimum useful response of the spectral coverage, as a fraction of the peak
#: end-to-end response. FS-1037C ("passband", "spectral width") bounds a band where the
#: response falls to "a specified fraction" of its maximum; the half-power points (0.5) bound a
#: passband, 0.1 is taken here for the coverage (the band still usable for science).
DEFAULT_MIN_RELATIVE_RESPONSE = 0.1
#: Where the threshold comes from (stated in the report's assumptions).
MIN_RESPONSE_SOURCE = ("FS-1037C 'passband' / 'spectral width': limits where the response "
                       "falls to a stated fraction of its peak (0.5 = half-power passband)")


@dataclass(frozen=True)
class SpectralCoverage:
    """Where the end-to-end response reaches ``threshold`` (= ``min_relative_response`` x
    ``peak``): ``low_nm`` .. ``high_nm`` (the first and last wavelength at or above it,
    interpolated linearly between grid points), ``peak`` at ``peak_nm``; ``span_nm`` the range
    every table covers (outside it the response is unknown and not counted as coverage);
    ``gaps_nm`` sub-ranges inside low..high where the response dips below the threshold;
    ``wavelength_nm`` / ``response`` (K,) the curve."""

    low_nm: float
    high_nm: float
    peak: float
    peak_nm: float
    threshold: float
    min_relative_response: float
    include_detector_qe: bool
    span_nm: tuple[float, float]
    gaps_nm: tuple[tuple[float, float], ...]
    wavelength_nm: np.ndarray
    response: np.ndarray


def _crossing(wl: np.ndarray, r: np.ndarray, i: int, j: int, level: float) -> float:
    """Wavelength between grid points i and j where the linear interpolant equals level."""
    if r[j] == r[i]:
        return float(wl[j])
    return float(wl[i] + (level - r[i]) * (wl[j] - wl[i]) / (r[j] - r[i]))


def spectral_coverage(telescope: TelescopeSpec, *,
                      min_relative_response: float = DEFAULT_MIN_RELATIVE_RESPONSE,
                      include_detector_qe: bool = True) -> SpectralCoverage:
    """Spectral coverage of the end-to-end response (mirrors x filter [x detector QE]).

    The response is evaluated over the range every table spans (a wavelength outside a table
    has no stated response and is never counted as covered) and the coverage is where it is
    at least ``min_relative_response`` times its peak. A table that stops short of a
    requirement's band therefore gives a coverage that misses the band: a failing verdict,
    not an input error.
    """
    if not (0.0 < float(min_relative_response) <= 1.0):
        raise ValueError(f"min_relative_response must be in (0, 1], got {min_relative_response}")
    include_qe = bool(include_detector_qe)
    if include_qe and telescope.detector_qe is None:
        raise BuildError("include_detector_qe is set but the model has no "
                         "telescope.detector_qe table")
    tabs = _tables(telescope, include_qe)
    lo = max(t.range_nm[0] for t in tabs)
    hi = min(t.range_nm[1] for t in tabs)
    if lo >= hi:
        raise BuildError(f"the throughput tables share no wavelength range ({lo:g} >= {hi:g} nm)")
    wl, r = throughput_curve(telescope, (lo, hi), include_qe)
    k = int(np.argmax(r))
    peak = float(r[k])
    if peak <= 0.0:
        raise BuildError("the end-to-end response is zero at every tabulated wavelength")
    level = float(min_relative_response) * peak
    ok = r >= level
    idx = np.flatnonzero(ok)
    first, last = int(idx[0]), int(idx[-1])
    low = float(wl[0]) if first == 0 else _crossing(wl, r, first - 1, first, level)
    high = float(wl[-1]) if last == len(wl) - 1 else _crossing(wl, r, last, last + 1, level)
    gaps = []
    inside = ok[first:last + 1]
    if not inside.all():
        edges = np.flatnonzero(np.diff(inside.astype(np.int8))) + first
        for a, b in zip(edges[::2], edges[1::2], strict=False):
            gaps.append((_crossing(wl, r, a, a + 1, level), _crossing(wl, r, b, b + 1, level)))
    return SpectralCoverage(low, high, peak, float(wl[k]), level, float(min_relative_response),
                            include_qe, (float(lo), float(hi)), tuple(gaps), wl, r)


def wavelength_coverage_nm(telescope: TelescopeSpec, *,
                           min_relative_response: float = DEFAULT_MIN_RELATIVE_RESPONSE,
                           include_detector_qe: bool | None = None) -> tuple[float, float]:
    """(low_nm, high_nm) of :func:`spectral_coverage`; ``include_detector_qe`` None: the QE
    counts when the model has a QE table."""
    if include_detector_qe is None:
        include_detector_qe = telescope.detector_qe is not None
    c = spectral_coverage(telescope, min_relative_response=min_relative_response,
                          include_detector_qe=include_detector_qe)
    return c.low_nm, c.high_nm


__all__ = [
    "band_grid_nm",
    "interpolate_table",
    "min_throughput_in_band",
    "mirror_train_reflectance",
    "spectral_coverage",
    "system_throughput",
    "throughput_curve",
    "wavelength_coverage_nm",
]
