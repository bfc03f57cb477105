"""Verification layer: requirements, cases, metric registry, runner, verdicts, provenance.

Public API::

    load_project(dir, registry=None) -> Project          # every issue, one pass
    default_registry() -> MetricRegistry                  # the shipped metrics
    run_verification(project, registry=None, *, only=None, jobs=1, max_runs=None,
                     progress=False, simulator=None) -> dict   # the results document
    exit_code_for(results) -> int                         # 0 all verified, else 1
    trace_rows(project) -> list[dict]                     # matrix without running
"""

from .builtin import default_registry
from .metrics import (Metric, MetricInconclusive, MetricInput, MetricRegistry,
                      MetricUnavailable, NoConditions)
from .project import LoadedCase, LoadedRequirement, Project, load_project
from .results import build_results, exit_code_for
from .run import run_verification, select_ids, trace_rows

__all__ = ["LoadedCase", "LoadedRequirement", "Metric", "MetricInconclusive", "MetricInput",
           "MetricRegistry", "MetricUnavailable", "NoConditions", "Project", "build_results",
           "default_registry", "exit_code_for", "load_project", "run_verification",
           "select_ids", "trace_rows"]
