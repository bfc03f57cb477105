"""Frequency-domain cross-check of the windowed statistics (the "analysis" beside the
Monte Carlo "simulation", as ESA's PEET evaluates pointing budgets with metric filters).

For a stationary error with one-sided PSD ``S(f)`` (unit²/Hz) and a window of ``Δt``:

* expected windowed variance (RPE):  ``E[σ²(Δt)] = ∫ S(f) [1 - sinc²(π f Δt)] df``
* variance of the window mean (MPE): ``Var[μ(Δt)] = ∫ S(f) sinc²(π f Δt) df``

with ``sinc x = sin x / x``; in numpy's convention ``np.sinc(u) = sin(πu)/(πu)``, so the
weights are ``np.sinc(f Δt)**2``. (ESSB-HB-E-003 writes the same with a two-sided PSD over
angular frequency: ``(1/2π)∫ S(ω)[1 - sinc²(ωΔt/2)] dω``.) These are the continuous-time
filters; the mean over a window of ``L`` samples at ``f_s`` has the Dirichlet kernel, which
matches ``sinc²`` with a span of ``L / f_s`` (not ``(L - 1) / f_s``) up to near the Nyquist
frequency: against the exact discrete values of an AR(1) process the integrals agree to
1e-4 that way. :func:`cross_check` takes ``rate_hz`` to use that span.

The PSD comes from simulated runs (:func:`welch_psd`, Welch per run, then averaged over
runs); :func:`cross_check` compares the prediction with the Monte Carlo ``sqrt(mean σ²)``.

What the estimate can resolve: a Welch segment of ``T_seg`` seconds resolves ``1/T_seg``.
The RPE weight rises from 0 to ~1 over ``f ≈ 0 .. 1/Δt``. A segment as long as the run (the
310 s exposure of GB-FGS-010 is the whole run) would make the prediction the run's variance
about its mean re-expressed in the frequency domain (Parseval, up to the Hann taper): that
run's own Monte Carlo statistic, so it could not disagree with it. The verification's
cross-check therefore uses :func:`segment_samples`: segments of at most a quarter of the
run (at least 7 half-overlapping ones per run), from runs that are not the Monte Carlo's
(fresh seeds: ``fgs_verify.verify.statistical.PSD_RUNS``). The prediction is then the
variance the spectrum above ``~1/T_seg`` gives a ``Δt`` window: it agrees with the Monte
Carlo only when the error is stationary and has no significant power between ``1/Δt`` and
``1/T_seg`` (a drift, a trend, a transient, or another spectrum in the Monte Carlo runs
makes them disagree), which is the claim the cross-check tests.
"""

from __future__ import annotations

import numpy as np

from .windows import PointingError, window_length

#: Welch segments span at least this many window lengths when the run allows.
SEGMENT_WINDOWS = 8
#: The cross-check's segments are at most 1/this of the run (so never the whole run).
MIN_SEGMENTS_PER_RUN = 4


def default_nperseg(n_samples: int, rate_hz: float, window_s: float | None) -> int:
    """Welch segment length: ``SEGMENT_WINDOWS`` window lengths (at least 256 samples),
    capped at the run length; the whole run when no window is given."""
    if window_s is None:
        return int(n_samples)
    want = max(256, SEGMENT_WINDOWS * window_length(rate_hz, window_s))
    return int(min(n_samples, want))


