"""Model-in-the-loop simulation: scenario -> arrays -> numba kernel -> SimResult.

The public names are imported lazily (PEP 562): the planner and the cache import
:mod:`.scenario` alone, so a run served by the result cache never loads the simulation's
numerical stack (python-control, the kernels) for it.
"""

from .._lazy import lazy_exports

_EXPORTS = {"prepare_scenario": "api", "run_plan": "api", "simulate_scenario": "api",
            "Signal": "result", "SimResult": "result", "ModelChange": "scenario",
            "Scenario": "scenario"}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
