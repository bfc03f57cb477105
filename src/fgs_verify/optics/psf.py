"""Azimuthally symmetric PSF of an annular pupil with static WFE and Gaussian LOS jitter.

Method (exact for the stated model, no FFT grid):

1. **Diffraction.** The OTF of an annular pupil (outer diameter D, linear obscuration eps)
   is the normalised autocorrelation of the annulus, written with the closed-form overlap
   area of two circles: T(nu) = [O(1,1,2nu) - 2 O(1,eps,2nu) + O(eps,eps,2nu)] / (pi(1-eps^2)),
   nu = f / f_c, f_c = D / lambda (cycles/rad), T(0) = 1, T = 0 for nu >= 1.
2. **Static WFE.** A Gaussian random phase screen of RMS sigma_phi = 2 pi sigma_w / lambda
   and Gaussian correlation c(r) = exp(-(r/l)^2) in the pupil multiplies the OTF (ensemble
   average, Goodman, *Statistical Optics*, ch. 8) by exp(-sigma_phi^2 (1 - c(nu D))). The
   Strehl tends to the extended Marechal value exp(-sigma_phi^2) when l << D (light goes to a
   wide halo) and the core broadens when l ~ D. Deterministic: no seed is needed.
3. **Jitter.** A per-axis Gaussian LOS jitter sigma (isotropic) multiplies the OTF by
   exp(-2 pi^2 sigma^2 f^2): the exact convolution, done in the frequency domain.
4. **Image.** The PSF is the Hankel transform of the radial OTF,
   PSF(theta) = int_0^fc OTF(f) J0(2 pi f theta) 2 pi f df (unit energy, 1/arcsec^2),
   integrated with composite Gauss-Legendre panels split at the OTF's kinks
   (nu = eps, (1-eps)/2, (1+eps)/2). A :class:`RadialPsf` stores the quadrature as
   PSF(theta) = sum_k c_k J0(w_k theta), so a polychromatic PSF is a concatenation.
5. **FWHM** is measured on the PSF profile: the first radius where PSF = peak/2, bracketed on
   a grid and refined with Brent's method (not the quadrature approximation).

Angles are arcsec on the sky, wavelengths nm, lengths m.
"""

from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from scipy.special import j0

from ..units import ARCSEC_PER_RAD, nm_to_m

#: Gauss-Legendre nodes per OTF panel (panels are split at the OTF's kinks).
NODES_PER_PANEL = 48
#: FWHM = 2 sqrt(2 ln 2) sigma for a Gaussian.
GAUSS_FWHM_PER_SIGMA = 2.0 * np.sqrt(2.0 * np.log(2.0))


def _circle_overlap(r1: float, r2: float, d: np.ndarray) -> np.ndarray:
    """Overlap area of two discs of radii ``r1``, ``r2`` with centres ``d`` apart (d >= 0)."""
    d = np.asarray(d, dtype=float)
    out = np.zeros_like(d)
    if r1 <= 0.0 or r2 <= 0.0:
        return out
    inside = d <= abs(r1 - r2)
    out[inside] = np.pi * min(r1, r2) ** 2
    lens = (~inside) & (d < r1 + r2)
    dl = d[lens]
    a1 = np.clip((dl**2 + r1**2 - r2**2) / (2.0 * dl * r1), -1.0, 1.0)
    a2 = np.clip((dl**2 + r2**2 - r1**2) / (2.0 * dl * r2), -1.0, 1.0)
    k = (-dl + r1 + r2) * (dl + r1 - r2) * (dl - r1 + r2) * (dl + r1 + r2)
    out[lens] = r1**2 * np.arccos(a1) + r2**2 * np.arccos(a2) - 0.5 * np.sqrt(np.maximum(k, 0.0))
    return out


def annular_otf(nu: np.ndarray, obscuration: float) -> np.ndarray:
    """Diffraction OTF of an annular pupil.

    Parameters
    ----------
    nu : (K,) normalised spatial frequency f / f_c, f_c = D / lambda; 0 <= nu.
    obscuration : linear central obscuration eps, 0 <= eps < 1.

    Returns
    -------
    (K,) OTF, 1 at nu = 0, 0 for nu >= 1.
    """
    eps = float(obscuration)
    d = 2.0 * np.asarray(nu, dtype=float)  # pupil shift in units of the outer radius
    area = (_circle_overlap(1.0, 1.0, d) - 2.0 * _circle_overlap(1.0, eps, d)
            + _circle_overlap(eps, eps, d))
    return np.maximum(area, 0.0) / (np.pi * (1.0 - eps**2))


def gaussian_jitter_otf(f_cyc_per_arcsec: np.ndarray, jitter_rms_arcsec: float) -> np.ndarray:
    """OTF of an isotropic Gaussian LOS jitter with per-axis RMS ``jitter_rms_arcsec``."""
    f = np.asarray(f_cyc_per_arcsec, dtype=float)
    return np.exp(-2.0 * np.pi**2 * jitter_rms_arcsec**2 * f**2)


