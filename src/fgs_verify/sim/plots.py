"""Figures of simulation results (matplotlib, Agg backend, imported lazily): residual
centroid vs time per controller (as the paper's figure), amplitude spectra before / after,
FSM commands. Each figure is written as PNG and SVG."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plotting import pyplot, save_figure
from .result import SimResult

AXES = ("x", "y")


def dft_amplitude_spectrum(values: np.ndarray, rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided DFT amplitude spectrum, unwindowed (same unit as ``values``: a sinusoid on a
    bin reads its amplitude) of (N,) or (N, c) samples after removing the mean: returns
    (frequencies Hz (F,), amplitudes (F,) or (F, c)). The flight analysis' spectrum of
    resampled telemetry is Hann-windowed and detrended:
    :func:`fgs_verify.disturbance.analysis.windowed_amplitude_spectrum`."""
    v = np.asarray(values, dtype=float)
    v = v - v.mean(axis=0)
    n = v.shape[0]
    amp = np.abs(np.fft.rfft(v, axis=0)) * 2.0 / n
    return np.fft.rfftfreq(n, 1.0 / rate_hz), amp


def plot_results(results: list[SimResult], folder: str | Path, *, stem: str = "sim",
                 max_points: int = 20_000) -> list[Path]:
    """Write the three figures for ``results`` (one or more controllers, same disturbance)."""
    plt = pyplot()
    folder = Path(folder)
    written: list[Path] = []
    first = results[0]
    t = first.time_s
    k0 = int(np.searchsorted(t, first.settle_s))
    step = max(1, (t.shape[0] - k0) // max_points)
    sl = slice(k0, None, step)
    # 1. residual centroid vs time (mas), one row per axis
    fig, axs = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    for i, ax in enumerate(axs):
        for r in results:
            res = r.signals["residual_arcsec"].values[sl, i] * 1e3
            std = r.metrics[f"residual_std_mas_{AXES[i]}"]
            ax.plot(t[sl], res, lw=0.6, label=f"{r.controller.upper()} (std {std:.1f} mas)")
        ax.set_ylabel(f"{AXES[i]} residual [mas]")
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
    axs[-1].set_xlabel("time [s]")
    fig.suptitle(f"{first.model}: residual centroid, sensors {first.sensors}")
    written += save_figure(fig, folder, f"{stem}_residual")
    # 2. amplitude spectra before / after (mas)
    fig, axs = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    rate = first.base_rate_hz
    f_in, a_in = dft_amplitude_spectrum(first.signals["input_arcsec"].values[k0:], rate)
    keep = (f_in > 0) & (f_in <= 5.0)
    for i, ax in enumerate(axs):
        ax.semilogy(f_in[keep], a_in[keep, i] * 1e3, lw=0.8, color="k", label="input (FGS off)")
        for r in results:
            f, a = dft_amplitude_spectrum(r.signals["residual_arcsec"].values[k0:], rate)
            ax.semilogy(f[keep], a[keep, i] * 1e3, lw=0.7, label=r.controller.upper())
        ax.set_xlabel("frequency [Hz]")
        ax.set_title(f"{AXES[i]} axis")
        ax.grid(alpha=0.3, which="both")
    axs[0].set_ylabel("amplitude [mas]")
    axs[0].legend(fontsize=8)
    written += save_figure(fig, folder, f"{stem}_spectrum")
    # 3. FSM commands (mrad)
    fig, axs = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    for i, ax in enumerate(axs):
        for r in results:
            ax.plot(t[sl], r.signals["command_mrad"].values[sl, i], lw=0.6,
                    label=r.controller.upper())
        ax.set_ylabel(f"{'theta' if i == 0 else 'phi'} command [mrad]")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axs[-1].set_xlabel("time [s]")
    written += save_figure(fig, folder, f"{stem}_command")
    return written
