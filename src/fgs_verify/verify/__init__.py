"""Verification layer: requirements, cases, metric registry, runner, verdicts, provenance.

Public API::

    load_project(dir, registry=None) -> Project          # every issue, one pass
    default_registry() -> MetricRegistry                  # the shipped metrics
    (run_verification: fgs_verify.api, the layer above)
    exit_code_for(results) -> int                         # 0 all verified, else 1
    trace_rows(project) -> list[dict]                     # matrix without running
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

#: Public name -> submodule. Imported on first use (PEP 562), so that ``validate`` loads the
#: schemas and the project loader but not the runner, results or their numpy imports.
_EXPORTS = {
    "default_registry": "builtin",
    "Metric": "metrics", "MetricInconclusive": "metrics", "MetricInput": "metrics",
    "MetricRegistry": "metrics", "MetricUnavailable": "metrics", "NoConditions": "metrics",
    "LoadedCase": "project", "LoadedRequirement": "project", "Project": "project",
    "load_project": "project",
    "build_results": "results", "exit_code_for": "results",
    "select_ids": "run", "trace_rows": "run",
}

__all__ = sorted(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())


if TYPE_CHECKING:   # for type checkers and IDEs: the eager imports
    from .builtin import default_registry  # noqa: F401
    from .metrics import (Metric, MetricInconclusive, MetricInput,  # noqa: F401
                          MetricRegistry, MetricUnavailable, NoConditions)
    from .project import LoadedCase, LoadedRequirement, Project, load_project  # noqa: F401
    from .results import build_results, exit_code_for  # noqa: F401
    from .run import select_ids, trace_rows  # noqa: F401
