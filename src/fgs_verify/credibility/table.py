"""The credibility table: per requirement, the model(s) its verdict rests on, their input
pedigree, the validation cases covering them and a NASA-STD-7009A-style score per factor
(0-4), each computed from the results document and the project, with its reason.

Factors (NASA-STD-7009A Credibility Assessment Scale; the last three are statements by
people and are left "not assessed", never invented):

* ``code_verification``: oracle test modules beside the code (tests/ of the checkout)
  covering the packages the verdict uses: 3 when present (they are not re-run here), 0
  when the installation has no test suite;
* ``validation``: the model's ``role: verdict`` validation cases: 4 passing against
  measured data with the input uncertainty assessed, 3 passing against measured data or a
  published figure, 1 passing against synthetic data only (never evidence of the real
  system), 0 failing, inconclusive or none;
* ``input_pedigree``: round(4 (identified from measured data + paper + datasheet) / all)
  over the parameters the result is sensitive to: for a simulated result of a model with an
  ``uncertainty:`` section, the uncertain parameters whose one-sigma step moves the residual
  std by at least :data:`~.sensitivity.SENSITIVE_RELATIVE_CHANGE` (computed,
  :mod:`.sensitivity`); otherwise (optics, or no uncertainty section) every parameter of
  the model sections its metric reads, and the reason says so;
* ``results_uncertainty``: 3 confidence-bounded Monte Carlo verdict, 2 several runs, 1 an
  uncertainty stated, 0 a single deterministic value;
* ``results_robustness``: 2 when informative cases test other readings of the same
  requirement, else 0.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from ..spec.pedigree import identified_sources
from .pedigree import pedigree_counts
from .sensitivity import METHOD, SENSITIVE_RELATIVE_CHANGE

PEOPLE_FACTORS = ("use_history", "management", "people_qualifications")
#: Model sections a metric reads: simulation metrics (per sensor mode) and optics metrics.
SIM_SECTIONS = ("fsm", "los", "disturbance", "control")
OPTICS_SECTIONS = ("telescope",)
#: Test-module name prefixes that cover each kind of verdict.
TEST_PREFIXES = {"simulation": ("test_plant", "test_sim", "test_disturbance", "test_sensors",
                                "test_control", "test_estimation", "test_pointing",
                                "test_identify"),
                 "optics": ("test_optics",)}


def _sections(case: dict, spec) -> tuple[str, ...]:
    if not case.get("seeds"):
        return OPTICS_SECTIONS
    sensors = (case.get("scenario") or {}).get("sensors") or spec.control.default_sensors
    extra = () if sensors == "ideal" else ("sensors.fsc",) if sensors == "fsc" else (
        "sensors.fsc", "sensors.gyro")
    return SIM_SECTIONS + extra


@lru_cache(maxsize=16)
def _tests(root: Path, kind: str) -> tuple[str, ...]:
    for folder in (root / "tests", Path(__file__).resolve().parents[3] / "tests"):
        if folder.is_dir():
            return tuple(sorted(p.name for p in folder.glob("test_*.py")
                                if p.name.startswith(TEST_PREFIXES[kind])))
    return ()


def _validation_score(cases: list[dict]) -> tuple[int, str]:
    verdict = [c for c in cases if c.get("role") == "verdict"]
    if not verdict:
        return 0, "no validation case covers this model"
    passing = [c for c in verdict if c["verdict"] == "pass"]
    if len(passing) < len(verdict):
        bad = ", ".join(f"{c['id']} {c['verdict']}" for c in verdict if c["verdict"] != "pass")
        return 0, f"validation not passed: {bad}"
    measured = [c for c in passing if not c.get("synthetic_data")]
    if not measured:
        return 1, "passes against synthetic data only (not evidence of the real system)"
    assessed = [c for c in measured if c.get("data") and all(
        "u_input not assessed" not in " ".join(m.get("notes", [])) for m in c["metrics"])]
    if assessed:
        ids = ", ".join(c["id"] for c in assessed)
        return 4, f"passes against measured data with input uncertainty ({ids})"
    return 3, (f"passes ({', '.join(c['id'] for c in measured)}); input uncertainty not "
               "assessed")


def _model_of(project, case: dict):
    mf = case.get("model_file")
    for path, loaded in project.models.items():
        p = Path(path)
        if mf and (str(p) == mf or p.resolve() == (Path(project.root) / mf).resolve()):
            return p, getattr(loaded, "spec", loaded)
    return None, None


def credibility_section(results: dict, project, validation_cases: list[dict], *,
                        cache=None) -> dict:
    """The ``credibility`` section of ``results.json`` (module docstring); ``cache``: the
    run's result cache (the sensitivity runs are cached by run key)."""
    from .sensitivity import model_sensitivity, reference_scenario, sensitive_counts

    root = Path(project.root)
    memo: dict = {}
    counted: dict[tuple, tuple[dict, list]] = {}
    tables: dict[str, list[dict]] = {}

    def sensitivity_of(path, case):
        loaded = project.models.get(str(path)) if path is not None else None
        spec = getattr(loaded, "spec", None)
        if spec is None or not spec.uncertainty or not hasattr(loaded, "document"):
            return None
        sc = reference_scenario(case, spec)
        if sc is None:
            return None
        key = (str(path), sc.controller, sc.sensors)
        if key not in memo:
            memo[key] = model_sensitivity(loaded, sc, cache=cache)
        return memo[key]

    cases = {c["id"]: c for c in results.get("cases", [])}
    rows = []
    sources: dict[str, list[dict]] = {}
    for req in results.get("requirements", []):
        rcases = [cases[c] for c in req.get("cases", []) if c in cases]
        verdict_cases = [c for c in rcases if c.get("role") == "verdict"] or rcases
        models = []
        kinds = set()
        for c in verdict_cases:
            path, spec = _model_of(project, c)
            if spec is None:
                continue
            kinds.add("simulation" if c.get("seeds") else "optics")
            sections = _sections(c, spec)
            ckey = (str(path), sections)   # the same model and sections: the same counts
            if ckey not in counted:   # (issue 25: recounted per requirement, 2.2 s at 248)
                counted[ckey] = (pedigree_counts(spec, sections), identified_sources(spec))
            counts, srcs = counted[ckey]
            sources[spec.name] = srcs
            sens = sensitivity_of(path, c)
            if sens and sens not in tables.setdefault(spec.name, []):
                tables[spec.name].append(sens)
            vals = [v for v in validation_cases
                    if v["model"] == spec.name or Path(v["model_file"]).resolve() == path.resolve()]
            models.append({"name": spec.name, "file": c.get("model_file"), "case": c["id"],
                           "sections": list(sections), "parameters": counts,
                           "identified_sources": srcs,
                           "validation": [{"id": v["id"], "role": v["role"],
                                           "verdict": v["verdict"],
                                           "synthetic_data": v.get("synthetic_data", False)}
                                          for v in vals],
                           "sensitivity_scenario": sens["scenario"] if sens else None,
                           "sensitive_to": ([r["path"] for r in sens["parameters"]
                                             if r["sensitive"]] if sens else None),
                           "sensitive_parameters": (sensitive_counts(sens) if sens and
                                                    "error" not in sens else None),
                           "_vals": vals})
        rows.append(_row(req, rcases, models, kinds, root))
    for m in (m for r in rows for m in r["models"]):
        m.pop("_vals", None)
    return {"requirements": rows, "identified_sources": sources,
            "sensitivity": {"method": METHOD, "threshold": SENSITIVE_RELATIVE_CHANGE,
                            "config": "fgs_verify.credibility.sensitivity."
                                      "SENSITIVE_RELATIVE_CHANGE", "models": tables},
            "factors": ["code_verification", "validation", "input_pedigree",
                        "results_uncertainty", "results_robustness", *PEOPLE_FACTORS],
            "scale": "0-4 (NASA-STD-7009A CAS); computed, see fgs_verify.credibility.table"}


