"""Figures of the flight analysis, like the paper's: centroid scatter on the 1/10-px grid,
FSC1/FSC2/gyro time series, amplitude spectrum. matplotlib (Agg) is imported lazily."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plotting import pyplot, save_figure
from .analysis import AXES, FlightAnalysis
from .telemetry import Telemetry


def _grid(ax, xy: np.ndarray, quantum_px: float) -> None:
    """Draw the quantisation grid as two line collections (cheap, unlike minor ticks)."""
    lo, hi = xy.min(axis=0) - quantum_px, xy.max(axis=0) + quantum_px
    if np.any((hi - lo) / quantum_px > 400):  # too dense to see; skip
        return
    gx = np.arange(np.floor(lo[0] / quantum_px), np.ceil(hi[0] / quantum_px) + 1) * quantum_px
    gy = np.arange(np.floor(lo[1] / quantum_px), np.ceil(hi[1] / quantum_px) + 1) * quantum_px
    ax.vlines(gx, gy[0], gy[-1], lw=0.25, color="0.7", zorder=0)
    ax.hlines(gy, gx[0], gx[-1], lw=0.25, color="0.7", zorder=0)
    ax.set_xlim(gx[0], gx[-1])
    ax.set_ylim(gy[0], gy[-1])


def zoom_window_px(xy: np.ndarray, quantum_px: float, half_cells: int = 6
                   ) -> tuple[float, float, float, float]:
    """(x0, x1, y0, y1) px: a window of 2 ``half_cells`` grid cells per side, on grid lines,
    around the median centroid, where the 1/10-px grid is visible point by point."""
    centre = np.round(np.median(xy, axis=0) / quantum_px) * quantum_px
    h = (half_cells + 0.5) * quantum_px
    return (float(centre[0] - h), float(centre[0] + h), float(centre[1] - h),
            float(centre[1] + h))


def plot_scatter(tel: Telemetry, out_dir: Path, *, quantum_px: float = 0.1) -> list[Path]:
    """Centroid scatter of each FSC in px with the quantisation grid drawn, each beside a
    zoom of a few grid cells around the median, where the discrete 1/10-px positions are
    visible point by point."""
    plt = pyplot()
    cams = tel.fsc
    fig, axes = plt.subplots(1, 2 * len(cams), figsize=(4.2 * 2 * len(cams), 4.6),
                             squeeze=False)
    for k, cam in enumerate(cams):
        ax, zax = axes[0, 2 * k], axes[0, 2 * k + 1]
        ax.plot(cam.xy[:, 0], cam.xy[:, 1], ".", ms=2, alpha=0.4)
        ax.set_title(f"{cam.name}: {cam.samples} centroids")
        ax.set_xlabel("x centroid [px]")
        ax.set_ylabel("y centroid [px]")
        _grid(ax, cam.xy, quantum_px)
        ax.set_aspect("equal", adjustable="box")
        x0, x1, y0, y1 = zoom_window_px(cam.xy, quantum_px)
        ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, color="C3", lw=1))
        gx = np.arange(round(x0 / quantum_px), round(x1 / quantum_px) + 1) * quantum_px
        gy = np.arange(round(y0 / quantum_px), round(y1 / quantum_px) + 1) * quantum_px
        zax.vlines(gx, y0, y1, lw=0.4, color="0.75", zorder=0)
        zax.hlines(gy, x0, x1, lw=0.4, color="0.75", zorder=0)
        sel = ((cam.xy[:, 0] >= x0) & (cam.xy[:, 0] <= x1)
               & (cam.xy[:, 1] >= y0) & (cam.xy[:, 1] <= y1))
        zax.plot(cam.xy[sel, 0], cam.xy[sel, 1], "o", ms=4, alpha=0.12, color="C3")
        zax.set_xlim(x0, x1)
        zax.set_ylim(y0, y1)
        zax.set_aspect("equal", adjustable="box")
        zax.set_title(f"{cam.name} zoom (red box): {int(sel.sum())} centroids on the "
                      f"{quantum_px:g}-px grid", fontsize=8)
        zax.set_xlabel("x centroid [px]")
    fig.suptitle(f"FSC centroids (grid: {quantum_px:g} px)"
                 + (" — SYNTHETIC" if tel.synthetic else ""))
    paths = save_figure(fig, out_dir, "centroid_scatter")
    return paths


def plot_time_series(analysis: FlightAnalysis, out_dir: Path, *, window_s: float = 10.0
                     ) -> list[Path]:
    """FSC1/FSC2 (zero-order hold) and the integrated gyro over a window, per axis."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    fscs = [s for s in analysis.sensors.values() if s.kind == "fsc"]
    t0 = max(s.angle_t_s[0] for s in analysis.sensors.values())
    ref = fscs[0]
    for i, (ax, name) in enumerate(zip(axes, AXES, strict=True)):
        for s in analysis.sensors.values():
            sel = (s.angle_t_s >= t0) & (s.angle_t_s <= t0 + window_s)
            t, y = s.angle_t_s[sel], s.angle_arcsec[sel, i]
            if s.kind == "gyro" and t.size > 2:
                # the gyro gives angle changes only, and its integral random-walks: fit its
                # offset and drift to the FSC over the window (as an estimator would)
                diff = y - np.interp(t, ref.angle_t_s, ref.angle_arcsec[:, i])
                y = y - np.polyval(np.polyfit(t - t0, diff, 1), t - t0)
            ax.plot(t - t0, y, label=s.name, lw=1.0,
                    drawstyle="steps-post" if s.kind == "fsc" else "default")
        ax.set_ylabel(f"{name} [arcsec]")
        ax.grid(lw=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel(f"time since {t0:.2f} s [s]")
    fig.suptitle(f"{len(fscs)} FSC (zero-order hold) and integrated gyro "
                 "(offset and drift fitted to the FSC in the window)", fontsize=10)
    paths = save_figure(fig, out_dir, "time_series")
    return paths


def spectrum_ylim_arcsec(analysis: FlightAnalysis, axis: int, min_hz: float,
                         max_hz: float) -> float:
    """Upper amplitude limit (arcsec) of the spectrum panel: 1.3 x the largest amplitude of
    any sensor within [min_hz, max_hz], so the near-0-Hz drift leakage (large for the
    integrated gyro) does not flatten the lines."""
    top = 0.0
    for s in analysis.sensors.values():
        f = s.spectrum.frequency_hz
        band = (f >= min_hz) & (f <= max_hz)
        if band.any():
            top = max(top, float(np.max(s.spectrum.amplitude_arcsec[band, axis])))
    return 1.3 * top if top > 0.0 else 1.0


def plot_spectrum(analysis: FlightAnalysis, out_dir: Path, *, max_hz: float = 1.5,
                  min_peak_hz: float = 0.05) -> list[Path]:
    """FFT amplitude spectrum per sensor and axis, with the detected peaks marked (the
    amplitude axis is scaled to the band above ``min_peak_hz``; drift leakage below it is
    clipped)."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    # gyro first and thinner, so the FSC curves (the paper's figure) stay visible on top
    order = sorted(analysis.sensors.values(), key=lambda s: s.kind != "gyro")
    for i, (ax, name) in enumerate(zip(axes, AXES, strict=True)):
        for s in order:
            f, a = s.spectrum.frequency_hz, s.spectrum.amplitude_arcsec[:, i]
            sel = f <= max_hz
            ax.plot(f[sel], a[sel], lw=0.6 if s.kind == "gyro" else 0.9, label=s.name,
                    alpha=0.6 if s.kind == "gyro" else 1.0)
        ax.set_xlim(0.0, max_hz)
        ax.set_ylim(0.0, spectrum_ylim_arcsec(analysis, i, min_peak_hz, max_hz))
        for p in analysis.peaks[name]:
            ax.axvline(p.frequency_hz, color="k", lw=0.5, ls=":")
            ax.annotate(f"{p.frequency_hz:.4f} Hz", (p.frequency_hz, p.amplitude_arcsec),
                        fontsize=7, rotation=90, va="bottom")
        ax.set_ylabel(f"{name} amplitude [arcsec]")
        ax.grid(lw=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("frequency [Hz]")
    fig.suptitle("FFT amplitude spectrum (Hann window)")
    paths = save_figure(fig, out_dir, "amplitude_spectrum")
    return paths


def write_figures(tel: Telemetry, analysis: FlightAnalysis, out_dir: str | Path) -> list[Path]:
    """All three figures as PNG and SVG in ``out_dir`` (created); returns the paths."""
    d = Path(out_dir)
    d.mkdir(parents=True, exist_ok=True)
    return plot_scatter(tel, d) + plot_time_series(analysis, d) + plot_spectrum(analysis, d)
