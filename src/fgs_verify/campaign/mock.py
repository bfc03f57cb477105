"""An in-memory executor whose simulator is a function you give (in the spirit of httpx's
``MockTransport``): everything above the simulation runs for real — planning, run keys, the
result cache, batching, products, records — only ``prepare_scenario`` / ``run_plan`` are
replaced.

::

    def handler(model, scenario: Scenario, seed: int, store_signals: bool):
        return SimResult-like(metrics={...}, time_s=..., signals={...})

    run_verification(project, executor=MockExecutor(handler))

``handler`` gets the model and the :class:`~fgs_verify.sim.scenario.Scenario` of the run;
its result needs ``metrics`` (and ``time_s`` / ``signals`` for products that read series).
``prepare(model, scenario)`` (optional) runs where the real plan would be designed: raise
``ImportError`` there to act as a missing simulation API (the cases become ``not_run``),
anything else for a scenario that cannot be prepared (``error``). The runs' code identity
is ``mock:<name>``, so a cache never mixes them with real simulations.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from .executors import SerialExecutor


@dataclass(frozen=True)
class MockPlan:
    """The plan a :class:`MockExecutor` hands its tasks: the model, the scenario, the
    handler. Same interface as a real plan where the engine looks (``sensors``,
    ``controller``, ``run``, ``identity``)."""

    model: Any
    scenario: Any
    handler: Callable = field(repr=False)
    identity: dict = field(default_factory=dict)

    @property
    def sensors(self) -> str:
        return self.scenario.sensors

    @property
    def controller(self) -> str:
        return self.scenario.controller

    def run(self, seed: int, store_signals: bool) -> Any:
        return self.handler(self.model, self.scenario, int(seed), bool(store_signals))


class MockExecutor(SerialExecutor):
    """A serial executor running ``handler`` instead of the simulator (module docstring)."""

    kind = "serial"

    def __init__(self, handler: Callable, *, prepare: Callable | None = None,
                 name: str | None = None):
        self.handler = handler
        self._prepare = prepare
        self.name = name or getattr(handler, "__qualname__", type(handler).__qualname__)

    def describe(self) -> str:
        return f"mock {self.name}"

    def code_identity(self) -> dict:
        return {"version": "mock", "source_digest": f"mock:{self.name}", "environment": {}}

    def prepare(self, model: Any, scenario: Any) -> MockPlan:
        if self._prepare is not None:
            self._prepare(model, scenario)
        return MockPlan(model, scenario, self.handler, self.code_identity())
