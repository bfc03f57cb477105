"""Pointing verification in ECSS terms (ECSS-E-ST-60-10C, ESSB-HB-E-003).

* :mod:`.windows`: window placement (closed ``[t, t + Δt]``, disjoint or sliding, uniform
  or irregular samples) and per-window mean / std by compiled single passes;
* :mod:`.indices`: APE, MPE, RPE, PDE and the knowledge counterparts AKE, MKE, RKE, KDE
  per window and axis (x, y, radial, both-max), and their summaries;
* :mod:`.statistics`: Clopper-Pearson verdicts (pass / fail / inconclusive) with the run as
  the independent unit, for the temporal, ensemble and mixed interpretations;
* :mod:`.psd`: the frequency-domain cross-check (Welch PSD, windowed-variance integrals);
* :mod:`.series`: error series from a run, a saved simulation (``simulate --save``) or
  telemetry; :mod:`.simrun`: an index over a run's exposure (kernel statistics as a fast
  path); :mod:`.analyze`: the ``pointing analyze`` summary;
* :mod:`.plots`: per-window statistic vs time and its empirical CDF (matplotlib, lazily).

Depends only on numpy, scipy, numba, :mod:`fgs_verify.errors` and :mod:`fgs_verify.units`
(telemetry and simulation results are duck-typed); never on ``commands`` or ``report``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

#: Public name -> submodule, imported on first use (PEP 562): ``validate`` imports
#: :mod:`.sizing` (standard library only) without numpy, scipy or numba.
_EXPORTS = {
    **dict.fromkeys(("AXES", "INDICES", "KNOWLEDGE", "IndexValues", "evaluate_index",
                     "formula_of", "index_values", "is_knowledge", "summarize"), "indices"),
    **dict.fromkeys(("INTERPRETATIONS", "StatisticalVerdict", "clopper_pearson", "decide",
                     "runs_needed", "verdict_from_windows"), "statistics"),
    "zero_failure_runs": "sizing",
    **dict.fromkeys(("PointingError", "WindowError", "WindowMoments", "WindowSet",
                     "WindowSpec", "make_windows", "window_moments", "window_starts"),
                    "windows"),
}

__all__ = sorted(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())


if TYPE_CHECKING:
    from .indices import (AXES, INDICES, KNOWLEDGE, IndexValues, evaluate_index,  # noqa: F401
                          formula_of, index_values, is_knowledge, summarize)
    from .sizing import zero_failure_runs  # noqa: F401
    from .statistics import (INTERPRETATIONS, StatisticalVerdict,  # noqa: F401
                             clopper_pearson, decide, runs_needed, verdict_from_windows)
    from .windows import (PointingError, WindowError, WindowMoments, WindowSet,  # noqa: F401
                          WindowSpec, make_windows, window_moments, window_starts)
