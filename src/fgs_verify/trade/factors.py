"""Factors -> what they change, and the design points of a trade.

A factor value becomes model overrides (:class:`~fgs_verify.spec.overrides.Override`, as
``--set`` would give) and scenario settings; :func:`design_points` lays out the points
(full grid, Latin hypercube or scrambled Sobol) and :func:`shrink_grid` thins a grid for
``--points N``. Problems are :class:`~fgs_verify.errors.Issue` records located in the trade
file.
"""

from __future__ import annotations

import difflib
import itertools
import math
import warnings
from dataclasses import dataclass
from typing import Any

from ..errors import Issue, SpecError
from ..spec.overrides import Override, check_path, parse_path
from ..spec.yaml_source import YamlDocument
from .expressions import evaluate
from .spec import MAX_POINTS, SCENARIO_FACTORS, Factor, TradeSpec


@dataclass(frozen=True)
class Target:
    """One thing a factor sets: a model path (``model``) or a scenario setting."""

    kind: str                     # "model" | "scenario"
    path: tuple[str | int, ...]   # model key path, or (setting,) for the scenario
    expression: Any               # "x", an expression of x, or a constant
    where: tuple                  # key path in the trade file (for located errors)


@dataclass(frozen=True)
class Setting:
    """A factor value turned into changes: model overrides and scenario settings."""

    overrides: tuple[Override, ...]
    scenario: dict[str, Any]


def _target(text: str, expression: Any, where: tuple, doc: YamlDocument) -> Target:
    from ..spec.model import ModelSpec

    text = text.strip()
    if text.startswith("scenario."):
        name = text.split(".", 1)[1]
        if name not in SCENARIO_FACTORS:
            close = difflib.get_close_matches(name, SCENARIO_FACTORS, n=3, cutoff=0.6)
            hint = (f"did you mean {', '.join(repr(c) for c in close)}?" if close else
                    f"a factor may vary: {', '.join(SCENARIO_FACTORS)}")
            raise SpecError(doc.issue(where, f"unknown scenario setting {name!r}; {hint}"))
        return Target("scenario", (name,), expression, where)
    try:
        path = parse_path(text)
        check_path(ModelSpec, path)
    except SpecError as exc:
        raise SpecError([doc.issue(where, i.message) for i in exc.issues]) from None
    return Target("model", path, expression, where)


def factor_targets(spec: TradeSpec, doc: YamlDocument) -> list[list[Target]]:
    """For each factor, what it sets; every problem of every factor in one SpecError."""
    out: list[list[Target]] = []
    issues: list[Issue] = []
    for i, f in enumerate(spec.factors):
        pairs = ([(f.path, "x", ("factors", i, "path"))] if f.path is not None else
                 [(k, v, ("factors", i, "set", k)) for k, v in f.set.items()])
        targets = []
        for text, expr, where in pairs:
            try:
                targets.append(_target(text, expr, where, doc))
            except SpecError as exc:
                issues.extend(exc.issues)
        seen = [t.path for t in targets]
        if len(set(seen)) != len(seen):
            issues.append(doc.issue(("factors", i), "a linked factor sets the same path twice"))
        out.append(targets)
    flat = [(t.kind, t.path, i) for i, ts in enumerate(out) for t in ts]
    for a, b in itertools.combinations(flat, 2):
        if a[:2] == b[:2] and a[2] != b[2]:
            issues.append(doc.issue(("factors", b[2]), f"factors {spec.factors[a[2]].key!r} and "
                                                       f"{spec.factors[b[2]].key!r} both set "
                                                       f"{'.'.join(map(str, a[1]))}"))
    if issues:
        raise SpecError(issues)
    return out


def setting_of(targets: list[Target], value: Any) -> Setting:
    """The changes one factor value makes (``ValueError`` from a bad expression)."""
    overrides, scenario = [], {}
    for t in targets:
        v = evaluate(t.expression, value)
        if t.kind == "model":
            overrides.append(Override(t.path, v, f"{'.'.join(map(str, t.path))}={v!r}"))
        else:
            scenario[t.path[0]] = v
    return Setting(tuple(overrides), scenario)


