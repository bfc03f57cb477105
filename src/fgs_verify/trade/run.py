"""Run a planned trade: evaluate every point, analyse, render the output files in memory.

``run_trade(plan, jobs=2)`` returns the ``trade.json`` document and ``{file name: bytes}``
(``trade.json``, ``trade.csv``, the figures) for the caller to write as one set.
"""

from __future__ import annotations

import json
from typing import Any

from .evaluate import EARLY_LOOK_RUNS, evaluate_points
from .plan import TradePlan


def run_trade(plan: TradePlan, *, jobs: int = 1, executor=None, cache=None,
              progress: bool | str | None = False, early: bool = True,
              options: dict[str, Any] | None = None) -> tuple[dict, dict[str, bytes]]:
    """Evaluate ``plan`` and render its outputs (see the module docstring); ``executor``,
    ``cache`` and ``progress`` go to the runner."""
    from .figures import trade_figures
    from .results import build_trade_results, trade_csv

    results = evaluate_points(plan, jobs=jobs, executor=executor, cache=cache,
                              progress=progress, early=early)
    opts = {**(options or {}), "early_look_runs": EARLY_LOOK_RUNS if early else None}
    doc = build_trade_results(plan, results, options=opts)
    figures = trade_figures(doc)
    doc["figures"] = sorted(figures)
    files = {"trade.json": (json.dumps(doc, indent=2, allow_nan=False) + "\n").encode(),
             "trade.csv": trade_csv(doc).encode(), **figures}
    return doc, files
