"""The report's credibility table rows, from ``results.json`` ``credibility``."""

from __future__ import annotations

from dataclasses import dataclass

FACTOR_LABELS = (("code_verification", "code verif."), ("validation", "validation"),
                 ("input_pedigree", "input pedigree"), ("results_uncertainty", "uncertainty"),
                 ("results_robustness", "robustness"))


@dataclass(frozen=True)
class CredibilityRow:
    requirement: str
    status: str
    models: str             # "gigabit (12 assumed / 3 identified / 20 paper+datasheet)"
    validation: str         # "VAL-SB-001 pass, ..." or "none"
    scores: list[tuple[str, str, str]]   # label, score text, reason
    note: str


def credibility_rows(results: dict) -> list[CredibilityRow]:
    out = []
    for r in (results.get("credibility") or {}).get("requirements", []):
        models = []
        vals = []
        for m in r["models"]:
            p = m.get("sensitive_parameters")
            if p:
                top = (m.get("sensitive_to") or [])[:3]
                models.append(f"{m['name']} (sensitive to {p['total']} of {p['assessed']} "
                              f"uncertain parameters: {p['assumption']} assumed, "
                              f"{p['identified']} identified, {p['identified_synthetic']} "
                              f"identified from synthetic data, {p['paper'] + p['datasheet']} "
                              f"paper/datasheet" + (f"; most: {', '.join(top)}" if top else "")
                              + ")")
            else:
                p = m["parameters"]
                models.append(f"{m['name']} ({p['assumption']} assumed, {p['identified']} "
                              f"identified, {p['identified_synthetic']} identified from "
                              f"synthetic data, {p['paper'] + p['datasheet']} paper/datasheet; "
                              "sensitivity not computed: all parameters of the sections its "
                              "metric reads)")
            vals += [f"{v['id']} {v['verdict']}" + (" (synthetic)" if v["synthetic_data"]
                                                    else "") for v in m["validation"]]
        scores = [(label, "–" if r["factors"][k]["score"] is None else
                   str(r["factors"][k]["score"]), r["factors"][k]["reason"])
                  for k, label in FACTOR_LABELS]
        out.append(CredibilityRow(r["requirement"], str(r.get("status")),
                                  "; ".join(dict.fromkeys(models)) or "none",
                                  ", ".join(dict.fromkeys(vals)) or "none", scores,
                                  r.get("note", "")))
    return out


__all__ = ["CredibilityRow", "credibility_rows"]
