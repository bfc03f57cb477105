"""Commented templates for ``fgs-verify new requirement ID`` and ``new case ID``.

The templates validate as written (they use registered metrics and, through the CLI, the
target project's own science objectives and models), so a user edits a file that already
passes ``fgs-verify validate`` and changes it step by step.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from .metrics import MetricRegistry
from .schema import ID_PATTERN


#: Where a project keeps the JSON Schemas its spec files point at (``fgs-verify schema --out``;
#: ``fgs-verify new`` keeps it current).
PROJECT_SCHEMA_DIR = ".fgs-verify/schemas"


def schema_modeline(kind: str) -> str:
    """First line of a spec file in ``<project>/<folder>/``: the YAML language server (VS
    Code's YAML extension) loads the schema from the path relative to the file, offline."""
    return f"# yaml-language-server: $schema=../{PROJECT_SCHEMA_DIR}/{kind}.schema.json\n"


def check_id(ident: str) -> str | None:
    """None for a valid id, else why not."""
    if re.fullmatch(ID_PATTERN, ident):
        return None
    return (f"invalid id {ident!r}: use upper-case words joined by '-', e.g. GB-FGS-030 or "
            "VC-FGS-030-01")


def _metric_lines(registry: MetricRegistry) -> str:
    return "\n".join(f"#   {m.name:<20} [{m.unit or '1'}] {m.summary}" for m in
                     sorted(registry, key=lambda m: m.name))


def requirement_template(ident: str, registry: MetricRegistry,
                         parents: list[str] | None = None) -> str:
    """YAML text of a new requirement ``ident`` flowing down from ``parents`` (default: the
    shipped science objective SCI-WL-01; pass the target project's own ids)."""
    parent_text = ", ".join(["SCI-WL-01"] if parents is None else parents)
    return schema_modeline("requirement") + f"""\
# Requirement {ident}. The file name must equal the id. Check with: fgs-verify validate
id: {ident}
title: Short title of the requirement
# The requirement text as approved ("shall ..."). Quote it if it contains ': '.
statement: >-
  The FGS shall ...
rationale: Why this requirement exists and where its number comes from.
source: Document, table or analysis the statement is taken from
# Parents: science objectives (requirements/_science_objectives.yaml) or other requirements.
parents: [{parent_text}]
method: analysis        # analysis | test | inspection | demonstration
status: draft           # draft | proposed | approved | deprecated
tags: [fgs]
# Machine-checkable criteria: metric OPERATOR threshold. The threshold carries a unit that
# must convert to the metric's unit ("0.03 arcsec" and "30 mas" are equal); a bare number
# is dimensionless. Operators: <, <=, >, >=. Conditions are metric parameters
# (see `fgs-verify list metrics`). Registered metrics:
{_metric_lines(registry)}
criteria:
  - id: main            # lower-case; cases link to it as {ident}#main
    description: What this criterion checks
    metric: los_residual_std
    operator: "<"
    threshold: 0.03 arcsec
    conditions: {{axis: both-max}}
"""


@dataclass(frozen=True)
class LinkedCriterion:
    """What a case template takes from the criterion it verifies."""

    metric: str
    statistical: bool = False      # probability/confidence: the Clopper-Pearson verdict
    simulation: bool = True        # False: an optics metric, the scenario is just the model
    needs: tuple[str, ...] = ()    # required metric conditions the criterion does not state


def _needs_lines(linked: LinkedCriterion) -> str:
    if not linked.needs:
        return ""
    return (f"# {linked.metric} also needs conditions the criterion does not state; set "
            f"them here:\n# conditions: {{{', '.join(n + ': ...' for n in linked.needs)}}}\n")


def case_template(ident: str, verifies: list[str], registry: MetricRegistry,
                  model: str = "gigabit", linked: LinkedCriterion | None = None) -> str:
    """YAML text of a new verification case ``ident`` linked to ``verifies`` (may be empty:
    a warning until it is linked), simulating ``model`` (a name in the project's models/).
    ``linked``: the linked criterion's metric and kind (default: ``los_residual_std``), so
    the case validates against it as written."""
    linked = linked or LinkedCriterion("los_residual_std")
    links = ", ".join(verifies)
    if not linked.simulation:
        return schema_modeline("case") + _optics_case(ident, links, model, linked, registry)
    runs = "auto" if linked.statistical else "10"
    statistic = ("# statistic: none: the linked criterion states probability and confidence\n"
                 "# (the verdict is the Clopper-Pearson bound over the runs)"
                 if linked.statistical else "statistic: max")
    return schema_modeline("case") + _case_head(ident, links) + f"""\
# The scenario to simulate. Optics-only metrics need just `model`.
scenario:
  model: {model:<20} # a name in models/ or a path to a model file
  controller: lqr             # p | pid | lqr
  sensors: fsc+gyro           # ideal | fsc | fsc+gyro
  disturbance: synthetic      # synthetic, or a telemetry file (.csv/.npz) to replay
  duration_s: 320.0           # simulated time, s (window = duration_s - settle_s)
  # elevation_deg: [20.0, 40.0, 60.0]   # one value or a sweep, deg (default: the model's)
  monte_carlo: {{runs: {runs}, seed: 1}}     # seeds seed .. seed+runs-1 (auto: zero-failure)
window: {{settle_s: 10.0}}      # transient excluded from the evaluation, s
# The metric (must match the linked criteria) and the statistic over all runs:
# value (one run) | mean | median | p95 (needs >= 20 runs) | max | min. Metrics:
{_metric_lines(registry)}
metric: {linked.metric}
{_needs_lines(linked)}{statistic}
# role: verdict (decides the requirement) | informative (reported, not rolled up)
role: verdict
# uncertainty: 2 mas         # |margin| within this -> inconclusive
assumptions:
  - State every assumption the verdict rests on.
tags: []
"""


def _case_head(ident: str, links: str) -> str:
    return f"""\
# Verification case {ident}. The file name must equal the id. Check: fgs-verify validate
id: {ident}
title: What this case shows
description: How the case verifies the linked criteria.
# Links up: REQ-ID (a requirement with one criterion using this metric) or REQ-ID#criterion.
verifies: [{links}]
"""


def _optics_case(ident: str, links: str, model: str, linked: LinkedCriterion,
                 registry: MetricRegistry) -> str:
    return _case_head(ident, links) + f"""\
# {linked.metric} needs no simulation: the scenario is the model alone.
scenario:
  model: {model:<20} # a name in models/ or a path to a model file
# The metric (must match the linked criteria). Metrics:
{_metric_lines(registry)}
metric: {linked.metric}
{_needs_lines(linked)}# role: verdict (decides the requirement) | informative (not rolled up)
role: verdict
assumptions:
  - State every assumption the verdict rests on.
tags: []
"""
