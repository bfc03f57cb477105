"""Stationary filtered-noise processes: unit white noise through a discrete IIR filter.

Each component of the jitter is ``y = H(z) w`` with ``w`` i.i.d. N(0, 1). The filter is run
in transposed direct form II (``scipy.signal.lfilter``'s recursion, written out in a numba loop
that draws ``w`` from the generator as it goes, :mod:`fgs_verify.normals`: the same numbers
and the same bits as ``lfilter``, without the (n_channels, n_samples) noise array) starting
from a state drawn from its *stationary* covariance, so the series has no start-up transient
and its variance is exactly the stationary one from sample 0. The state space of lfilter's
DF-II-T form, for ``a = [1, a1..an]`` and ``b = [b0..bn]``::

    z[k+1] = A z[k] + B w[k],   y[k] = C z[k] + D w[k]
    A[i, 0] = -a[i+1], A[i, i+1] = 1;  B[i] = b[i+1] - a[i+1] b0;  C = e_0;  D = b0

and the stationary state covariance solves P = A P A^T + B B^T.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ..normals import NormalDraws, load, store, take


@dataclass(frozen=True)
class StationaryFilter:
    """A discrete filter normalised to unit stationary output variance for unit white input.

    ``b, a``: lfilter coefficients (a[0] = 1); ``A, B, C, D``: the DF-II-T state space;
    ``P``: stationary state covariance; ``sqrt_P``: a factor with sqrt_P @ sqrt_P.T = P.
    """

    b: np.ndarray
    a: np.ndarray
    A: np.ndarray
    B: np.ndarray
    D: float
    P: np.ndarray
    sqrt_P: np.ndarray

    @property
    def order(self) -> int:
        return len(self.a) - 1

    def autocovariance(self, lag: int) -> float:
        """r(k) = E[y[n] y[n+k]] of the stationary output (unit variance at k = 0)."""
        k = abs(int(lag))
        if k == 0:
            return float(self.P[0, 0] + self.D ** 2)
        g = self.A @ self.P[:, 0] + self.B * self.D
        return float((np.linalg.matrix_power(self.A, k - 1) @ g)[0])

    def expected_window_variance(self, n_samples: int) -> float:
        """E[ (1/N) sum (y - mean(y))^2 ] over N consecutive samples (stationary process).

        = r(0) - Var(mean), Var(mean) = (N r0 + 2 sum_{k=1}^{N-1} (N-k) r(k)) / N^2, with the
        sum in closed form: sum_{j=0}^{M-1} (M-j) A^j = (I-A)^-1 [M I - A (I-A)^-1 (I - A^M)].
        """
        n = int(n_samples)
        r0 = self.autocovariance(0)
        if n <= 1:
            return 0.0
        m = n - 1
        eye = np.eye(self.order)
        inv = np.linalg.inv(eye - self.A)
        a_m = np.linalg.matrix_power(self.A, m)
        geo = inv @ (m * eye - self.A @ inv @ (eye - a_m))
        g = self.A @ self.P[:, 0] + self.B * self.D
        s = float((geo @ g)[0])
        var_mean = (n * r0 + 2.0 * s) / n ** 2
        return r0 - var_mean


def _state_space(b: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    n = len(a) - 1
    A = np.zeros((n, n))
    A[:, 0] = -a[1:]
    A[np.arange(n - 1), np.arange(1, n)] = 1.0
    B = b[1:] - a[1:] * b[0]
    return A, B, float(b[0])


def make_stationary(b, a) -> StationaryFilter:
    """Normalise ``(b, a)`` to unit output variance and precompute its stationary state law."""
    b = np.atleast_1d(np.asarray(b, dtype=float))
    a = np.atleast_1d(np.asarray(a, dtype=float))
    b, a = b / a[0], a / a[0]
    n = max(len(a), len(b))
    b = np.pad(b, (0, n - len(b)))
    a = np.pad(a, (0, n - len(a)))
    if np.any(np.abs(np.roots(a)) >= 1.0):
        raise ValueError("filter is not stable (a pole on or outside the unit circle)")
    import scipy.linalg  # design time only (a Monte Carlo worker gets the filters made)

    A, B, D = _state_space(b, a)
    P = scipy.linalg.solve_discrete_lyapunov(A, np.outer(B, B))
    var = float(P[0, 0] + D ** 2)
    scale = 1.0 / math.sqrt(var)
    b, B, D, P = b * scale, B * scale, D * scale, P * scale ** 2
    P = 0.5 * (P + P.T)
    w, v = np.linalg.eigh(P)
    sqrt_p = v * np.sqrt(np.clip(w, 0.0, None))
    for arr in (b, a, A, B, P, sqrt_p):
        arr.setflags(write=False)  # shared through the generator's cache
    return StationaryFilter(b=b, a=a, A=A, B=B, D=D, P=P, sqrt_P=sqrt_p)


def _iir(tag: str, inputs: tuple[float, ...], design) -> tuple[np.ndarray, np.ndarray]:
    """scipy's ``(b, a)`` of a filter design, through the on-disk design cache: a worker
    or a warm CLI run then does not import ``scipy.signal`` (~1.4 s) for two numbers."""
    from importlib.metadata import version

    from ..control.cache import cached_design

    def ba():
        b, a = design()
        return {"b": b, "a": a}

    # scipy's version in the key: another scipy may round its designs differently
    got = cached_design(f"{tag}-scipy-{version('scipy')}", inputs, ba)
    return got["b"], got["a"]


def resonator(frequency_hz: float, quality_factor: float, rate_hz: float) -> StationaryFilter:
    """2nd-order band-pass resonator (``scipy.signal.iirpeak``: -3 dB width f/Q)."""
    if not 0.0 < frequency_hz < 0.5 * rate_hz:
        raise ValueError(f"line at {frequency_hz} Hz is not below the Nyquist frequency "
                         f"{0.5 * rate_hz} Hz of rate {rate_hz} Hz")

    def design():
        import scipy.signal

        return scipy.signal.iirpeak(frequency_hz, quality_factor, fs=rate_hz)

    return make_stationary(*_iir("iirpeak-v1", (frequency_hz, quality_factor, rate_hz),
                                 design))


def first_order_lowpass(corner_hz: float, rate_hz: float) -> StationaryFilter:
    """AR(1) y[k] = p y[k-1] + w[k], p = exp(-2 pi f_c / f_s): PSD ~ 1/f^2 above f_c."""
    p = math.exp(-2.0 * math.pi * corner_hz / rate_hz)
    return make_stationary([1.0], [1.0, -p])


def butterworth_lowpass(bandwidth_hz: float, rate_hz: float) -> StationaryFilter:
    """2nd-order Butterworth low-pass of white noise (band-limited floor)."""
    if not 0.0 < bandwidth_hz < 0.5 * rate_hz:
        raise ValueError(f"broadband bandwidth {bandwidth_hz} Hz must be below the Nyquist "
                         f"frequency {0.5 * rate_hz} Hz of rate {rate_hz} Hz")

    def design():
        import scipy.signal

        return scipy.signal.butter(2, bandwidth_hz, fs=rate_hz)

    return make_stationary(*_iir("butter2-v1", (bandwidth_hz, rate_hz), design))


def initial_states(filt: StationaryFilter, n_channels: int,
                   rng: np.random.Generator) -> np.ndarray:
    """(n_channels, order) filter states drawn from the stationary law (first use of ``rng``)."""
    return rng.standard_normal((n_channels, filt.order)) @ filt.sqrt_P.T


def draw_stationary(filt: StationaryFilter, n_samples: int, n_channels: int,
                    rng: np.random.Generator) -> np.ndarray:
    """(n_channels, n_samples) independent unit-variance stationary realisations.

    Draws, in this order, the initial states (n_channels, order) then the white noise
    (n_channels, n_samples) from ``rng``.
    """
    z0 = initial_states(filt, n_channels, rng)
    out = np.empty((n_channels, n_samples))
    filter_noise(rng, filt.b, filt.a, z0, out)
    return out


def filter_noise(rng: np.random.Generator, b: np.ndarray, a: np.ndarray, z0: np.ndarray,
                 out: np.ndarray) -> None:
    """``out[c] = lfilter(b, a, w_c, zi=z0[c])`` (C, n) with the white noise ``w`` drawn now
    from ``rng``, row by row (the numbers of ``rng.standard_normal((C, n))``); see
    :func:`filter_drawn_noise`."""
    draws = NormalDraws(rng, out.size)
    filter_drawn_noise(draws.state, draws.buf, b, a, z0, out)
    draws.finish()


def add_filtered_noise(rng: np.random.Generator, b: np.ndarray, a: np.ndarray, z0: np.ndarray,
                       weights: np.ndarray, acc: np.ndarray) -> None:
    """``acc[:, c] += weights[c] * y_c`` (acc (n, C)) for the realisations ``y`` (C, n) that
    :func:`filter_noise` would return from ``rng`` (same draws, same bits); see
    :func:`add_filtered_drawn_noise`."""
    draws = NormalDraws(rng, acc.size)
    add_filtered_drawn_noise(draws.state, draws.buf, b, a, z0, weights, acc)
    draws.finish()


@njit(cache=True)
def filter_drawn_noise(state, buf, b, a, z0, out):  # pragma: no cover - compiled
    """``out[c] = lfilter(b, a, w_c, zi=z0[c])`` with ``w`` (C, n) the next C n normals of
    the draws ``(state, buf)`` (:class:`~fgs_verify.normals.NormalDraws`), row by row;
    ``a[0] == 1``, ``len(b) == len(a) >= 2``. The recursion and its operation order are
    lfilter's (DF-II-T)."""
    st, inc, p = load(state)
    order = a.shape[0] - 1
    z = np.empty(order)
    for c in range(z0.shape[0]):
        for i in range(order):
            z[i] = z0[c, i]
        for k in range(out.shape[1]):
            x, p, st = take(buf, p, st, inc)
            y = z[0] + b[0] * x
            for i in range(order - 1):
                z[i] = z[i + 1] + x * b[i + 1] - y * a[i + 1]
            z[order - 1] = x * b[order] - y * a[order]
            out[c, k] = y
    store(state, st, p)


