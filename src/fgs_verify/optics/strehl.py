"""Strehl ratio: from the PSF peak, and the closed-form approximations used to cross-check it.

The model's Strehl is the peak ratio PSF(0) / PSF_diffraction(0) of unit-energy PSFs
(:class:`~fgs_verify.optics.psf.RadialPsf`). The approximations below are oracles only.
"""

from __future__ import annotations

import math

from ..units import arcsec_to_rad, nm_to_m
from .psf import RadialPsf


def strehl_from_peak(psf: RadialPsf, reference: RadialPsf) -> float:
    """PSF(0) / PSF_ref(0): both unit-energy, ``reference`` the aberration-free PSF."""
    return psf.peak / reference.peak


def extended_marechal_strehl(wfe_rms_nm: float, wavelength_nm: float) -> float:
    """Extended Marechal (Mahajan 1983): S = exp(-(2 pi sigma_w / lambda)^2)."""
    return math.exp(-((2.0 * math.pi * wfe_rms_nm / wavelength_nm) ** 2))


def marechal_strehl(wfe_rms_nm: float, wavelength_nm: float) -> float:
    """Marechal: S = 1 - (2 pi sigma_w / lambda)^2 (small WFE only)."""
    return 1.0 - (2.0 * math.pi * wfe_rms_nm / wavelength_nm) ** 2


def jitter_strehl_approx(jitter_rms_arcsec: float, aperture_m: float,
                         wavelength_nm: float) -> float:
    """Jitter-only Strehl, S_j ~ 1 / (1 + (pi^2/2) (sigma D / lambda)^2), sigma per axis (rad)."""
    x = arcsec_to_rad(jitter_rms_arcsec) * aperture_m / nm_to_m(wavelength_nm)
    return 1.0 / (1.0 + 0.5 * math.pi**2 * x**2)


__all__ = [
    "extended_marechal_strehl",
    "jitter_strehl_approx",
    "marechal_strehl",
    "strehl_from_peak",
]