def random_wfe_otf(shift_m: np.ndarray, wfe_rms_nm: float, wavelength_nm: float,
                   correlation_length_m: float) -> np.ndarray:
    """Mean OTF factor of a Gaussian random phase screen (see the module docstring).

    ``shift_m`` (K,): pupil shear lambda*f in m; returns (K,) factor in (0, 1].
    """
    sigma_phi2 = (2.0 * np.pi * wfe_rms_nm / wavelength_nm) ** 2
    c = np.exp(-(np.asarray(shift_m, dtype=float) / correlation_length_m) ** 2)
    return np.exp(-sigma_phi2 * (1.0 - c))


@dataclass(frozen=True, eq=False)
class RadialPsf:
    """An azimuthally symmetric PSF, PSF(theta) = sum_k coeff[k] * J0(omega[k] * theta).

    ``omega_rad_per_arcsec`` (K,) angular spatial frequencies 2 pi f; ``coeff`` (K,)
    quadrature weights times OTF times 2 pi f, so PSF is in 1/arcsec^2 and, for a
    unit-energy OTF (OTF(0) = 1), integrates to 1. ``scale_arcsec`` is a length scale of the
    core used to bracket the half maximum (lambda_min / D in arcsec).
    """

    omega_rad_per_arcsec: np.ndarray
    coeff: np.ndarray
    scale_arcsec: float

    def __post_init__(self) -> None:
        # instances are shared through caches: make the arrays read-only
        self.omega_rad_per_arcsec.setflags(write=False)
        self.coeff.setflags(write=False)

    def profile(self, theta_arcsec) -> np.ndarray:
        """PSF at radii ``theta_arcsec`` (any shape) in 1/arcsec^2."""
        th = np.asarray(theta_arcsec, dtype=float)
        flat = th.reshape(-1)
        out = np.empty(flat.shape)
        for i0 in range(0, flat.size, 256):  # chunks bound the (chunk, K) temporary
            blk = flat[i0:i0 + 256]
            out[i0:i0 + 256] = j0(np.outer(blk, self.omega_rad_per_arcsec)) @ self.coeff
        return out.reshape(th.shape)

    @property
    def peak(self) -> float:
        """PSF(0) = sum of the coefficients, 1/arcsec^2."""
        return float(np.sum(self.coeff))

    def fwhm_arcsec(self) -> float:
        """Full width at half maximum measured on the profile, arcsec.

        The half-maximum radius is bracketed on a geometric grid (ratio 1.25, from
        0.25 ``scale_arcsec``) and refined with Brent's method. The core {PSF > peak/2} is
        connected (rings of an annular pupil stay below half the peak), so the first grid
        point below half the peak brackets the unique crossing.
        """
        half = 0.5 * self.peak
        lo = 0.0
        theta0 = 0.25 * self.scale_arcsec
        for block in range(40):
            grid = theta0 * 1.25 ** np.arange(8 * block, 8 * block + 8)
            vals = self.profile(grid) - half
            idx = np.flatnonzero(vals <= 0.0)
            if idx.size:
                k = int(idx[0])
                hi = float(grid[k])
                if vals[k] == 0.0:
                    return 2.0 * hi
                lo = float(grid[k - 1]) if k > 0 else lo
                r = brentq(lambda t: float(self.profile(np.array([t]))[0]) - half, lo, hi,
                           xtol=1e-12 * self.scale_arcsec, rtol=1e-13)
                return 2.0 * r
            lo = float(grid[-1])
        raise ArithmeticError("PSF half maximum not found")

    @staticmethod
    def mix(psfs: list[RadialPsf], weights: np.ndarray) -> RadialPsf:
        """Weighted mean sum_i w_i PSF_i / sum_i w_i (for polychromatic PSFs)."""
        w = np.asarray(weights, dtype=float)
        w = w / w.sum()
        return RadialPsf(
            omega_rad_per_arcsec=np.concatenate([p.omega_rad_per_arcsec for p in psfs]),
            coeff=np.concatenate([wi * p.coeff for wi, p in zip(w, psfs, strict=True)]),
            scale_arcsec=min(p.scale_arcsec for p in psfs))


@functools.lru_cache(maxsize=16)
def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """``leggauss(n)`` once per ``n`` (it costs ~1 ms and PSFs ask for it thousands of
    times); read-only, the callers only scale it."""
    x, w = np.polynomial.legendre.leggauss(n)
    x.flags.writeable = w.flags.writeable = False
    return x, w