def segment_samples(n_samples: int, rate_hz: float, window_s: float | None) -> int:
    """The cross-check's Welch segment: :func:`default_nperseg`, but at most
    ``n_samples // MIN_SEGMENTS_PER_RUN`` (at least 8 samples), i.e. always shorter than
    the run."""
    return max(8, min(default_nperseg(n_samples, rate_hz, window_s),
                      int(n_samples) // MIN_SEGMENTS_PER_RUN))


def welch_psd(series: list[np.ndarray], rate_hz: float, nperseg: int | None = None, *,
              window_s: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """One-sided PSD averaged over runs: each run's Welch estimate (Hann, 50 % overlap,
    mean removed per segment), then the mean over runs.

    ``series``: list of (n_r, 2) arrays sampled at ``rate_hz``; ``nperseg`` None: see
    :func:`default_nperseg` (with ``window_s``; runs shorter than it use their length).
    Returns ``f`` (F,) Hz and ``S`` (F, 2) unit²/Hz.
    """
    if not series:
        raise PointingError("no runs to estimate a PSD from")
    arrs = [np.asarray(s, dtype=float) for s in series]
    for a in arrs:
        if a.ndim != 2 or a.shape[1] != 2 or a.shape[0] < 8:
            raise PointingError(f"each run must be an (n, 2) series with n >= 8, got "
                                f"{a.shape}")
    n_min = min(a.shape[0] for a in arrs)
    seg = default_nperseg(n_min, rate_hz, window_s) if nperseg is None else int(nperseg)
    seg = min(seg, n_min)
    f = None
    total = None
    from scipy.fft import next_fast_len

    nfft = next_fast_len(seg, real=True)   # a run's length is rarely FFT-friendly (2x)
    for a in arrs:
        fr, s = segments_psd(a, rate_hz, seg, nfft)
        f = fr
        total = s if total is None else total + s
    return f, total / len(arrs)


def segments_psd(a: np.ndarray, rate_hz: float, nperseg: int, nfft: int | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """What ``scipy.signal.welch(a, fs, nperseg=nperseg, nfft=nfft, axis=0)`` gives
    (periodic Hann window, 50 % overlap, mean removed per segment, one-sided density, mean
    over the segments), with numpy's FFT: importing scipy.signal costs about a second in
    each worker process, this costs milliseconds. ``a`` (n, C), n >= nperseg."""
    n, seg = a.shape[0], int(nperseg)
    nfft = seg if nfft is None else int(nfft)
    if not 0 < seg <= n or nfft < seg:
        raise PointingError(f"Welch segment of {seg} samples for a run of {n} (nfft {nfft})")
    w = 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(seg) / seg)  # periodic ("DFT-even") Hann
    step = seg - seg // 2
    starts = range(0, n - seg + 1, step)
    total = None
    for k in starts:
        x = a[k:k + seg]
        x = (x - x.mean(axis=0)) * w[:, None]
        spec = np.fft.rfft(x, n=nfft, axis=0)
        p = spec.real ** 2 + spec.imag ** 2
        total = p if total is None else total + p
    p = total / (len(starts) * rate_hz * float(np.sum(w * w)))
    p[1:(nfft + 1) // 2] *= 2.0          # one-sided: double all but DC (and Nyquist)
    return np.fft.rfftfreq(nfft, 1.0 / rate_hz), p


def one_segment_psd(a: np.ndarray, rate_hz: float, nfft: int) -> tuple[np.ndarray, np.ndarray]:
    """:func:`segments_psd` with one segment spanning ``a``."""
    return segments_psd(a, rate_hz, a.shape[0], nfft)


def _integrate(f: np.ndarray, y: np.ndarray, *, periodogram: bool) -> np.ndarray:
    """∫ y df over the grid ``f``.

    ``periodogram`` True: ``y`` holds Welch / periodogram bins (uniform grid from 0, DC not
    doubled), whose plain sum times ``df`` is Parseval's sum — the rectangle rule is exact
    there. False: ``y`` samples a continuous density (an analytic PSD), integrated by the
    trapezoid rule; the rectangle rule would add ``y(0)·df/2``, which for the window-mean
    weight (``sinc² = 1`` at DC) is a bias of the order of the result on a coarse grid.
    """
    f = np.asarray(f, dtype=float)
    if f.ndim != 1 or f.shape[0] < 2:
        raise PointingError("the PSD needs at least two frequencies")
    if periodogram:
        df = np.diff(f)
        if not (f[0] == 0.0 and np.allclose(df, df[0], rtol=1e-9, atol=0.0)):
            raise PointingError("a periodogram PSD must be on a uniform grid from 0 Hz")
        return np.sum(y, axis=0) * df[0]
    return np.trapezoid(y, f, axis=0)


def _weights(f: np.ndarray, window_s: float) -> np.ndarray:
    if not (np.isfinite(window_s) and window_s > 0):
        raise PointingError(f"window_s must be positive, got {window_s!r}")
    return np.sinc(np.asarray(f, dtype=float) * window_s) ** 2


def _shape(S: np.ndarray, f: np.ndarray) -> np.ndarray:
    S = np.asarray(S, dtype=float)
    if S.shape[0] != np.asarray(f).shape[0]:
        raise PointingError(f"PSD has {S.shape[0]} rows for {np.asarray(f).shape[0]} "
                            "frequencies")
    return S


def expected_windowed_variance(f: np.ndarray, S: np.ndarray, window_s: float, *,
                               periodogram: bool = False):
    """``∫ S(f) [1 - sinc²(π f Δt)] df``: expected variance about the window mean, per
    column of ``S`` (F,) or (F, 2) (one-sided PSD); float or (2,). ``periodogram``: ``S``
    is a Welch estimate (True) or a sampled density (False; see :func:`_integrate`)."""
    S = _shape(S, f)
    w = 1.0 - _weights(f, window_s)
    out = _integrate(f, S * (w if S.ndim == 1 else w[:, None]), periodogram=periodogram)
    return float(out) if np.ndim(out) == 0 else out


def expected_window_mean_variance(f: np.ndarray, S: np.ndarray, window_s: float, *,
                                  periodogram: bool = False):
    """``∫ S(f) sinc²(π f Δt) df``: variance of the window mean (about the process mean);
    ``periodogram`` as in :func:`expected_windowed_variance`."""
    S = _shape(S, f)
    w = _weights(f, window_s)
    out = _integrate(f, S * (w if S.ndim == 1 else w[:, None]), periodogram=periodogram)
    return float(out) if np.ndim(out) == 0 else out


def _stack_std(per_window_std) -> np.ndarray:
    if isinstance(per_window_std, (list, tuple)):
        parts = [np.asarray(p, dtype=float).reshape(-1, 2) for p in per_window_std]
        arr = np.concatenate(parts) if parts else np.zeros((0, 2))
    else:
        arr = np.asarray(per_window_std, dtype=float).reshape(-1, 2)
    if arr.shape[0] == 0:
        raise PointingError("no windows for the cross-check")
    return arr


def cross_check(per_window_std, f: np.ndarray, S: np.ndarray, window_s: float,
                tolerance: float = 0.25, *, rate_hz: float | None = None,
                periodogram: bool = True) -> dict:
    """The PSD prediction of the windowed RMS beside the Monte Carlo one.

    ``per_window_std``: the per-axis windowed std, an (n, 2) array over all runs and
    windows, or a list of per-run (J_r, 2) arrays; ``f``, ``S`` (F, 2) the PSD. Per axis
    ``x``, ``y`` and ``radial`` (variances summed): ``predicted`` = sqrt(E[σ²]) from the
    PSD, ``monte_carlo`` = sqrt(mean σ²), ``ratio`` = monte_carlo / predicted. ``warning``
    is True when any ratio differs from 1 by more than ``tolerance``. Values in the unit of
    the series; the window-mean RMS prediction (MPE's scale) is given too.

    ``rate_hz``: the sample rate of the Monte Carlo windows; a closed window of
    ``L = round(Δt f_s) + 1`` samples then enters the integrals as ``L / f_s`` (the span
    its discrete mean filter has; matters for windows of few samples only). ``periodogram``:
    ``S`` is a Welch estimate (the default, as :func:`welch_psd` gives) or an analytic density.
    """
    std = _stack_std(per_window_std)
    stated_s = float(window_s)
    if rate_hz is not None:
        window_s = window_length(rate_hz, window_s) / float(rate_hz)
    S = _shape(S, f)
    if S.ndim != 2 or S.shape[1] != 2:
        raise PointingError(f"the PSD must be (F, 2), got {S.shape}")
    pred_var = np.asarray(expected_windowed_variance(f, S, window_s, periodogram=periodogram),
                          dtype=float)
    mc_var = np.mean(std ** 2, axis=0)
    mean_var = np.asarray(expected_window_mean_variance(f, S, window_s,
                                                        periodogram=periodogram), dtype=float)
    return compare_variances(pred_var, mc_var, mean_var, stated_s, float(window_s),
                             int(std.shape[0]), tolerance)


def compare_variances(pred_var, mc_var, mean_var, window_s: float, effective_window_s: float,
                      n_windows: int, tolerance: float = 0.25) -> dict:
    """The cross-check record from per-axis (x, y) variances: ``pred_var`` the PSD's
    E[σ²], ``mc_var`` the Monte Carlo mean σ², ``mean_var`` the PSD's window-mean
    variance (see :func:`cross_check`, which computes them from a PSD)."""
    pred_var, mc_var, mean_var = (np.asarray(v, dtype=float) for v in (pred_var, mc_var,
                                                                        mean_var))
    axes = {}
    for name, p, m, mv in (("x", pred_var[0], mc_var[0], mean_var[0]),
                           ("y", pred_var[1], mc_var[1], mean_var[1]),
                           ("radial", pred_var.sum(), mc_var.sum(), mean_var.sum())):
        pred, mc = float(np.sqrt(p)), float(np.sqrt(m))
        ratio = mc / pred if pred > 0 else float("inf") if mc > 0 else 1.0
        axes[name] = {"predicted": pred, "monte_carlo": mc, "ratio": ratio,
                      "window_mean_rms_predicted": float(np.sqrt(mv))}
    bad = [a for a, v in axes.items() if not abs(v["ratio"] - 1.0) <= tolerance]
    message = (f"PSD prediction and Monte Carlo windowed RMS disagree by more than "
               f"{100 * tolerance:g} % on {', '.join(bad)}" if bad else
               f"PSD prediction and Monte Carlo windowed RMS agree within "
               f"{100 * tolerance:g} %")
    return {"window_s": float(window_s), "effective_window_s": float(effective_window_s),
            "tolerance": float(tolerance), "axes": axes,
            "n_windows": int(n_windows), "warning": bool(bad), "message": message}