def merge(settings: list[Setting]) -> Setting:
    """The changes of a whole point (one setting per factor)."""
    return Setting(tuple(o for s in settings for o in s.overrides),
                   {k: v for s in settings for k, v in s.scenario.items()})


def value_locations(f: Factor, i: int, values: list[Any]) -> list[tuple]:
    """Where each value of factor ``i`` is written in the trade file."""
    if f.values is not None:
        return [("factors", i, "values", j) for j in range(len(values))]
    key = "range" if f.range is not None else "distribution"
    return [("factors", i, key)] * len(values)


def checked_values(f: Factor) -> list[Any]:
    """The values of ``f`` worth checking against the model (:meth:`Factor.check_values`)."""
    return f.check_values()


# --- design points -----------------------------------------------------------------------

def grid_size(spec: TradeSpec) -> int:
    """Number of points of a grid design."""
    return math.prod(len(f.grid_values()) for f in spec.factors)


def shrink_grid(values: list[list[Any]], max_points: int) -> list[list[Any]]:
    """Thin the factors' values evenly (ends kept), always the factor with the most values
    first, until the grid has at most ``max_points`` points (a balanced smaller grid)."""
    counts = [len(v) for v in values]
    while math.prod(counts) > max_points and max(counts) > 1:
        counts[counts.index(max(counts))] -= 1
    out = []
    for vals, n in zip(values, counts, strict=True):
        if n == len(vals):
            out.append(list(vals))
        elif n == 1:
            out.append([vals[0]])
        else:
            idx = sorted({round(k * (len(vals) - 1) / (n - 1)) for k in range(n)})
            out.append([vals[k] for k in idx])
    return out


def _sample_unit(design: str, n: int, d: int, seed: int):
    from scipy.stats import qmc

    if design == "lhs":
        return qmc.LatinHypercube(d=d, seed=seed).random(n)
    with warnings.catch_warnings():   # n need not be a power of 2 for a trade
        warnings.simplefilter("ignore", UserWarning)
        return qmc.Sobol(d=d, scramble=True, seed=seed).random(n)


def _from_unit(f: Factor, u: float) -> Any:
    if f.values is not None:
        return f.values[min(int(u * len(f.values)), len(f.values) - 1)]
    d = f.distribution
    if d.kind == "log-uniform":
        return math.exp(math.log(d.min) + u * (math.log(d.max) - math.log(d.min)))
    return d.min + u * (d.max - d.min)


def design_points(spec: TradeSpec, doc: YamlDocument, max_points: int | None = None
                  ) -> list[tuple[Any, ...]]:
    """The factor values of every point, in order (grid: the first factor varies slowest).

    ``max_points`` (``--points``) thins a grid or sets the sample size. More than
    :data:`MAX_POINTS` points is a :class:`SpecError` located at ``factors`` / ``samples``.
    """
    if spec.design == "grid":
        values = [f.grid_values() for f in spec.factors]
        n = math.prod(len(v) for v in values)
        if n > MAX_POINTS:
            sizes = " x ".join(str(len(v)) for v in values)
            raise SpecError(doc.issue(("factors",), f"too many points: the grid has {n} "
                                                    f"({sizes}), more than the limit of "
                                                    f"{MAX_POINTS}; use fewer values or "
                                                    "design: lhs with 'samples'",
                                    at_key=True))
        if max_points is not None and n > max_points:
            values = shrink_grid(values, max_points)
        return list(itertools.product(*values))
    n = spec.samples if max_points is None else min(spec.samples, max_points)
    unit = _sample_unit(spec.design, n, len(spec.factors), spec.sampling_seed)
    return [tuple(_from_unit(f, float(u[j])) for j, f in enumerate(spec.factors))
            for u in unit]