@njit(cache=True)
def add_filtered_drawn_noise(state, buf, b, a, z0, weights, acc):  # pragma: no cover
    """``acc[:, c] += weights[c] * y_c`` for the realisations ``y`` (C, n) that
    :func:`filter_drawn_noise` would write (same draws, same bits), without storing them;
    ``acc`` (n, C); orders 1 and 2 (every component the generator makes), the state in
    scalars."""
    st, inc, p = load(state)
    order = a.shape[0] - 1
    b0, b1 = b[0], b[1]
    a1 = a[1]
    b2 = b[2] if order == 2 else 0.0
    a2 = a[2] if order == 2 else 0.0
    for c in range(z0.shape[0]):
        wc = weights[c]
        s0 = z0[c, 0]
        s1 = z0[c, 1] if order == 2 else 0.0
        if order == 2:
            for k in range(acc.shape[0]):
                x, p, st = take(buf, p, st, inc)
                y = s0 + b0 * x
                s0 = s1 + x * b1 - y * a1
                s1 = x * b2 - y * a2
                acc[k, c] = acc[k, c] + y * wc
        else:
            for k in range(acc.shape[0]):
                x, p, st = take(buf, p, st, inc)
                y = s0 + b0 * x
                s0 = x * b1 - y * a1
                acc[k, c] = acc[k, c] + y * wc
    store(state, st, p)
