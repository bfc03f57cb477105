"""Model-in-the-loop simulation: scenario -> arrays -> numba kernel -> SimResult."""

from .api import prepare_scenario, run_plan, simulate_batch, simulate_scenario
from .result import Signal, SimResult

__all__ = ["Signal", "SimResult", "prepare_scenario", "run_plan", "simulate_batch",
           "simulate_scenario"]
