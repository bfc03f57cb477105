"""A bounded search for the worst case: the parameter point of smallest margin.

The margin of a point is a deterministic function of it (the same seeds at every point:
common random numbers), so a global optimiser can search it. Differential evolution
(scipy.optimize) in the unit cube, its first population the design's worst points (where
the space-filling design already found small margins), stopped when ``budget`` evaluations
are spent. It reports the best point found, not a proof that no worse point exists.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class WorstCase:
    """``u`` (d,) the unit-cube point of the smallest margin found, ``margin`` there,
    ``evaluations`` spent (including the starting points), ``converged`` (the optimiser's
    own criterion met before the budget ran out)."""

    u: tuple[float, ...]
    margin: float
    evaluations: int
    converged: bool


def worst_case(margin: Callable[[np.ndarray], float], d: int, *, budget: int,
               start: np.ndarray | None = None, start_margins: np.ndarray | None = None,
               population: int = 8, seed: int = 0, vectorized: bool = False) -> WorstCase:
    """Minimise ``margin(u)`` over ``[0, 1]^d`` within ``budget`` evaluations of ``margin``.

    ``start`` (m, d) / ``start_margins`` (m,): points already evaluated (the design); the
    ``population`` smallest become the first generation (topped up with random points).
    ``vectorized``: ``margin`` takes a whole generation ``u`` (m, d) and returns (m,)
    margins (one batch of runs per generation, spread over the workers).
    """
    from scipy.optimize import differential_evolution

    if budget < population:
        raise ValueError(f"a budget of {budget} evaluations is below one generation "
                         f"({population})")
    rng = np.random.default_rng(seed)
    seen_u, seen_m = [], []
    if start is not None and start_margins is not None and len(start):
        start = np.atleast_2d(np.asarray(start, dtype=float))
        order = np.argsort(np.asarray(start_margins, dtype=float), kind="stable")
        init = start[order[:population]]
        seen_u = list(start)
        seen_m = list(np.asarray(start_margins, dtype=float))
    else:
        init = np.empty((0, d))
    if init.shape[0] < population:
        init = np.vstack([init, rng.random((population - init.shape[0], d))])
    evaluations = 0

    def f(u: np.ndarray) -> float:
        nonlocal evaluations
        evaluations += 1
        m = float(margin(np.asarray(u, dtype=float)))
        seen_u.append(np.array(u, dtype=float))
        seen_m.append(m)
        return m

    def f_batch(x: np.ndarray) -> np.ndarray:   # scipy hands over (d, m)
        nonlocal evaluations
        pts = np.array(np.atleast_2d(x).T, dtype=float)
        m = np.asarray(margin(pts), dtype=float).reshape(len(pts))
        evaluations += len(pts)
        seen_u.extend(pts)
        seen_m.extend(m.tolist())
        return m

    # The initial population is evaluated again by the optimiser: it counts in the budget.
    generations = max(0, budget // population - 1)
    res = differential_evolution(f_batch if vectorized else f, [(0.0, 1.0)] * d, init=init,
                                 maxiter=generations, popsize=1, polish=False, seed=rng,
                                 tol=1e-8, atol=0.0, updating="deferred",
                                 vectorized=vectorized)
    i = int(np.argmin(seen_m))
    return WorstCase(tuple(float(x) for x in seen_u[i]), float(seen_m[i]), evaluations,
                     bool(res.success and res.nit < generations))


__all__ = ["WorstCase", "worst_case"]
