"""Model-in-the-loop simulation: scenario -> arrays -> numba kernel -> SimResult."""

from .api import prepare_scenario, run_plan, simulate_scenario
from .result import Signal, SimResult
from .scenario import ModelChange, Scenario

__all__ = ["ModelChange", "Scenario", "Signal", "SimResult", "prepare_scenario", "run_plan",
           "simulate_scenario"]
