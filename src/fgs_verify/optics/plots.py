"""Figures of the optics performance model (matplotlib Agg, imported lazily): PNG + SVG."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plotting import pyplot, save_figure
from ..spec.telescope import TelescopeSpec
from . import performance as perf
from .psf import RadialPsf, psf_image


def _band_psf(telescope: TelescopeSpec, band_nm, jitter_arcsec: float, wfe: bool,
              elevation_deg) -> RadialPsf:
    key = perf._optics_key(telescope, elevation_deg, wfe)
    wl, w = perf.band_samples(telescope, band_nm)
    return perf._band(*key, wl, w, float(jitter_arcsec))


def plot_psf(telescope: TelescopeSpec, band_nm: tuple[float, float], jitter_rms_arcsec: float,
             out_dir: str | Path, *, model_name: str, elevation_deg: float | None = None,
             limit_arcsec: float | None = None) -> list[Path]:
    """PSF image (log scale) and radial profiles: diffraction, + static WFE, + jitter.

    Profiles are normalised to the diffraction peak, so the peak height is the Strehl.
    Returns the PNG and SVG paths.
    """
    plt = pyplot()
    diff = _band_psf(telescope, band_nm, 0.0, False, elevation_deg)
    stat = _band_psf(telescope, band_nm, 0.0, True, elevation_deg)
    full = _band_psf(telescope, band_nm, jitter_rms_arcsec, True, elevation_deg)
    fwhm = full.fwhm_arcsec()
    half_width = 2.0 * fwhm
    ax_arcsec, img = psf_image(full, half_width, 201)
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(11, 4.6))
    extent = [ax_arcsec[0] * 1e3, ax_arcsec[-1] * 1e3, ax_arcsec[0] * 1e3, ax_arcsec[-1] * 1e3]
    im = a0.imshow(np.log10(np.maximum(img / img.max(), 1e-6)), origin="lower", extent=extent,
                   cmap="magma", vmin=-4, vmax=0)
    a0.add_patch(plt.Circle((0, 0), fwhm / 2 * 1e3, fill=False, color="cyan", lw=1.0,
                            label=f"FWHM {fwhm * 1e3:.1f} mas"))
    a0.set_xlabel("x [mas]")
    a0.set_ylabel("y [mas]")
    a0.set_title("band PSF, log10(I / I_peak)")
    a0.legend(loc="upper right", fontsize=8)
    fig.colorbar(im, ax=a0, shrink=0.85)
    r = np.linspace(0.0, 2.0 * half_width, 600)
    p0 = diff.peak
    wfe_nm = perf.total_wfe_rms_nm(telescope, elevation_deg)
    for psf, label, style in ((diff, "diffraction only", "k--"),
                              (stat, f"+ static WFE {wfe_nm:g} nm RMS", "C0-"),
                              (full, f"+ jitter {jitter_rms_arcsec * 1e3:g} mas RMS/axis", "C3-")):
        a1.plot(r * 1e3, psf.profile(r) / p0, style,
                label=f"{label}: FWHM {psf.fwhm_arcsec() * 1e3:.1f} mas, "
                      f"S {psf.peak / p0:.3f}")
    a1.axvline(fwhm / 2 * 1e3, color="C3", lw=0.8, ls=":")
    a1.axhline(full.peak / p0 / 2, color="C3", lw=0.8, ls=":")
    if limit_arcsec is not None:
        a1.axvline(limit_arcsec / 2 * 1e3, color="C2", lw=1.2,
                   label=f"GB-OTA-050 limit / 2 ({limit_arcsec * 1e3:g} mas FWHM)")
    a1.set_xlabel("radius [mas]")
    a1.set_ylabel("I / I_peak(diffraction)")
    lo, hi = band_nm
    band_txt = f"{lo:g} nm" if lo == hi else f"{lo:g}-{hi:g} nm"
    a1.set_title(f"{model_name}: D = {telescope.aperture_diameter_m:g} m, "
                 f"eps = {telescope.obscuration_ratio:.3g}, {band_txt}")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    fig.tight_layout()
    stem = f"psf_{model_name}_{lo:g}-{hi:g}nm_{jitter_rms_arcsec * 1e3:g}mas"
    paths = save_figure(fig, out_dir, stem)
    return paths


def plot_budget(budget, out_dir: str | Path, *, model_name: str) -> list[Path]:
    """Largest jitter per band (FWHM and Strehl limits) against the GB-FGS-010 allocation."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    labels = [f"{b.band_nm[0]:g}-{b.band_nm[1]:g}" for b in budget.bands]
    x = np.arange(len(labels))
    fw = [b.max_jitter_rms_arcsec * 1e3 for b in budget.bands]
    sr = [b.max_jitter_rms_arcsec_strehl * 1e3 for b in budget.bands]
    ax.bar(x - 0.18, fw, 0.36, label="GB-OTA-050 (FWHM) budget", color="C0")
    ax.bar(x + 0.18, sr, 0.36, label="GB-OTA-060 with jitter (Strehl) budget", color="C1")
    ax.axhline(budget.allocation_arcsec * 1e3, color="C3", ls="--",
               label=f"GB-FGS-010 allocation {budget.allocation_arcsec * 1e3:g} mas")
    top = max([budget.allocation_arcsec * 1e3, *fw, *sr, 1e-3])
    ax.set_ylim(0.0, 1.35 * top)
    ax.set_xticks(x, labels)
    ax.set_xlabel("band [nm]")
    ax.set_ylabel("largest per-axis LOS jitter [mas RMS]")
    ax.set_title(f"{model_name}: jitter budget ({budget.statistic} wavelength); "
                 f"{len(budget.conflicts)} conflict(s)")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    paths = save_figure(fig, out_dir, f"jitter_budget_{model_name}")
    return paths


__all__ = ["plot_budget", "plot_psf"]
