"""Sobol sensitivity indices of a metric (or a failure indicator) over the uncertain
parameters, with bootstrap intervals (SALib's Saltelli estimators).

First-order ``S_i = V[E(Y | X_i)] / V(Y)`` and total ``S_Ti = E[V(Y | X_~i)] / V(Y)``; the
Saltelli design takes ``N (2d + 2)`` evaluations for ``d`` parameters (second order
included). The design lives in the unit cube: map it through the parameters' inverse CDFs
(:class:`fgs_verify.robust.design.ParameterSpace`) before evaluating, so the indices are those
of the stated distributions. An output without variance (every run the same, e.g. a failure
indicator that never flips) has no indices: they are reported as 0 with ``variance == 0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

INSTALL_HINT = "pip install 'fgs-verify[robust]'"


def _salib():
    try:
        from SALib.analyze import sobol as analyze
        from SALib.sample import sobol as sample
    except ImportError:
        raise ImportError(f"Sobol indices need SALib: {INSTALL_HINT}") from None
    return sample, analyze


def _problem(d: int, groups: list[str] | None = None) -> dict:
    out = {"num_vars": d, "names": [f"u{i}" for i in range(d)], "bounds": [[0.0, 1.0]] * d}
    if groups is not None:
        if len(groups) != d:
            raise ValueError(f"{len(groups)} group labels for {d} parameters")
        if len(set(groups)) < d:   # SALib's grouped estimators; ungrouped when all distinct
            out["groups"] = list(groups)
    return out


def saltelli_design(d: int, n_base: int, seed: int,
                    groups: list[str] | None = None) -> np.ndarray:
    """The Saltelli design of ``[0, 1]^d`` with ``n_base`` base samples (a power of 2):
    (n_base (g + 2), d), ``g`` = d or the number of distinct ``groups`` (d labels: the
    columns of one group move together, and the indices are per group). First-order and
    total indices only: the second-order ones would double the runs (2g + 2) and nothing
    reads them."""
    if n_base < 2 or n_base & (n_base - 1):
        raise ValueError(f"n_base must be a power of 2 (>= 2) for the Sobol sequence, got "
                         f"{n_base}")
    sample, _ = _salib()
    u = sample.sample(_problem(d, groups), n_base, calc_second_order=False, scramble=True,
                      seed=seed)
    return np.clip(u, 1e-12, 1.0 - 1e-12)


@dataclass(frozen=True)
class SobolIndices:
    """Per parameter (in ``names`` order): ``first``, ``first_conf``, ``total``,
    ``total_conf`` (half-widths of the bootstrap interval at ``conf_level``); ``variance``
    of the output."""

    names: tuple[str, ...]
    first: tuple[float, ...]
    first_conf: tuple[float, ...]
    total: tuple[float, ...]
    total_conf: tuple[float, ...]
    variance: float
    conf_level: float

    def ranking(self) -> list[str]:
        """Names by total index, largest first (ties by first-order index)."""
        order = sorted(range(len(self.names)), key=lambda i: (-self.total[i], -self.first[i]))
        return [self.names[i] for i in order]

    def to_json(self) -> dict:
        return {"names": list(self.names), "first": list(self.first),
                "first_conf": list(self.first_conf), "total": list(self.total),
                "total_conf": list(self.total_conf), "variance": self.variance,
                "conf_level": self.conf_level, "ranking": self.ranking()}


def sobol_indices(y: np.ndarray, names: list[str], *, seed: int, conf_level: float = 0.95,
                  num_resamples: int = 200, groups: list[str] | None = None) -> SobolIndices:
    """Indices from the outputs ``y`` (n_base (g + 2),) of a :func:`saltelli_design`, in
    that design's order; ``names`` (d,) label the parameters. With ``groups`` (d labels, as
    given to the design) the indices are per group, named by the groups in order of first
    appearance."""
    d = len(names)
    if groups is not None and len(set(groups)) < d:
        problem = _problem(d, groups)
        names = list(dict.fromkeys(groups))
    else:
        problem = _problem(d)
    g = len(names)
    y = np.asarray(y, dtype=float).ravel()
    if y.size % (g + 2):
        raise ValueError(f"{y.size} outputs do not fit a Saltelli design of {g} parameters "
                         f"(a multiple of d + 2 = {g + 2}, d the parameters or groups)")
    if not np.all(np.isfinite(y)):
        raise ValueError("the outputs must be finite to compute Sobol indices")
    var = float(np.var(y))
    if var == 0.0:
        zeros = (0.0,) * g
        return SobolIndices(tuple(names), zeros, zeros, zeros, zeros, 0.0, conf_level)
    _, analyze = _salib()
    res = analyze.analyze(problem, y, calc_second_order=False, num_resamples=num_resamples,
                          conf_level=conf_level, seed=seed, print_to_console=False)

    def tup(key):
        return tuple(float(v) for v in np.asarray(res[key], dtype=float))

    return SobolIndices(tuple(names), tup("S1"), tup("S1_conf"), tup("ST"), tup("ST_conf"),
                        var, conf_level)


def deciding_parameters(indices: SobolIndices, *, at_most: int = 2,
                        share: float = 0.8) -> list[str]:
    """The one or two parameters that decide the output: the largest total indices until
    they hold ``share`` of the sum of total indices (at most ``at_most``)."""
    if indices.variance == 0.0:
        return []
    total = np.clip(np.asarray(indices.total), 0.0, None)
    if total.sum() <= 0.0:
        return []
    out, acc = [], 0.0
    for name in indices.ranking():
        out.append(name)
        acc += total[indices.names.index(name)]
        if acc >= share * total.sum() or len(out) >= at_most:
            break
    return out


__all__ = ["INSTALL_HINT", "SobolIndices", "deciding_parameters", "saltelli_design",
           "sobol_indices"]
