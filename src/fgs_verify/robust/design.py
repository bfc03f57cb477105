"""Space-filling designs of the uncertain parameters.

A design is an (n, d) array ``u`` of points in the open unit cube; each column is mapped
through its parameter's inverse CDF (:meth:`fgs_verify.spec.uncertainty.UncertainParameter.
value_at`) to a value in the field's unit. Designs are reproducible from their seed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..spec.overrides import Override
from ..spec.uncertainty import UncertainParameter, UncertaintySpec, value_at_path

DesignKind = Literal["sobol", "lhs"]
#: Keeps unit coordinates off 0 and 1, where an unbounded inverse CDF is infinite.
_EDGE = 1e-12


def unit_design(kind: DesignKind, n: int, d: int, seed: int) -> np.ndarray:
    """``n`` points of ``[0, 1)^d`` (scrambled Sobol or Latin hypercube, scipy.stats.qmc);
    (n, d). A Sobol design of a power-of-two size keeps its balance properties."""
    if n < 1 or d < 1:
        raise ValueError(f"a design needs n >= 1 points in d >= 1 dimensions, got {n}, {d}")
    from scipy.stats import qmc

    if kind == "sobol":
        import warnings

        with warnings.catch_warnings():   # a size that is not a power of 2 is allowed
            warnings.filterwarnings("ignore", message=".*balance properties.*")
            u = qmc.Sobol(d, scramble=True, seed=np.random.default_rng(seed)).random(n)
    elif kind == "lhs":
        u = qmc.LatinHypercube(d, seed=np.random.default_rng(seed)).random(n)
    else:
        raise ValueError(f"design must be 'sobol' or 'lhs', got {kind!r}")
    return np.clip(u, _EDGE, 1.0 - _EDGE)


@dataclass(frozen=True)
class ParameterSpace:
    """The uncertain parameters of one model: ``parameters`` (d,) and their ``nominal``
    values (d,), in the fields' units."""

    parameters: tuple[UncertainParameter, ...]
    nominal: tuple[float, ...]

    @classmethod
    def of(cls, spec, paths: list[str] | None = None) -> ParameterSpace:
        """The space of ``spec`` (a ModelSpec) over ``paths`` (None: every uncertain one)."""
        unc: UncertaintySpec | None = spec.uncertainty
        params = list(unc.parameters) if unc is not None else []
        if paths is not None:
            by_path = {p.path: p for p in params}
            missing = [p for p in paths if p not in by_path]
            if missing:
                known = ", ".join(by_path) or "none"
                raise ValueError(f"not uncertain in model {spec.name!r}: {', '.join(missing)} "
                                 f"(its uncertain paths: {known})")
            params = [by_path[p] for p in paths]
        dump = spec.model_dump(mode="python")
        nominal = tuple(float(value_at_path(dump, p.key_path)) for p in params)
        return cls(tuple(params), nominal)

    @property
    def names(self) -> list[str]:
        """The parameters' paths."""
        return [p.path for p in self.parameters]

    @property
    def dimension(self) -> int:
        return len(self.parameters)

    def values(self, u: np.ndarray) -> np.ndarray:
        """Parameter values (n, d) at unit points ``u`` (n, d)."""
        u = np.atleast_2d(np.asarray(u, dtype=float))
        if u.shape[1] != self.dimension:
            raise ValueError(f"design has {u.shape[1]} columns for {self.dimension} "
                             "parameters")
        out = np.empty_like(u)
        for j, (p, nom) in enumerate(zip(self.parameters, self.nominal, strict=True)):
            out[:, j] = [p.value_at(float(x), nom) for x in u[:, j]]
        return out

    def overrides(self, values: np.ndarray) -> tuple[Override, ...]:
        """The ``--set`` overrides that put one sample ``values`` (d,) into the model."""
        return tuple(Override(p.key_path, float(v), f"{p.path}={float(v)!r}")
                     for p, v in zip(self.parameters, values, strict=True))


__all__ = ["DesignKind", "ParameterSpace", "unit_design"]
