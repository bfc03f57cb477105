"""Overlapping Allan deviation of a rate signal (IEEE Std 952 definition)."""

from __future__ import annotations

import numpy as np


def allan_deviation(rate: np.ndarray, rate_hz: float, m_list) -> tuple[np.ndarray, np.ndarray]:
    """Overlapping ADEV of ``rate`` (K,) sampled at ``rate_hz`` for cluster sizes ``m_list``.

    With theta = cumulative sum of rate / rate_hz and tau = m / rate_hz::

        AVAR(tau) = sum_k (theta[k+2m] - 2 theta[k+m] + theta[k])^2 / (2 tau^2 (K' - 2m))

    Returns ``(tau_s, adev)`` in the unit of ``rate``. White rate noise of density N gives
    ADEV = N / sqrt(tau) (slope -1/2).
    """
    y = np.asarray(rate, dtype=float)
    theta = np.concatenate([[0.0], np.cumsum(y)]) / rate_hz
    taus, adev = [], []
    for m in m_list:
        m = int(m)
        n = theta.shape[0] - 2 * m
        if m < 1 or n < 1:
            continue
        tau = m / rate_hz
        d = theta[2 * m:] - 2.0 * theta[m:-m] + theta[:n]
        taus.append(tau)
        adev.append(np.sqrt(np.sum(d * d) / (2.0 * tau * tau * n)))
    return np.asarray(taus), np.asarray(adev)
