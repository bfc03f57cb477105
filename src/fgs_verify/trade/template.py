"""Commented template of a new trade (``fgs-verify new trade NAME``); it validates as written
when ``case`` names a simulation case of the project."""

from __future__ import annotations

import re

from .spec import MAX_POINTS, NAME_PATTERN


def check_name(name: str) -> str | None:
    """None for a valid trade name, else why not."""
    if re.fullmatch(NAME_PATTERN, name):
        return None
    return (f"invalid trade name {name!r}: use lower-case words joined by '-', e.g. "
            "gyro-vs-latency (it is also the file name and the output folder)")


def trade_template(name: str, case: str) -> str:
    """YAML text of a new trade ``name`` starting from the verification case ``case``."""
    return f"""\
# Trade study {name}. The file name must equal the name. Run it with:
#   fgs-verify trade run {name}                      (every point, every run)
#   fgs-verify trade run {name} --points 4 --runs 5  (a quick look; no point can pass)
# Results go to reports/trades/{name}/ (trade.json, trade.csv, figures).
schema_version: 1
name: {name}
title: What this trade answers
description: >-
  Which values of the factors below meet the base case's requirement, with what margin.
# The base: a verification case (its scenario, window, metric, statistic and links) ...
base:
  case: {case}
# ... or a scenario written as in a case, with its metric:
#   base:
#     scenario: {{model: gigabit, controller: lqr, sensors: fsc+gyro, duration_s: 320.0}}
#     window: {{settle_s: 10.0}}
#     metric: los_residual_std
#     conditions: {{axis: both-max}}
#     statistic: p95
# The criteria to judge (REQ-ID or REQ-ID#criterion); default: the base case's links.
# criteria: [GB-FGS-010]
# Factors: a model field by its dotted path (as for --set), or scenario.controller /
# scenario.sensors / scenario.elevation_deg; values in the field's own unit (its name says
# which). Give values: [...], or range: {{min, max, count, spacing: linear | log}}.
# A linked factor sets several fields from one value x, e.g. a frame rate with its exposure:
#   - name: frame_rate
#     unit: Hz
#     range: {{min: 5.0, max: 40.0, count: 8, spacing: log}}
#     set: {{sensors.fsc.mean_rate_hz: x, sensors.fsc.min_rate_hz: x,
#            sensors.fsc.max_rate_hz: x, sensors.fsc.exposure_s: 0.6 / x}}
# An optional cost (an expression of x) per factor gives the cheapest feasible point.
factors:
  - path: sensors.gyro.arw_deg_per_sqrt_h
    name: arw
    unit: deg/sqrt(h)
    range: {{min: 5.0e-4, max: 3.0e-3, count: 4, spacing: log}}
  - path: scenario.controller
    values: [pid, lqr]
# design: grid (every combination, at most {MAX_POINTS} points) | lhs | sobol (then give each
# factor a distribution: {{kind: uniform | log-uniform, min, max}} and samples: N)
design: grid
# Runs per point (the same seeds at every point): a number, or auto = the zero-failure
# count of the confidence rule (45 at 95 %/90 %). A clear failure stops after 10 runs.
monte_carlo: {{runs: auto}}
# The verdict: pass when the one-sided Clopper-Pearson lower bound of the fraction of runs
# meeting the criterion is at least `probability` at `confidence` (default: the
# criterion's, else 0.95 / 0.90).
# probability: 0.95
# confidence: 0.90
"""


def simulation_case(root) -> str:
    """The base case for a new trade: VC-FGS-010-01 when the project has it, else its first
    case that simulates (states a controller), else ``VC-FGS-010-01`` (edit it)."""
    from pathlib import Path

    from ..errors import SpecError
    from ..spec.yaml_source import load_yaml

    folder = Path(root) / "verification"
    paths = sorted(folder.glob("*.yaml"))
    if (folder / "VC-FGS-010-01.yaml").is_file():
        return "VC-FGS-010-01"
    for path in paths:
        try:
            data = load_yaml(path).data
        except SpecError:
            continue
        if isinstance(data, dict) and isinstance(data.get("scenario"), dict) and \
                data["scenario"].get("controller") and isinstance(data.get("id"), str):
            return data["id"]
    return "VC-FGS-010-01"
