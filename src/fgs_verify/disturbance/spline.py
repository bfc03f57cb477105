"""Cubic spline (not-a-knot) through uniform samples, fitted and evaluated in compiled code.

The jitter components are drawn at a slow base rate and carried to the simulation rate by a
cubic spline. The fit is ``scipy.interpolate.CubicSpline(x, y, axis=0)`` (not-a-knot ends)
written out as one numba loop: the same tridiagonal system, solved in the operation order of
LAPACK's ``dgtsv`` (which scipy calls), then the same Hermite coefficients, so the result is
bit-identical to scipy's (``tests/test_disturbance_spline.py`` checks it) at a tenth of the
cost and without importing scipy in a Monte Carlo worker.

Evaluation maps the channels linearly *per interval* (``y @ M.T`` on the coefficients, as
:meth:`Spline.mapped` does) and runs Horner's rule straight into the output, so a projected
series costs one pass over the output and no coefficient copies.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit


@njit(cache=True)
def fit_not_a_knot(x, y):  # pragma: no cover - compiled
    """Per-interval power coefficients of the not-a-knot cubic spline through ``(x, y)``.

    ``x`` (n,) strictly increasing, n >= 4; ``y`` (n, c). Returns ``(coef (n-1, 4, c)`` with
    rows (u^3, u^2, u, 1) for ``u = t - x[i]``, ``slope_end (c,)`` the derivative at
    ``x[-1]``), both equal to ``CubicSpline(x, y, axis=0)``'s ``c.transpose(1, 0, 2)`` and
    ``cs(x[-1], 1)``.
    """
    n, nc = y.shape
    dx = np.empty(n - 1)
    for i in range(n - 1):
        dx[i] = x[i + 1] - x[i]
    slope = np.empty((n - 1, nc))
    for i in range(n - 1):
        for c in range(nc):
            slope[i, c] = (y[i + 1, c] - y[i, c]) / dx[i]
    # the tridiagonal system of scipy's CubicSpline: sub- (dl), main (d), super-diagonal (du)
    d = np.empty(n)
    du = np.empty(n - 1)
    dl = np.empty(n - 1)
    b = np.empty((n, nc))
    for i in range(1, n - 1):
        d[i] = 2 * (dx[i - 1] + dx[i])
        du[i] = dx[i - 1]
        for c in range(nc):
            b[i, c] = 3 * (dx[i] * slope[i - 1, c] + dx[i - 1] * slope[i, c])
    for i in range(n - 2):
        dl[i] = dx[i + 1]
    # not-a-knot at both ends
    d[0] = dx[1]
    du[0] = x[2] - x[0]
    w = x[2] - x[0]
    for c in range(nc):
        b[0, c] = ((dx[0] + 2 * w) * dx[1] * slope[0, c] + dx[0] * dx[0] * slope[1, c]) / w
    d[n - 1] = dx[n - 3]
    dl[n - 2] = x[n - 1] - x[n - 3]
    w = x[n - 1] - x[n - 3]
    for c in range(nc):
        b[n - 1, c] = ((dx[n - 2] * dx[n - 2] * slope[n - 3, c]
                        + (2 * w + dx[n - 2]) * dx[n - 3] * slope[n - 2, c]) / w)
    # LAPACK dgtsv: elimination with partial pivoting (dl becomes the 2nd super-diagonal)
    for i in range(n - 1):
        if abs(d[i]) >= abs(dl[i]):
            fact = dl[i] / d[i]
            d[i + 1] = d[i + 1] - fact * du[i]
            for c in range(nc):
                b[i + 1, c] = b[i + 1, c] - fact * b[i, c]
            dl[i] = 0.0
        else:
            fact = d[i] / dl[i]
            d[i] = dl[i]
            temp = d[i + 1]
            d[i + 1] = du[i] - fact * temp
            if i < n - 2:
                dl[i] = du[i + 1]
                du[i + 1] = -fact * dl[i]
            else:
                dl[i] = 0.0
            du[i] = temp
            for c in range(nc):
                temp = b[i, c]
                b[i, c] = b[i + 1, c]
                b[i + 1, c] = temp - fact * b[i + 1, c]
    s = b   # back substitution in place: the slopes at the knots
    for c in range(nc):
        s[n - 1, c] = s[n - 1, c] / d[n - 1]
        s[n - 2, c] = (s[n - 2, c] - du[n - 2] * s[n - 1, c]) / d[n - 2]
        for i in range(n - 3, -1, -1):
            s[i, c] = (s[i, c] - du[i] * s[i + 1, c] - dl[i] * s[i + 2, c]) / d[i]
    coef = np.empty((n - 1, 4, nc))
    for i in range(n - 1):
        for c in range(nc):
            t = (s[i, c] + s[i + 1, c] - 2 * slope[i, c]) / dx[i]
            coef[i, 0, c] = t / dx[i]
            coef[i, 1, c] = (slope[i, c] - s[i, c]) / dx[i] - t
            coef[i, 2, c] = s[i, c]
            coef[i, 3, c] = y[i, c]
    # the derivative at the last knot, as scipy's PPoly evaluates it (last interval)
    h = x[n - 1] - x[n - 2]
    slope_end = np.empty(nc)
    for c in range(nc):
        r = 0.0 + coef[n - 2, 2, c] * 1.0 * 1.0
        r = r + coef[n - 2, 1, c] * h * 2.0
        slope_end[c] = r + coef[n - 2, 0, c] * (h * h) * 3.0
    return coef, slope_end


@njit(cache=True)
def eval_mapped(coef, pre, mat, u, last, n, out, by_channel):  # pragma: no cover - compiled
    """Values of the spline mapped by ``pre`` (3, 3) (skipped when empty) then by ``mat``
    (r, 3), at the ``m = len(u)`` offsets ``u`` of every interval, into ``out``: (r, n) if
    ``by_channel`` else (n, r); sample k is the value at ``k / (m base_hz)``; ``last`` (r,)
    the mapped value at the final knot (used for a sample exactly there). A map is computed
    as :meth:`Spline.mapped` does, ``((0 + c0 m0) + c1 m1) + c2 m2``, so the values are
    those of the mapped splines bit for bit."""
    n_int = coef.shape[0]
    m = u.shape[0]
    nr = mat.shape[0]
    c1 = np.empty((4, 3))
    cm = np.empty((nr, 4))
    use_pre = pre.shape[0] > 0
    for i in range(n_int):
        k0 = i * m
        j_end = min(m, n - k0)
        if j_end <= 0:
            break
        for p in range(4):
            if use_pre:
                for r in range(3):
                    c1[p, r] = ((0.0 + coef[i, p, 0] * pre[r, 0]) + coef[i, p, 1] * pre[r, 1]
                                + coef[i, p, 2] * pre[r, 2])
            else:
                for r in range(3):
                    c1[p, r] = coef[i, p, r]
            for r in range(nr):
                cm[r, p] = ((0.0 + c1[p, 0] * mat[r, 0]) + c1[p, 1] * mat[r, 1]
                            + c1[p, 2] * mat[r, 2])
        if by_channel:
            for r in range(nr):
                a3, a2, a1, a0 = cm[r, 0], cm[r, 1], cm[r, 2], cm[r, 3]
                for j in range(j_end):
                    uu = u[j]
                    out[r, k0 + j] = ((a3 * uu + a2) * uu + a1) * uu + a0
        elif nr == 2:   # the focal plane (x, y): both channels per sample
            a3, a2, a1, a0 = cm[0, 0], cm[0, 1], cm[0, 2], cm[0, 3]
            b3, b2, b1, b0 = cm[1, 0], cm[1, 1], cm[1, 2], cm[1, 3]
            for j in range(j_end):
                uu = u[j]
                out[k0 + j, 0] = ((a3 * uu + a2) * uu + a1) * uu + a0
                out[k0 + j, 1] = ((b3 * uu + b2) * uu + b1) * uu + b0
        else:
            for j in range(j_end):
                uu = u[j]
                for r in range(nr):
                    out[k0 + j, r] = ((cm[r, 0] * uu + cm[r, 1]) * uu + cm[r, 2]) * uu + cm[r, 3]
    k = n_int * m
    if k < n:
        for r in range(nr):
            if by_channel:
                out[r, k] = last[r]
            else:
                out[k, r] = last[r]


@njit(cache=True)
def _eval_spline(coef, u, last, last_der, n, derivative):  # pragma: no cover - compiled
    """Horner evaluation of per-interval cubics; row k = i m + j uses interval i, offset u[j]."""
    n_int, _, nch = coef.shape
    m = u.shape[0]
    val = np.empty((n, nch))
    der = np.empty((n if derivative else 0, nch))
    for i in range(n_int):
        k0 = i * m
        j_end = min(m, n - k0)
        if j_end <= 0:
            break
        for c in range(nch):
            a3, a2, a1, a0 = coef[i, 0, c], coef[i, 1, c], coef[i, 2, c], coef[i, 3, c]
            for j in range(j_end):
                uu = u[j]
                val[k0 + j, c] = ((a3 * uu + a2) * uu + a1) * uu + a0
            if derivative:
                b2, b1 = 3.0 * a3, 2.0 * a2
                for j in range(j_end):
                    uu = u[j]
                    der[k0 + j, c] = (b2 * uu + b1) * uu + a1
    k = n_int * m
    if k < n:
        for c in range(nch):
            val[k, c] = last[c]
            if derivative:
                der[k, c] = last_der[c]
    return val, der


@dataclass(frozen=True)
class Spline:
    """Cubic spline through base-rate samples, evaluated on the m-times finer grid.

    ``coef`` (n_b - 1, 4, c): per-interval power coefficients (u^3, u^2, u, 1), u = t - knot;
    ``last`` / ``last_der`` (c,): value and slope at the final knot.
    """

    coef: np.ndarray
    last: np.ndarray
    last_der: np.ndarray
    base_hz: float
    m: int

    @classmethod
    def fit(cls, y_base: np.ndarray, base_hz: float, m: int) -> Spline:
        """The not-a-knot spline through ``y_base`` (n_b, c) at ``k / base_hz`` (n_b >= 2)."""
        y = np.ascontiguousarray(y_base, dtype=np.float64)
        x = np.arange(y.shape[0]) / base_hz
        if y.shape[0] < 4:  # scipy's special cases (a line, a parabola): very short runs only
            from scipy.interpolate import CubicSpline

            cs = CubicSpline(x, y, axis=0)
            return cls(np.ascontiguousarray(cs.c.transpose(1, 0, 2)), y[-1].copy(),
                       np.asarray(cs(cs.x[-1], 1)), base_hz, m)
        coef, slope_end = fit_not_a_knot(x, y)
        return cls(coef, y[-1].copy(), slope_end, base_hz, m)

    @property
    def offsets_s(self) -> np.ndarray:
        """(m,) offsets of the output samples inside an interval, s."""
        return np.arange(self.m) / self.m / self.base_hz

    def mapped(self, matrix: np.ndarray) -> Spline:
        """The spline of ``y @ matrix.T`` (a linear map of the channels)."""
        # elementwise sums, not ``@``: a BLAS call here starts OpenBLAS threads that fight
        # over the cores when Monte Carlo workers run in parallel (measured 2.3x slower)
        coef = sum(self.coef[..., k, None] * matrix[:, k] for k in range(matrix.shape[1]))
        return Spline(coef, matrix @ self.last, matrix @ self.last_der, self.base_hz, self.m)

    def evaluate(self, n: int, derivative: bool = False
                 ) -> tuple[np.ndarray, np.ndarray | None]:
        """(n, c) values at k / (m base_hz), k = 0..n-1, and their time derivatives (or None)."""
        val, der = _eval_spline(self.coef, self.offsets_s, self.last, self.last_der, n,
                                derivative)
        return val, (der if derivative else None)

    def evaluate_mapped(self, n: int, matrix: np.ndarray, pre: np.ndarray | None = None, *,
                        by_channel: bool = False) -> np.ndarray:
        """(n, r) values (``by_channel``: (r, n)) of ``self.mapped(pre).mapped(matrix)``
        (``pre`` (3, 3) optional, ``matrix`` (r, 3)), bit-identical to evaluating those
        mapped splines, without building them."""
        mat = np.ascontiguousarray(matrix, dtype=np.float64)
        if pre is None:
            pre_a = np.zeros((0, 3))
            last = mat @ self.last
        else:
            pre_a = np.ascontiguousarray(pre, dtype=np.float64)
            last = mat @ (pre_a @ self.last)
        out = np.empty((mat.shape[0], n) if by_channel else (n, mat.shape[0]))
        eval_mapped(self.coef, pre_a, mat, self.offsets_s, np.ascontiguousarray(last), n, out,
                    by_channel)
        return out
