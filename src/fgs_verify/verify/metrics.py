"""Metric registry: named functions with a unit, a docstring and a condition schema.

A :class:`MetricRegistry` is an immutable value: :meth:`MetricRegistry.with_metric` returns a
new registry; nothing is registered at import time. :func:`fgs_verify.verify.builtin.
default_registry` builds the shipped one.

A metric function takes one :class:`MetricInput` (one run: one seed at one elevation) and
returns a float in the metric's ``unit``. It signals, by raising:

* :class:`MetricUnavailable` - the API or model section it needs does not exist (``not_run``);
* :class:`MetricInconclusive` - the run cannot decide the criterion (``inconclusive``);
* anything else, or a non-finite value - the case is ``error``.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from pydantic import BaseModel

from ..spec.base import StrictModel


class MetricUnavailable(Exception):
    """The metric cannot be computed yet (missing API or model section): verdict ``not_run``."""


class MetricInconclusive(Exception):
    """The run does not allow a verdict (e.g. too short a window): verdict ``inconclusive``."""


class NoConditions(StrictModel):
    """The metric takes no conditions."""


@dataclass(frozen=True)
class MetricInput:
    """Everything a metric may look at for one run.

    ``model`` is a :class:`~fgs_verify.spec.LoadedModel`; ``sim`` the run's ``SimResult``
    (None for metrics that need no simulation); ``conditions`` the validated condition model.
    """

    model: Any
    conditions: BaseModel
    sim: Any = None
    seed: int | None = None
    elevation_deg: float | None = None
    #: pointing criteria: the run's per-window magnitudes (J,), arcsec, of the criterion's
    #: index and axis (see :mod:`fgs_verify.verify.statistical`)
    windows: Any = None


def _never(_conditions: BaseModel) -> bool:
    return False


@dataclass(frozen=True)
class Metric:
    """A registered metric.

    ``unit`` is an astropy unit string (``"mas"``, ``"deg2"``, ``""`` dimensionless);
    ``needs_simulation(conditions)`` says whether a run needs a ``SimResult``.
    """

    name: str
    unit: str
    doc: str
    compute: Callable[[MetricInput], float]
    conditions: type[BaseModel] = NoConditions
    needs_simulation: Callable[[BaseModel], bool] = _never
    #: Optional evidence for the report from one run: ``{"title", "x_label", "x", "y"}``
    #: (a curve in the metric's unit, e.g. throughput versus wavelength).
    evidence: Callable[[MetricInput], dict] | None = None

    @property
    def summary(self) -> str:
        """First sentence of the docstring."""
        text = " ".join(self.doc.split())
        return text.split(". ")[0].rstrip(".") if text else ""


class MetricRegistry:
    """An immutable name -> :class:`Metric` map."""

    def __init__(self, metrics: Iterable[Metric] = ()):
        table: dict[str, Metric] = {}
        for m in metrics:
            if m.name in table:
                raise ValueError(f"metric {m.name!r} registered twice")
            table[m.name] = m
        self._metrics: Mapping[str, Metric] = MappingProxyType(table)

    def with_metric(self, metric: Metric) -> MetricRegistry:
        """A new registry that also holds ``metric`` (replacing one of the same name)."""
        others = [m for n, m in self._metrics.items() if n != metric.name]
        return MetricRegistry([*others, metric])

    def __contains__(self, name: object) -> bool:
        return name in self._metrics

    def __getitem__(self, name: str) -> Metric:
        try:
            return self._metrics[name]
        except KeyError:
            raise KeyError(self.unknown_message(name)) from None

    def __iter__(self):
        return iter(self._metrics.values())

    def __len__(self) -> int:
        return len(self._metrics)

    def names(self) -> list[str]:
        """Registered names, sorted."""
        return sorted(self._metrics)

    def close_matches(self, name: str, n: int = 3) -> list[str]:
        """Up to ``n`` registered names that look like ``name`` (difflib)."""
        return difflib.get_close_matches(name, self.names(), n=n, cutoff=0.5)

    def unknown_message(self, name: str) -> str:
        """``unknown metric 'x'; did you mean ...`` text for diagnostics."""
        close = self.close_matches(name)
        hint = (f"; did you mean {', '.join(repr(c) for c in close)}?" if close
                else f"; known metrics: {', '.join(self.names())}")
        return f"unknown metric {name!r}{hint}"
