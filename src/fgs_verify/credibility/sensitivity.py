"""Which uncertain parameters a requirement's result is sensitive to (one at a time).

For a model with an ``uncertainty:`` section (:mod:`fgs_verify.spec.uncertainty`) and a
requirement verified by simulation, each uncertain parameter ``p`` is moved from its nominal
value by one standard-deviation equivalent of its own distribution,
``delta = (q(84.13 %) - q(15.87 %)) / 2`` (its inverse CDF: exactly sigma for a normal, the
interval's sigma for an identified one), and the closed loop is simulated again with the
same seed (common random numbers: the same jitter, frames and gyro draws). The result's
*sensitivity* to ``p`` is the relative change of the residual std over the exposure window
(the quantity every simulated pointing verdict reads), the larger of the two axes::

    s_p = max_axis |M(p + delta) - M(p)| / M(p)

and the result is *sensitive* to ``p`` when ``s_p >= SENSITIVE_RELATIVE_CHANGE``. A
parameter whose step leaves its validated range is stepped down instead.

The runs: the reference scenario of the model's simulation verdict cases (the first case's
controller and sensors; the model's default elevation; its settling time plus at most
:data:`MAX_WINDOW_S` of exposure), one seed, ``1 + n_parameters`` runs through the campaign
engine and its result cache: keyed by run key like every run, so a rerun with nothing
changed reads them (~ms) and only a changed model or code simulates them again.
"""

from __future__ import annotations

import math
from typing import Any

#: |relative change of the residual std| per one-sigma step of a parameter at or above which
#: a result counts as sensitive to it (2 %: well above the common-random-number noise of
#: the finite difference, ~1e-4, and below what a margin is usually quoted to).
SENSITIVE_RELATIVE_CHANGE = 0.02
#: Longest exposure window the sensitivity runs simulate after the settling time, s.
MAX_WINDOW_S = 100.0
#: The seed of the sensitivity runs (one realisation, common to every step).
SEED = 0
#: The standard normal CDF at -1 and +1: the quantiles of a one-sigma step.
Q_LO, Q_HI = 0.15865525393145707, 0.8413447460685429
METHOD = ("one-at-a-time finite difference on the closed-loop simulation: each uncertain "
          "parameter (the model's uncertainty section) stepped by one sigma of its own "
          "distribution ((q84.13 - q15.87) / 2), same seed; sensitivity = the largest "
          "per-axis relative change of the residual std over the exposure window; "
          f"sensitive when >= {SENSITIVE_RELATIVE_CHANGE:g}")


def reference_scenario(case: dict, spec):
    """The :class:`~fgs_verify.sim.scenario.Scenario` of the sensitivity runs for a
    simulation case's results entry (module docstring), or None (not a simulation)."""
    from ..sim.scenario import Scenario

    sc = case.get("scenario") or {}
    if not case.get("seeds") or not sc.get("controller"):
        return None
    settle = float(spec.control.settle_s)
    duration = min(float(sc.get("duration_s") or settle + MAX_WINDOW_S),
                   settle + MAX_WINDOW_S)
    return Scenario(controller=sc["controller"],
                    sensors=sc.get("sensors") or spec.control.default_sensors,
                    duration_s=duration)


def _stepped(loaded, param, spec) -> tuple[Any, float, float] | None:
    """(the model with ``param`` stepped, nominal, step) or None when the step is zero."""
    from ..spec.model import ModelSpec
    from ..spec.overrides import Override, override_data
    from ..spec.uncertainty import value_at_path
    from ..spec.validation import validate_document
    from ..spec.yaml_source import YamlDocument

    # the python form: an inactive optional entry (weight 0) is left out of the JSON form
    nominal = float(value_at_path(spec.model_dump(mode="python"), param.key_path))
    delta = 0.5 * (param.value_at(Q_HI, nominal) - param.value_at(Q_LO, nominal))
    if not (math.isfinite(delta) and delta > 0.0):
        return None
    for step in (delta, -delta):
        data = override_data(loaded.document.data, [Override(param.key_path, nominal + step)])
        try:
            return (validate_document(YamlDocument(path=str(loaded.path), data=data),
                                      ModelSpec), nominal, step)
        except Exception:      # out of the field's validated range: step the other way
            continue
    return None


def model_sensitivity(loaded, scenario, *, cache=None, executor=None) -> dict | None:
    """The sensitivities of ``loaded``'s residual std in ``scenario`` to each of its
    uncertain parameters (module docstring), or None when the model has no uncertainty
    section. ``cache``: the run's ``ResultCache`` (the runs are cached by run key)."""
    from ..campaign.engine import ScenarioRequest, run_scenarios

    spec = loaded.spec
    params = list(spec.uncertainty.parameters) if spec.uncertainty else []
    if not params:
        return None
    steps = [(p, _stepped(loaded, p, spec)) for p in params]
    models = [loaded] + [s[0] for _, s in steps if s is not None]
    res = run_scenarios([ScenarioRequest(m, scenario, [SEED]) for m in models],
                        executor=executor, cache=cache)
    outcomes = res.outcomes
    if outcomes[0].status != "ok":
        return {"method": METHOD, "error": outcomes[0].reason, "parameters": []}
    base = outcomes[0].records[SEED].metrics
    rows = []
    k = 1
    for p, s in steps:
        row = {"path": p.path, "pedigree": spec.pedigree.of(p.path).pedigree,
               "synthetic": bool(spec.pedigree.of(p.path).synthetic)}
        if s is None:
            row.update(step=0.0, sensitivity=0.0, sensitive=False,
                       note="zero-width distribution")
            rows.append(row)
            continue
        _, nominal, step = s
        out = outcomes[k]
        k += 1
        if out.status != "ok":
            row.update(nominal=nominal, step=step, sensitivity=None, sensitive=True,
                       note=f"the stepped model did not simulate ({out.reason}): counted as "
                            "sensitive")
            rows.append(row)
            continue
        m = out.records[SEED].metrics
        rel = max(abs(m[f"residual_std_mas_{a}"] - base[f"residual_std_mas_{a}"])
                  / base[f"residual_std_mas_{a}"] for a in "xy")
        row.update(nominal=nominal, step=step, sensitivity=float(rel),
                   sensitive=bool(rel >= SENSITIVE_RELATIVE_CHANGE))
        rows.append(row)
    rows.sort(key=lambda r: -(r["sensitivity"] if r["sensitivity"] is not None else math.inf))
    return {"method": METHOD, "threshold": SENSITIVE_RELATIVE_CHANGE, "seed": SEED,
            "scenario": scenario.label(), "duration_s": scenario.duration_s,
            "metric": "residual_std_mas (exposure window), largest axis change",
            "parameters": rows}


def sensitive_counts(sens: dict) -> dict:
    """Pedigree counts over the parameters ``sens`` marks sensitive (the table's counts)."""
    kinds = ("paper", "datasheet", "assumption", "identified", "identified_synthetic")
    out = dict.fromkeys(kinds, 0)
    for r in sens["parameters"]:
        if r["sensitive"]:
            kind = r["pedigree"]
            if kind == "identified" and r.get("synthetic"):
                kind = "identified_synthetic"
            out[kind] = out.get(kind, 0) + 1
    out["total"] = sum(out.values())
    out["assessed"] = len(sens["parameters"])
    return out


__all__ = ["MAX_WINDOW_S", "METHOD", "SENSITIVE_RELATIVE_CHANGE", "model_sensitivity",
           "reference_scenario", "sensitive_counts"]