def _panel_nodes(breaks: list[float], n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = _gauss_legendre(n)
    nodes, weights = [], []
    for a, b in itertools.pairwise(breaks):
        nodes.append(0.5 * (b - a) * x + 0.5 * (b + a))
        weights.append(0.5 * (b - a) * w)
    return np.concatenate(nodes), np.concatenate(weights)


def psf_from_radial_otf(f_cyc_per_arcsec: np.ndarray, quad_weights: np.ndarray,
                        otf: np.ndarray, scale_arcsec: float) -> RadialPsf:
    """PSF from a radial OTF sampled at quadrature nodes ``f_cyc_per_arcsec`` (K,).

    ``quad_weights`` (K,) integrate over f (cycles/arcsec); ``otf`` (K,) the OTF there.
    """
    f = np.asarray(f_cyc_per_arcsec, dtype=float)
    coeff = np.asarray(quad_weights, dtype=float) * np.asarray(otf, dtype=float) * 2.0 * np.pi * f
    return RadialPsf(omega_rad_per_arcsec=2.0 * np.pi * f, coeff=coeff,
                     scale_arcsec=float(scale_arcsec))


def monochromatic_psf(aperture_m: float, obscuration: float, wavelength_nm: float,
                      jitter_rms_arcsec: float = 0.0, wfe_rms_nm: float = 0.0,
                      wfe_correlation_length_m: float = 1.0,
                      nodes_per_panel: int = NODES_PER_PANEL) -> RadialPsf:
    """Monochromatic PSF (unit energy) of the annular pupil with WFE and jitter.

    Parameters: ``aperture_m`` D (m), ``obscuration`` linear eps in [0, 1), ``wavelength_nm``,
    ``jitter_rms_arcsec`` per-axis Gaussian sigma, ``wfe_rms_nm`` static WFE (nm RMS),
    ``wfe_correlation_length_m`` its correlation length in the pupil (m).
    """
    if not 0.0 <= obscuration < 1.0:
        raise ValueError(f"obscuration must be in [0, 1), got {obscuration}")
    if aperture_m <= 0.0 or wavelength_nm <= 0.0 or jitter_rms_arcsec < 0.0 or wfe_rms_nm < 0.0:
        raise ValueError("aperture and wavelength must be > 0; jitter and WFE >= 0")
    lam_m = nm_to_m(wavelength_nm)
    fc = aperture_m / lam_m / ARCSEC_PER_RAD  # cutoff, cycles/arcsec
    eps = float(obscuration)
    cuts = {0.0, 1.0}
    if eps > 0.0:
        cuts |= {eps, 0.5 * (1.0 - eps), 0.5 * (1.0 + eps)}
    if jitter_rms_arcsec > 0.0:
        # the jitter OTF is below exp(-40) beyond nu_max: stop there and resolve its decay
        nu_max = math.sqrt(40.0) / (math.pi * math.sqrt(2.0) * jitter_rms_arcsec * fc)
        if nu_max < 1.0:
            cuts = {c for c in cuts if c < nu_max} | {nu_max * k / 4.0 for k in range(5)}
    breaks = sorted(c for c in cuts if 0.0 <= c <= 1.0)
    breaks = [b for i, b in enumerate(breaks) if i == 0 or b - breaks[i - 1] > 1e-12]
    nu, w = _panel_nodes(breaks, nodes_per_panel)
    otf = annular_otf(nu, eps)
    if jitter_rms_arcsec > 0.0:
        otf = otf * gaussian_jitter_otf(nu * fc, jitter_rms_arcsec)
    if wfe_rms_nm > 0.0:
        otf = otf * random_wfe_otf(nu * aperture_m, wfe_rms_nm, wavelength_nm,
                                   wfe_correlation_length_m)
    return psf_from_radial_otf(nu * fc, w * fc, otf, scale_arcsec=1.0 / fc)


def band_wavelengths_nm(band_nm: tuple[float, float], samples: int) -> np.ndarray:
    """``samples`` evenly spaced wavelengths over ``band_nm`` (edges included), nm."""
    lo, hi = float(band_nm[0]), float(band_nm[1])
    if hi == lo:
        return np.array([lo])
    return np.linspace(lo, hi, samples)


def trapezoid_weights(x: np.ndarray) -> np.ndarray:
    """Trapezoid-rule weights for samples ``x`` (1 for a single sample)."""
    if x.size == 1:
        return np.ones(1)
    dx = np.diff(x)
    w = np.zeros_like(x)
    w[:-1] += 0.5 * dx
    w[1:] += 0.5 * dx
    return w


def psf_image(psf: RadialPsf, half_width_arcsec: float, n_px: int = 201) -> tuple[np.ndarray,
                                                                                  np.ndarray]:
    """2-D image of ``psf`` on an ``n_px`` x ``n_px`` grid spanning +-``half_width_arcsec``.

    Returns ``(axis_arcsec (n_px,), image (n_px, n_px) in 1/arcsec^2)``; the profile is
    sampled on a fine radial grid and interpolated onto the pixel radii.
    """
    axis = np.linspace(-half_width_arcsec, half_width_arcsec, n_px)
    r = np.hypot(axis[:, None], axis[None, :])
    r_grid = np.linspace(0.0, float(r.max()), 4 * n_px)
    prof = psf.profile(r_grid)
    return axis, np.interp(r, r_grid, prof)


__all__ = [
    "GAUSS_FWHM_PER_SIGMA",
    "RadialPsf",
    "annular_otf",
    "band_wavelengths_nm",
    "gaussian_jitter_otf",
    "monochromatic_psf",
    "psf_from_radial_otf",
    "psf_image",
    "random_wfe_otf",
    "trapezoid_weights",
]
