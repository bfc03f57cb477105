"""Replay of recorded FSC telemetry as the simulator's disturbance (star motion, FGS off)."""

from __future__ import annotations

import numpy as np

from ..errors import TelemetryError
from .telemetry_model import Telemetry


def replay_focal_plane_arcsec(telemetry: Telemetry, t_s: np.ndarray, *,
                              start_s: float = 0.0) -> np.ndarray:
    """Star motion (FGS off) for the simulator, from the FSC record, at sim times t_s (N,).

    The mean of all FSC cameras in sky arcsec, each linearly interpolated between its time
    stamps, minus its mean over the record. Sim time 0 is the record time
    ``start_s`` after the latest first FSC sample (so every camera has data). The FSC record
    still carries its sensor effects (exposure averaging, noise, quantisation, and its delay
    behind the true motion, which a constant time origin does not matter for). Returns
    (N, 2) arcsec; :class:`TelemetryError` when t_s runs past the record.
    """
    cams = telemetry.fsc
    if not cams:
        raise TelemetryError("telemetry has no FSC sensor to replay as the disturbance")
    t = np.asarray(t_s, dtype=float)
    t0 = max(c.t_s[0] for c in cams) + float(start_s)
    t_end = min(c.t_s[-1] for c in cams)
    need = t0 + t
    if t.size and (t.min() < 0.0 or need.max() > t_end + 1e-9):
        raise TelemetryError(f"telemetry FSC record covers {t_end - t0:.3f} s after "
                             f"start_s = {start_s:g} s but the simulation needs "
                             f"t = {t.min():.3f} .. {t.max():.3f} s")
    acc = np.zeros((t.size, 2))
    for c in cams:
        xy = telemetry.fsc_arcsec(c.name)
        xy = xy - xy.mean(axis=0)
        acc[:, 0] += np.interp(need, c.t_s, xy[:, 0])
        acc[:, 1] += np.interp(need, c.t_s, xy[:, 1])
    return acc / len(cams)
