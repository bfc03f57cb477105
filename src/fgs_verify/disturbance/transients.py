"""Deterministic disturbance transients on the gondola axes (``disturbance.transients``).

Two shapes, each scaled per gondola axis (yaw, pitch, roll) by its amplitude A (arcsec) and
zero before its start t0:

* ``pendulation_kick``: ``A e^{-(t-t0)/tau} sin(2 pi f (t-t0))``, t >= t0: the free response
  of the pendulation mode to an impulse (a gust on the balloon, a momentum dump), starting at
  zero displacement. Closed forms (``u = t - t0`` from 0 to infinity, ``w = 2 pi f``):
  energy ``int x^2 du = A^2 / 2 * (tau/2 - (2/tau) / ((2/tau)^2 + 4 w^2))``; peak |x| at
  ``u* = atan(w tau) / w``: ``A sin(w u*) e^{-u*/tau}``.
* ``gust``: the 1-cosine discrete gust ``(A/2)(1 - cos(2 pi (t-t0)/T))`` on [t0, t0 + T]
  (the aeronautical discrete-gust shape, a band-limited pulse: its spectrum falls off as
  ``1/f^3`` above ``2/T``). Energy ``3 A^2 T / 8``, peak A at ``t0 + T/2``.

The generator samples them at its base rate and lets the source spline carry them to the
output rate, so the focal-plane series, its rate and the field rotation all include them.
"""

from __future__ import annotations

import math

import numpy as np


def kick_shape(u_s: np.ndarray, frequency_hz: float, decay_s: float) -> np.ndarray:
    """Unit-amplitude pendulation kick at times ``u_s`` after its start (0 for u < 0)."""
    u = np.asarray(u_s, dtype=float)
    on = u >= 0.0
    uu = np.where(on, u, 0.0)
    return np.where(on, np.exp(-uu / decay_s) * np.sin(2.0 * math.pi * frequency_hz * uu), 0.0)


def gust_shape(u_s: np.ndarray, duration_s: float) -> np.ndarray:
    """Unit-peak 1-cosine gust at times ``u_s`` after its start (0 outside [0, T])."""
    u = np.asarray(u_s, dtype=float)
    on = (u >= 0.0) & (u <= duration_s)
    return np.where(on, 0.5 * (1.0 - np.cos(2.0 * math.pi * u / duration_s)), 0.0)


def transient_source(events: tuple[tuple, ...], t_s: np.ndarray) -> np.ndarray:
    """(N, 3) sum of the events at times ``t_s`` (N,), arcsec per gondola axis; ``events``:
    ``(kind, start_s, amplitude (3,), frequency_hz, decay_s, duration_s)`` each."""
    out = np.zeros((np.asarray(t_s).shape[0], 3))
    for kind, start, amp, freq, decay, duration in events:
        u = np.asarray(t_s, dtype=float) - start
        shape = kick_shape(u, freq, decay) if kind == "pendulation_kick" else \
            gust_shape(u, duration)
        out += shape[:, None] * np.asarray(amp, dtype=float)[None, :]
    return out


def kick_energy(amplitude: float, frequency_hz: float, decay_s: float) -> float:
    """``int_0^inf x(u)^2 du`` of a kick of amplitude A, arcsec^2 s (closed form)."""
    a, w = 2.0 / decay_s, 2.0 * math.pi * frequency_hz
    return 0.5 * amplitude ** 2 * (1.0 / a - a / (a * a + 4.0 * w * w))


def kick_peak(amplitude: float, frequency_hz: float, decay_s: float) -> tuple[float, float]:
    """(time after the start, s; value, arcsec) of a kick's largest excursion."""
    w = 2.0 * math.pi * frequency_hz
    u = math.atan(w * decay_s) / w
    return u, amplitude * math.sin(w * u) * math.exp(-u / decay_s)


def gust_energy(amplitude: float, duration_s: float) -> float:
    """``int x^2 dt`` of a 1-cosine gust, arcsec^2 s: ``3 A^2 T / 8``."""
    return 3.0 * amplitude ** 2 * duration_s / 8.0


__all__ = ["gust_energy", "gust_shape", "kick_energy", "kick_peak", "kick_shape",
           "transient_source"]
