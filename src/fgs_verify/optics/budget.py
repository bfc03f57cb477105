"""Jitter budget of GB-OTA-050 (FWHM) and GB-OTA-060 (Strehl, jitter reading) vs GB-FGS-010.

For each FWHM benchmark band of the telescope spec:

- ``fwhm_diffraction_arcsec``: diffraction only (no WFE, no jitter);
  ``fwhm_static_arcsec``: with the static WFE, no jitter;
- ``max_jitter_rms_arcsec``: the largest per-axis Gaussian LOS jitter sigma for which the
  FWHM (static WFE included, chosen ``statistic``) stays <= the band limit, found with
  Brent's method on the exact PSF model (0 when the optics alone exceed the limit);
- ``max_jitter_rms_arcsec_strehl``: the same for the Strehl limit (``telescope.strehl_min``)
  under the reading of GB-OTA-060 that includes jitter (worst wavelength in the band);
- the figures at the GB-FGS-010 allocation (default 0.03" RMS per axis).

A :class:`Conflict` is recorded when a requirement pair cannot both hold as allocated:

- ``allocation_exceeds_fwhm_budget`` (GB-OTA-050 x GB-FGS-010): a pointing system that meets
  GB-FGS-010 at its allocation violates the FWHM limit (allocation > max jitter);
- ``allocation_exceeds_strehl_budget`` (GB-OTA-060 x GB-FGS-010, jitter reading only);
- ``optics_exceed_fwhm_limit`` (GB-OTA-050 x the optical design assumptions): even zero
  jitter misses the limit;
- ``static_strehl_below_limit`` (GB-OTA-060 x the static WFE budget, OTA reading).

When the optics alone miss a limit, only that conflict is listed for the band (the
allocation conflict follows from it).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from scipy.optimize import brentq

from ..spec.telescope import TelescopeSpec
from .performance import Statistic, band_fwhm_arcsec, strehl_ratio

#: Root-finding tolerance on sigma, arcsec.
SIGMA_XTOL_ARCSEC = 1e-7


@dataclass(frozen=True)
class BandBudget:
    """Budget of one GB-OTA-050 band; angles in arcsec (jitter: per-axis RMS)."""

    band_nm: tuple[float, float]
    limit_arcsec: float
    statistic: str
    fwhm_diffraction_arcsec: float
    fwhm_static_arcsec: float
    max_jitter_rms_arcsec: float
    fwhm_at_allocation_arcsec: float
    strehl_limit: float
    strehl_static: float
    max_jitter_rms_arcsec_strehl: float
    strehl_at_allocation: float
    allocation_arcsec: float

    @property
    def fwhm_margin_at_allocation_arcsec(self) -> float:
        """limit - FWHM at the allocation (negative: the band fails at the allocation)."""
        return self.limit_arcsec - self.fwhm_at_allocation_arcsec


@dataclass(frozen=True)
class Conflict:
    """Two requirements (or a requirement and a design assumption) that cannot both hold."""

    kind: str
    requirements: tuple[str, ...]
    band_nm: tuple[float, float]
    message: str


@dataclass(frozen=True)
class JitterBudget:
    """Per-band budgets and the conflicts found."""

    allocation_arcsec: float
    statistic: str
    bands: tuple[BandBudget, ...]
    conflicts: tuple[Conflict, ...] = field(default_factory=tuple)

    def to_dict(self) -> dict:
        """Plain-JSON view (the CLI's ``--json`` output)."""
        return {
            "allocation_arcsec": self.allocation_arcsec,
            "statistic": self.statistic,
            "bands": [{**b.__dict__, "band_nm": list(b.band_nm),
                       "fwhm_margin_at_allocation_arcsec": b.fwhm_margin_at_allocation_arcsec}
                      for b in self.bands],
            "conflicts": [{**c.__dict__, "band_nm": list(c.band_nm),
                           "requirements": list(c.requirements)} for c in self.conflicts],
        }


def _largest_sigma(g, value_at_zero: float) -> float:
    """Largest sigma >= 0 with g(sigma) <= 0 for a g increasing in sigma; 0 if g(0) > 0."""
    if value_at_zero > 0.0:
        return 0.0
    hi = 0.01
    for _ in range(60):
        if g(hi) > 0.0:
            break
        hi *= 2.0
    else:  # pragma: no cover - g never exceeds 0: no jitter limit at all
        return float("inf")
    return float(brentq(g, 0.0, hi, xtol=SIGMA_XTOL_ARCSEC, rtol=1e-12))


def max_jitter_for_fwhm(telescope: TelescopeSpec, band_nm, limit_arcsec: float,
                        statistic: Statistic = "worst") -> float:
    """Largest per-axis jitter sigma (arcsec) with FWHM <= ``limit_arcsec`` over ``band_nm``."""
    def g(s: float) -> float:
        return band_fwhm_arcsec(telescope, band_nm, s, statistic) - limit_arcsec

    return _largest_sigma(g, g(0.0))


def max_jitter_for_strehl(telescope: TelescopeSpec, band_nm, strehl_limit: float,
                          statistic: Statistic = "worst") -> float:
    """Largest per-axis jitter sigma (arcsec) with Strehl (jitter reading) >= ``strehl_limit``."""
    def g(s: float) -> float:
        return strehl_limit - strehl_ratio(telescope, band_nm, s, True, statistic)

    return _largest_sigma(g, g(0.0))


def jitter_budget(telescope: TelescopeSpec, fgs_allocation_arcsec: float = 0.03, *,
                  statistic: Statistic = "worst") -> JitterBudget:
    """The GB-OTA-050 / GB-OTA-060 jitter budget of every ``telescope.fwhm_benchmarks`` band
    beside GB-FGS-010's allocation (``.bands``, ``.conflicts``; module docstring)."""
    if not fgs_allocation_arcsec >= 0.0:
        raise ValueError(f"fgs_allocation_arcsec must be >= 0, got {fgs_allocation_arcsec}")
    alloc = float(fgs_allocation_arcsec)
    s_lim = float(telescope.strehl_min)
    bands, conflicts = [], []
    for bench in telescope.fwhm_benchmarks:
        band = (float(bench.band_nm[0]), float(bench.band_nm[1]))
        lim = float(bench.fwhm_max_arcsec)
        b = BandBudget(
            band_nm=band, limit_arcsec=lim, statistic=statistic,
            fwhm_diffraction_arcsec=band_fwhm_arcsec(telescope, band, 0.0, statistic,
                                                     include_wfe=False),
            fwhm_static_arcsec=band_fwhm_arcsec(telescope, band, 0.0, statistic),
            max_jitter_rms_arcsec=max_jitter_for_fwhm(telescope, band, lim, statistic),
            fwhm_at_allocation_arcsec=band_fwhm_arcsec(telescope, band, alloc, statistic),
            strehl_limit=s_lim,
            strehl_static=strehl_ratio(telescope, band, 0.0, False, "worst"),
            max_jitter_rms_arcsec_strehl=max_jitter_for_strehl(telescope, band, s_lim),
            strehl_at_allocation=strehl_ratio(telescope, band, alloc, True, "worst"),
            allocation_arcsec=alloc)
        bands.append(b)
        conflicts.extend(_band_conflicts(b))
    return JitterBudget(allocation_arcsec=alloc, statistic=statistic, bands=tuple(bands),
                        conflicts=tuple(conflicts))


def _band_conflicts(b: BandBudget) -> list[Conflict]:
    lo, hi = b.band_nm
    where = f"{lo:g}-{hi:g} nm"
    out = []
    if b.fwhm_static_arcsec > b.limit_arcsec:
        out.append(Conflict(
            "optics_exceed_fwhm_limit", ("GB-OTA-050",), b.band_nm,
            f"{where}: the optics alone give FWHM {b.fwhm_static_arcsec:.4f}\" > "
            f"{b.limit_arcsec:g}\" (diffraction {b.fwhm_diffraction_arcsec:.4f}\"); no jitter "
            f"is allowed, so GB-OTA-050 cannot hold with the assumed aperture/obscuration/WFE"))
    elif b.allocation_arcsec > b.max_jitter_rms_arcsec:
        out.append(Conflict(
            "allocation_exceeds_fwhm_budget", ("GB-OTA-050", "GB-FGS-010"), b.band_nm,
            f"{where}: GB-FGS-010 allows {b.allocation_arcsec:g}\" RMS per axis, which gives "
            f"FWHM {b.fwhm_at_allocation_arcsec:.4f}\" > {b.limit_arcsec:g}\"; GB-OTA-050 "
            f"needs jitter <= {b.max_jitter_rms_arcsec:.4f}\" RMS per axis"))
    if b.strehl_static < b.strehl_limit:
        out.append(Conflict(
            "static_strehl_below_limit", ("GB-OTA-060",), b.band_nm,
            f"{where}: static-WFE Strehl {b.strehl_static:.3f} < {b.strehl_limit:g} "
            f"(OTA reading of GB-OTA-060; the WFE budget is too large)"))
    elif b.allocation_arcsec > b.max_jitter_rms_arcsec_strehl:
        out.append(Conflict(
            "allocation_exceeds_strehl_budget", ("GB-OTA-060", "GB-FGS-010"), b.band_nm,
            f"{where}: reading GB-OTA-060 with jitter, Strehl at {b.allocation_arcsec:g}\" is "
            f"{b.strehl_at_allocation:.3f} < {b.strehl_limit:g}; it needs jitter <= "
            f"{b.max_jitter_rms_arcsec_strehl:.4f}\" RMS per axis"))
    return out


__all__ = ["BandBudget", "Conflict", "JitterBudget", "jitter_budget",
           "max_jitter_for_fwhm", "max_jitter_for_strehl"]
