"""fgs-verify: model-based requirements verification for balloon-borne Fine Guidance Systems.

The public API (:mod:`fgs_verify.api`) is imported on first use, so ``import fgs_verify``
stays light: ``load_project``, ``run_verification``, ``write_reports``,
``simulate_scenario``, ``simulate_batch``, ``Scenario``.
"""

from ._lazy import lazy_exports

__version__ = "0.1.0"

_EXPORTS = dict.fromkeys(("Scenario", "load_project", "run_verification", "simulate_batch",
                          "simulate_scenario", "write_reports"), "api")
__all__ = ["__version__", *sorted(_EXPORTS)]

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