def _pedigree_factor(models: list[dict]) -> dict:
    """The input-pedigree score over the parameters the result is sensitive to (computed
    for simulated results of models with an uncertainty section; for the others every
    parameter of the model sections the metric reads; the reason says which)."""
    keys = ("paper", "datasheet", "assumption", "identified", "identified_synthetic")
    tot = dict.fromkeys(keys, 0)
    parts = []
    seen_sens: set = set()
    seen_sections: set = set()
    assessed = sensitive = 0
    for m in models:
        sp = m.get("sensitive_parameters")
        if sp:
            key = (m["name"], m.get("sensitivity_scenario"))
            if key in seen_sens:
                continue
            seen_sens.add(key)
            assessed += sp["assessed"]
            sensitive += sp["total"]
            for k in keys:
                tot[k] += sp[k]
        else:
            key = (m["name"], tuple(m["sections"]))
            if key in seen_sections:
                continue
            seen_sections.add(key)
            for k in keys:
                tot[k] += m["parameters"][k]
            parts.append(f"all {m['parameters']['total']} parameters of {m['name']}'s "
                         f"sections {', '.join(m['sections'])} (sensitivity not computed: "
                         + ("not a simulation)" if m["sections"] == ["telescope"] else
                            "no uncertainty section)"))
    if seen_sens:
        parts.insert(0, f"sensitive to {sensitive} of {assessed} uncertain parameters "
                        f"(one-sigma steps, >= {SENSITIVE_RELATIVE_CHANGE:g} relative change)")
    total = sum(tot.values())
    if total == 0:
        return {"score": 4, "reason": "; ".join(parts) + ": no parameter moves the result"}
    good = tot["identified"] + tot["paper"] + tot["datasheet"]
    return {"score": round(4 * good / total), "reason":
            "; ".join(parts) + f": {tot['identified']} identified (measured), "
            f"{tot['identified_synthetic']} identified from synthetic data, "
            f"{tot['paper']} paper, {tot['datasheet']} datasheet, {tot['assumption']} assumed"}


