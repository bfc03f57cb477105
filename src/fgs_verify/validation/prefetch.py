"""The validation cases' simulations, asked for before they run, so that ``fgs-verify run``
simulates them in the verification's campaign (one pool, both CPUs busy) instead of one
after the other once the verification is done.

:func:`validation_requests` names the runs :func:`.compare.validate_reference` will ask the
engine for (the same model, scenario and seeds, so the same run keys); the campaign keeps
their records in its :class:`~fgs_verify.campaign.memo.RecordMemo`, where the validation's
own ``simulate_batch`` then finds them. Nothing here decides a result: a request that does
not match what the validation asks (a case changed shape) only costs its simulation again.
Cases whose entry is in the validation cache, and record comparisons (their synthetic
flights are not campaign runs), are not asked for.
"""

from __future__ import annotations

from pathlib import Path


def validation_requests(project_dir: str | Path, cache_root: str | Path | None = None) -> list:
    """``ScenarioRequest``s of the project's reference validation cases not cached under
    ``cache_root`` (None: ``--no-cache``, all of them). Never raises: a case that does not
    load is left to the validation, which reports it as before."""
    try:
        return _requests(project_dir, cache_root)
    except Exception:
        return []


def _requests(project_dir, cache_root) -> list:
    from ..campaign.engine import ScenarioRequest
    from ..sim.scenario import Scenario
    from ..spec import load_model
    from .cache import cached_entry_path
    from .cases import load_validation_cases

    out = []
    for case in load_validation_cases(project_dir):
        s = case.spec
        if s.reference is None:
            continue
        if cache_root is not None and cached_entry_path(case, project_dir, cache_root).is_file():
            continue
        c = s.configuration
        scenario = Scenario(controller=c.controller, sensors=c.sensors,
                            duration_s=c.duration_s, elevation_deg=c.elevation_deg)
        seeds = [s.monte_carlo.seed + k for k in range(s.monte_carlo.runs)]
        out.append(ScenarioRequest(load_model(s.model, project_dir), scenario, seeds,
                                   label=f"validation {s.id}"))
    return out


__all__ = ["validation_requests"]
