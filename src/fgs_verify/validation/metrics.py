"""The validation metrics of one telemetry record (measured or simulated the same way).

From the mean of the FSC centroids (sky arcsec) of a record:

* ``rms_x_arcsec``, ``rms_y_arcsec``: per-axis std over the record;
* ``rpe_x_arcsec``, ``rpe_y_arcsec``: ECSS relative pointing error over disjoint windows of
  ``window_s`` (the std within each window), averaged over the record's windows;
* ``peak_x_hz``, ``peak_y_hz``: the strongest spectral peak between 0.05 and 2 Hz
  (:func:`fgs_verify.disturbance.analysis.find_peaks`);
* ``band_{lo}_{hi}_{x,y}_arcsec``: RMS in the frequency bands :data:`BANDS` (periodogram);
* ``lag_s``: the FSC lag behind the integrated gyro (when the record has a gyro).
"""

from __future__ import annotations

import numpy as np

from ..disturbance.analysis import (_mean_fsc, find_peaks, fsc_gyro_lag, sensor_angle_arcsec,
                                    windowed_amplitude_spectrum)
from ..disturbance.telemetry_model import Telemetry
import itertools

#: Bands of the band-power metrics, Hz: drift, the pendulation lines, the floor.
BANDS = ((0.01, 0.2), (0.2, 0.8), (0.8, 2.5))
AXES = ("x", "y")


def band_name(lo: float, hi: float, axis: str) -> str:
    return f"band_{lo:g}_{hi:g}_hz_{axis}_arcsec"


def record_metrics(tel: Telemetry, *, window_s: float = 60.0) -> dict[str, float]:
    """The metrics of ``tel`` (module docstring); units in the names."""
    t, xy = _mean_fsc(tel)
    out: dict[str, float] = {}
    std = xy.std(axis=0)
    for i, ax in enumerate(AXES):
        out[f"rms_{ax}_arcsec"] = float(std[i])
    edges = np.arange(t[0], t[-1] + 1e-9, window_s)
    for i, ax in enumerate(AXES):
        vals = [float(xy[(t >= a) & (t < b), i].std()) for a, b in itertools.pairwise(edges)
                if np.count_nonzero((t >= a) & (t < b)) > 2]
        out[f"rpe_{ax}_arcsec"] = float(np.mean(vals)) if vals else float("nan")
    rate = (t.size - 1) / float(t[-1] - t[0])
    spec = windowed_amplitude_spectrum(t, xy, rate)
    for i, ax in enumerate(AXES):
        pk = find_peaks(spec, i)
        out[f"peak_{ax}_hz"] = pk[0].frequency_hz if pk else float("nan")
    n = int(np.floor((t[-1] - t[0]) * rate)) + 1
    grid = t[0] + np.arange(n) / rate
    y = np.stack([np.interp(grid, t, xy[:, i]) for i in range(2)], axis=1)
    y = y - y.mean(axis=0)
    f = np.fft.rfftfreq(n, 1.0 / rate)
    per = 2.0 * np.abs(np.fft.rfft(y, axis=0)) ** 2 / (rate * n)
    df = rate / n
    for lo, hi in BANDS:
        sel = (f >= lo) & (f < hi)
        for i, ax in enumerate(AXES):
            out[band_name(lo, hi, ax)] = float(np.sqrt(per[sel, i].sum() * df))
    if tel.gyros:
        g = tel.gyros[0]
        try:
            out["lag_s"] = float(fsc_gyro_lag(t, xy, g.t_s, sensor_angle_arcsec(tel, g))[0])
        except Exception:          # too short an overlap: no lag metric
            pass
    return out


#: Units of the metrics, by name prefix.
def metric_unit(name: str) -> str:
    if name.endswith("_hz"):
        return "Hz"
    if name.endswith("_s"):
        return "s"
    return "arcsec"


__all__ = ["AXES", "BANDS", "band_name", "metric_unit", "record_metrics"]