def _row(req: dict, rcases: list[dict], models: list[dict], kinds: set, root: Path) -> dict:
    f: dict[str, dict] = {}
    tests = sorted({t for k in kinds for t in _tests(root, k)})
    f["code_verification"] = ({"score": 3, "reason": f"{len(tests)} oracle test modules "
                                                     "(not re-run by this command)"}
                              if tests else {"score": 0, "reason": "no test suite found "
                                                                   "beside the installation"})
    if models:
        scores = [_validation_score(m["_vals"]) for m in models]
        s, why = min(scores)
        f["validation"] = {"score": s, "reason": why}
        f["input_pedigree"] = _pedigree_factor(models)
    else:
        f["validation"] = {"score": 0, "reason": "no model (not verified by a case)"}
        f["input_pedigree"] = {"score": 0, "reason": "no model"}
    verdict_cases = [c for c in rcases if c.get("role") == "verdict"]
    if any(c.get("statistics") for c in verdict_cases):
        f["results_uncertainty"] = {"score": 3, "reason": "confidence-bounded Monte Carlo"}
    elif any(len(c.get("seeds") or []) > 1 for c in verdict_cases):
        f["results_uncertainty"] = {"score": 2, "reason": "several Monte Carlo runs"}
    elif any(c.get("uncertainty") for c in verdict_cases):
        f["results_uncertainty"] = {"score": 1, "reason": "an uncertainty is stated"}
    else:
        f["results_uncertainty"] = {"score": 0, "reason": "a single deterministic value"}
    informative = [c["id"] for c in rcases if c.get("role") == "informative"]
    f["results_robustness"] = ({"score": 2, "reason": "other readings tested: "
                                                      + ", ".join(informative)}
                               if informative else {"score": 0, "reason": "no other reading "
                                                                          "or sensitivity case"})
    for k in PEOPLE_FACTORS:
        f[k] = {"score": None, "reason": "not assessed (a statement by people)"}
    note = ""
    if f["validation"]["score"] <= 1:
        note = ("the model this verdict rests on has no passing validation against measured "
                "data")
    return {"requirement": req["id"], "status": req.get("status"), "models": models,
            "factors": f, "note": note}


__all__ = ["credibility_section"]
