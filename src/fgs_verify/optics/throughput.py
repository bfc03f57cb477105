"""End-to-end throughput versus wavelength (GB-OTA-070) and spectral coverage (GB-OTA-030).

T(lambda) = prod_mirrors R_coating(lambda) x T_filter(lambda) [x QE(lambda) if
``include_detector_qe``]. Tables are interpolated linearly in wavelength; a wavelength
outside a table is an error (never extrapolated). The band minimum is taken over a 1 nm grid
plus every table knot and both band edges (between knots each factor is linear).
"""

from __future__ import annotations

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


def wavelength_coverage_nm(telescope: TelescopeSpec, min_response: float = 0.0
                           ) -> tuple[float, float]:
    """Spectral coverage (nm): the common range of every table (coatings, filter, detector QE)
    over which the end-to-end response (QE included when a QE table exists) exceeds
    ``min_response``. The coverage can never exceed what the tables span.
    """
    include_qe = telescope.detector_qe is not None
    tabs = _tables(telescope, include_qe)
    lo = max(t.range_nm[0] for t in tabs)
    hi = min(t.range_nm[1] for t in tabs)
    if lo >= hi:
        raise BuildError(f"the throughput tables share no wavelength range ({lo:g} >= {hi:g} nm)")
    wl, t = throughput_curve(telescope, (lo, hi), include_qe)
    ok = np.flatnonzero(t > min_response)
    if ok.size == 0:
        raise BuildError(f"the end-to-end response never exceeds {min_response:g}")
    return float(wl[ok[0]]), float(wl[ok[-1]])


__all__ = [
    "band_grid_nm",
    "interpolate_table",
    "min_throughput_in_band",
    "mirror_train_reflectance",
    "system_throughput",
    "throughput_curve",
    "wavelength_coverage_nm",
]
