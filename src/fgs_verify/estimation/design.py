"""Kalman-filter design for the fusion of a rate gyro with delayed FSC centroids.

Per focal-plane axis the filter estimates ``x = [d, b]``: ``d`` the star's position on the
focal plane *with the FGS off* (sky arcsec; the FSM's own image shift is known and removed
from every FSC frame) and ``b`` the gyro bias on that axis (arcsec/s). Model
(domain-notes §2.3-§2.4, the paper's description of Romualdez 2018 ch. 5.5)::

    gyro sample j (interval dt_j):  g_j = (d(t_j) - d(t_{j-1}))/dt_j + b_j + n_j,
                                    var(n_j) = N² / dt_j,  b random walk, var = N_b² dt_j
    propagate:   d <- d + (g_j - b) dt_j ;  F = [[1, -dt_j], [0, 1]] ;  Q = diag(N² dt_j, N_b² dt_j)
    FSC frame:   z = mean over the exposure of (d + y) + v,  var(v) = sigma_c²  (y: FSM shift)

A frame is delivered after its exposure (latency). The gyro increments between each
exposure tick and delivery turn it into a *pseudo-measurement* of the current state:
``z~ = (z - mean y) + sum_j a_j g_j dt_j = d + tau b + w + v`` with ``a_j`` the fraction of the
exposure before gyro sample j and ``tau = sum_j a_j dt_j`` (so ``H = [1, tau]``). The
"confidence in the gyro" is the variance of the accumulated gyro noise ``w``. Two readings
(named ``gyro_weighting`` in the YAML):

* ``exact``: ``R~ = sigma_c² + var(w)`` *and* the cross-covariance ``M = cov(x_prior, w)``,
  which the propagation itself builds up (the same gyro noise entered the prior); the update
  is the correlated-noise Kalman update, ``K = (P Hᵀ + M) S⁻¹``. Frames pending together
  (the next exposure starts before a delivery, as on both shipped models) share gyro
  samples: each pending frame's ``w`` is kept jointly Gaussian with the state -- its mean
  given the frames delivered since it started, its variance, ``M`` and its covariance with
  the other pending frames' ``w`` are all updated at every delivery. The filter so equals an
  augmented-state filter with one exposure accumulator per pending frame (the tests' filterpy
  oracle, with 1, 2 and 3 frames pending). Consistent: NEES inside the chi² bounds.
* ``inflate``: the paper's literal weighting, ``z~ = z - mean y + sum a_j (g_j - b^) dt_j``,
  ``H = [1, 0]``, ``R~ = sigma_c² + N² (t_a - t_m)`` and no cross term. It ignores that the
  prior already holds the same gyro noise, so it is *overconfident* (centroid NEES ~1.5
  instead of 1 on the SuperBIT model; see tests/test_estimation_kalman.py).

``delay_handling: ignore`` uses the frame as if it were current (naive baseline).

The filter runs *inside* the numba kernel (:mod:`fgs_verify.sim.kernel`): a per-step Python
filter (filterpy: ~5 µs per predict) would cost seconds per run; filterpy is the test oracle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..spec.control import EstimatorSpec

GYRO_WEIGHTING = {"exact": 0, "inflate": 1}
DELAY_HANDLING = {"pseudo_measurement": 0, "ignore": 1}


@dataclass(frozen=True)
class EstimatorDesign:
    """Numbers the kernel's filter uses, per axis (x, y).

    ``q_d_arcsec2_per_s`` (2,): N², the angle-random-walk PSD the filter assumes;
    ``q_b_arcsec2_per_s3`` (2,): N_b², bias random-walk PSD; ``r_arcsec2`` (2,): sigma_c²,
    the FSC frame noise variance (centroid noise and quantisation, averaged over cameras);
    ``p0`` (2, 2): initial variances [var d, var b] per axis (rows x, y); the initial state is 0.
    """

    q_d_arcsec2_per_s: np.ndarray
    q_b_arcsec2_per_s3: np.ndarray
    r_arcsec2: np.ndarray
    p0: np.ndarray
    gyro_weighting: str
    delay_handling: str

    def kernel_params(self) -> np.ndarray:
        """Packed float64 array (10,): q_d(2), q_b(2), r(2), p0_d(2), p0_b(2)."""
        return np.concatenate([self.q_d_arcsec2_per_s, self.q_b_arcsec2_per_s3,
                               self.r_arcsec2, self.p0[:, 0], self.p0[:, 1]]).astype(np.float64)

    @property
    def flags(self) -> tuple[int, int]:
        """(gyro_weighting code, delay_handling code) for the kernel."""
        return GYRO_WEIGHTING[self.gyro_weighting], DELAY_HANDLING[self.delay_handling]


def design_estimator(spec: EstimatorSpec, *, arw_arcsec_per_sqrt_s: float,
                     bias_walk_arcsec_per_s_per_sqrt_s: float,
                     centroid_sigmas_arcsec: tuple[float, ...],
                     quantum_arcsec: float) -> EstimatorDesign:
    """Filter design from the sensor figures, scaled by the spec's tuning factors.

    A frame is the mean of the cameras' quantised centroids: variance
    ``(sum_i sigma_i² + n q²/12) / n²`` for ``n`` cameras with independent noise and
    quantisation error (uniform, q²/12).
    """
    q_d = (spec.arw_scale * arw_arcsec_per_sqrt_s) ** 2
    q_b = (spec.bias_walk_scale * bias_walk_arcsec_per_s_per_sqrt_s) ** 2
    n = max(len(centroid_sigmas_arcsec), 1)
    r = (sum((spec.centroid_noise_scale * s) ** 2 for s in centroid_sigmas_arcsec)
         + n * quantum_arcsec ** 2 / 12.0) / n ** 2
    p0 = np.array([[spec.initial_centroid_sigma_arcsec ** 2,
                    spec.initial_bias_sigma_arcsec_per_s ** 2]] * 2)
    return EstimatorDesign(np.array([q_d, q_d]), np.array([q_b, q_b]), np.array([r, r]), p0,
                           spec.gyro_weighting, spec.delay_handling)


def bias_walk_equivalent(bias_instability_arcsec_per_s: float, correlation_time_s: float,
                         rate_random_walk_arcsec_per_s_per_sqrt_s: float) -> float:
    """Random-walk density N_b ("/s/sqrt(s)) the filter uses for a Gauss-Markov bias
    (std sigma_b, time constant tau_b: short-term PSD 2 sigma_b²/tau_b) plus a rate random
    walk K: ``sqrt(K² + 2 sigma_b²/tau_b)``."""
    return float(np.sqrt(rate_random_walk_arcsec_per_s_per_sqrt_s ** 2
                         + 2.0 * bias_instability_arcsec_per_s ** 2 / correlation_time_s))
