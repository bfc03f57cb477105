"""Model-level content of the results document: each model's named readings and Phase-A
assumptions, and the requirement-consistency check (the GB-OTA-050 / GB-OTA-060 jitter
budget against the LOS stability allocation of GB-FGS-010).
"""

from __future__ import annotations

from ..model_assumptions import model_record
from ..units import convert, parse_quantity
from .project import Project
from ..trace.inputs import relative_path

#: The metric whose threshold is the LOS jitter allocation (per axis) the budget checks,
#: and the pointing index (per-axis windowed RMS) that states the same allocation.
ALLOCATION_METRIC = "los_residual_std"
ALLOCATION_INDEX = "RPE"
DEFAULT_ALLOCATION_ARCSEC = 0.03


def _is_allocation(crit) -> bool:
    """A per-axis LOS stability bound: the residual std, or the RPE index on one axis or the
    larger of the two (a radial bound is not a per-axis allocation)."""
    if crit.operator not in ("<", "<="):
        return False
    if crit.metric == ALLOCATION_METRIC:
        return True
    return (getattr(crit, "index", None) == ALLOCATION_INDEX
            and (crit.axis or "both-max") in ("x", "y", "both-max"))


def stability_allocation(project: Project) -> tuple[float, str]:
    """(allocation per axis in arcsec, where it comes from): the tightest ``<``/``<=``
    per-axis stability threshold among the requirements (:func:`_is_allocation`), else
    0.03"."""
    best: tuple[float, str] | None = None
    for rid, req in sorted(project.requirements.items()):
        for crit in req.spec.criteria:
            if not _is_allocation(crit):
                continue
            try:
                value = convert(parse_quantity(crit.threshold), "arcsec")
            except ValueError:
                continue  # reported by validation
            if best is None or value < best[0]:
                best = (value, f"{rid}#{crit.id} ({crit.threshold})")
    return best or (DEFAULT_ALLOCATION_ARCSEC, "default 0.03 arcsec (no stability requirement)")


def model_sections(project: Project) -> list[dict]:
    """Readings, assumptions and warnings of every model the project's cases use."""
    out = []
    for path, loaded in sorted(project.models.items()):
        out.append({"file": relative_path(path, project.root), **model_record(loaded.spec)})
    return out


def requirement_consistency(project: Project) -> list[dict]:
    """Per model: the jitter budget per GB-OTA-050 band at the stability allocation, and the
    requirement pairs that cannot both hold. An optics failure becomes an ``error`` entry."""
    allocation, source = stability_allocation(project)
    out = []
    for path, loaded in sorted(project.models.items()):
        entry = {"model": loaded.spec.name, "file": relative_path(path, project.root),
                 "allocation_source": source}
        try:
            from ..optics.budget import jitter_budget

            entry.update(jitter_budget(loaded.spec.telescope, allocation).to_dict())
        except Exception as exc:  # the budget is evidence, not a verdict: report and go on
            entry.update({"allocation_arcsec": allocation, "bands": [], "conflicts": [],
                          "error": f"{type(exc).__name__}: {exc}"})
        out.append(entry)
    return out
