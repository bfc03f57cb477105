"""A project (and optionally its last results) as one SysML v2 textual package.

Layout (``fgs-verify export sysml FILE.sysml``)::

    package 'PROJECT' {
        private import ScalarValues::*;  private import ISQ::*;  private import SI::*;
        metadata def FgsRequirement / FgsCriterion / FgsCase / FgsResult { ... }
        part def FGS;  part def OTA;  part def Telescope { part fgs : FGS; part ota : OTA; }
        part telescope : Telescope;                                   // the system
        requirement def FgsVerifyRequirement;                          // what every usage is
        requirement <'SCI-WL-01'> 'Weak lensing' : FgsVerifyRequirement { doc /* ... */ }
        requirement <'GB-FGS-010'> 'LOS pointing stability ...' : FgsVerifyRequirement {
            doc /* statement */
            subject fgs : FGS;                                         // by the id's middle word
            @FgsRequirement { method = "analysis"; status = "approved"; ... }
            require constraint <'rpe-both-axes'> {
                doc /* the criterion's description */
                @FgsCriterion { json = "{...}"; }
                attribute pointing_index : AngularMeasureValue;        // the metric
                attribute threshold : AngularMeasureValue = 0.03 [arcsec];
                pointing_index < threshold
            }
        }
        #derivation connection { end #original ::> 'SCI-WL-01'; end #derive ::> 'GB-FGS-010'; }
        verification def <'VC-FGS-010-01'> 'GigaBIT LOS stability ...' {
            doc /* description */  subject telescope : Telescope;  @FgsCase { json = "..."; }
            objective { verify 'GB-FGS-010'; }
        }
        verification 'VC-FGS-010-01 run' : 'VC-FGS-010-01' { @FgsResult { verdict = "pass"; ... } }
    }

Thresholds carry their ISQ type and SI unit (:mod:`.sysml_text`; ``mas`` as arcsec); the
full criterion and case are also kept as JSON in metadata, so that ``import sysml`` gives
them back exactly. Deterministic: the same inputs give the same bytes.
"""

from __future__ import annotations

import json
import math
import re

from ..verify.schema import split_link
from .sysml_text import doc_body, doc_reads_back, name, string, typed_threshold

#: Short names a requirement usage's subject is chosen by: the middle word of its id.
SUBJECTS = {"FGS": ("fgs", "FGS"), "OTA": ("ota", "OTA")}
SYSTEM = ("telescope", "Telescope")
BASE_REQUIREMENT = "FgsVerifyRequirement"

_HEADER = """\
    private import ScalarValues::*;
    private import ISQ::*;
    private import SI::*;

    /* fgs-verify's own fields (read back by `fgs-verify import sysml`). */
    metadata def FgsRequirement {
        attribute kind : String;
        attribute method : String;
        attribute status : String;
        attribute source : String;
        attribute rationale : String;
        attribute notes : String;
        attribute tags : String;
        attribute statement : String;
        attribute attributes : String;
    }
    metadata def FgsCriterion {
        attribute json : String;
    }
    metadata def FgsCase {
        attribute json : String;
    }
    /* The last run's result of a verification case (from results.json). */
    metadata def FgsResult {
        attribute verdict : String;
        attribute 'value' : Real;
        attribute unit : String;
        attribute threshold : String;
        attribute margin : Real;
        attribute margin_percent : Real;
        attribute reason : String;
        attribute results_digest : String;
    }

    part def FGS;
    part def OTA;
    part def Telescope {
        part fgs : FGS;
        part ota : OTA;
    }
    part telescope : Telescope;

    /* Every requirement and science objective of the project is one of these. */
    requirement def FgsVerifyRequirement;
"""


def _compact(data) -> str:
    return json.dumps(data, sort_keys=True, ensure_ascii=False, separators=(",", ":"))


def _doc(text: str, indent: str) -> list[str]:
    if not text.strip():
        return []
    lines = doc_body(text).splitlines() or [""]
    if len(lines) == 1:
        return [f"{indent}doc /* {lines[0]} */"]
    return [f"{indent}doc /*"] + [f"{indent} * {line}".rstrip() for line in lines] \
        + [f"{indent} */"]


def _metadata(kind: str, fields: dict, indent: str) -> list[str]:
    body = [f"{indent}    {name(k)} = {string(v) if isinstance(v, str) else _num(v)};"
            for k, v in fields.items() if v is not None and v != ""]
    return [f"{indent}@{kind} {{"] + body + [f"{indent}}}"] if body else []


def _num(value) -> str:
    """A SysML v2 real literal (``repr`` round-trips; ``1e-05`` is a legal exponent form)."""
    return repr(float(value))


def _subject(rid: str) -> tuple[str, str]:
    words = rid.split("-")
    return next((SUBJECTS[w] for w in words[1:2] if w in SUBJECTS), SYSTEM)


def _metric_name(metric: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]", "_", metric) or "value"


def _criterion(c, indent: str) -> list[str]:
    data = c.model_dump(mode="json", exclude_defaults=True)
    out = [f"{indent}require constraint <{name(c.id)}> {{"]
    out += _doc(getattr(c, "description", "") or "", indent + "    ")
    out += _metadata("FgsCriterion", {"json": _compact(data)}, indent + "    ")
    typed = typed_threshold(data["threshold"])
    metric = _metric_name(c.metric)
    op = {"==": "==", "!=": "!="}.get(c.operator, c.operator)
    if typed is not None:
        out.append(f"{indent}    attribute {metric} : {typed.type};")
        out.append(f"{indent}    attribute threshold : {typed.type} = {typed.expr};")
        out.append(f"{indent}    {metric} {op} threshold")
    out.append(f"{indent}}}")
    return out


def _requirement_block(rid: str, title: str, statement: str, fields: dict, criteria,
                       base: str) -> list[str]:
    i = "        "
    var, part = _subject(rid)
    out = [f"    requirement <{name(rid)}> {name(title)} : {base} {{"]
    out += _doc(statement, i)
    out.append(f"{i}subject {var} : {part};")
    if doc_reads_back(statement) != statement:
        fields = {**fields, "statement": statement}
    out += _metadata("FgsRequirement", fields, i)
    for c in criteria:
        out += _criterion(c, i)
    out.append("    }")
    return out


def _titles(project) -> dict[str, str]:
    """The usage name of each requirement / objective: its title, made unique with its id."""
    items = [(o.id, o.title) for o in project.objectives.values()] + [
        (r.spec.id, r.spec.title) for r in project.requirements.values()]
    counts: dict[str, int] = {}
    for _, title in items:
        counts[title] = counts.get(title, 0) + 1
    return {i: (t if counts[t] == 1 else f"{t} [{i}]") for i, t in items}


def _case_block(c, result: dict | None, digest: str | None, known: set[str]) -> list[str]:
    spec = c.spec
    i = "        "
    data = spec.model_dump(mode="json", exclude_defaults=True)
    out = [f"    verification def <{name(spec.id)}> {name(spec.title)} {{"]
    out += _doc(spec.description, i)
    out.append(f"{i}subject {SYSTEM[0]} : {SYSTEM[1]};")
    out += _metadata("FgsCase", {"json": _compact(data)}, i)
    targets = sorted({split_link(v)[0] for v in spec.verifies} & known)
    if targets:
        out.append(f"{i}objective {{")
        out += [f"{i}    verify {name(t)};" for t in targets]
        out.append(f"{i}}}")
    out.append("    }")
    run = [f"    verification {name(spec.id + ' run')} : {name(spec.id)}"]
    if result is not None:
        fields = {"verdict": result.get("verdict"), "value": result.get("value"),
                  "unit": result.get("unit"),
                  "threshold": (f"{result.get('operator')} {result['threshold_text']}"
                                if result.get("threshold_text") else None),
                  "margin": result.get("margin"), "margin_percent": result.get("margin_pct"),
                  "reason": result.get("reason"), "results_digest": digest}
        fields = {k: v for k, v in fields.items() if v is not None and not (
            isinstance(v, float) and not math.isfinite(v))}
        meta = _metadata("FgsResult", fields, i)
        return out + [""] + ([run[0] + " {"] + meta + ["    }"] if meta else [run[0] + ";"])
    return out + [""] + [run[0] + ";"]


def export_sysml(project, package: str, results: dict | None = None,
                 results_digest: str | None = None) -> str:
    """The SysML v2 text of ``project`` as package ``package`` (see the module docstring)."""
    titles = _titles(project)
    lines = [f"package {name(package)} {{", _HEADER.rstrip("\n"), ""]
    for oid, o in sorted(project.objectives.items()):
        lines += _requirement_block(oid, titles[oid], o.statement or "",
                                    {"kind": "objective"}, [], BASE_REQUIREMENT) + [""]
    for rid, r in sorted(project.requirements.items()):
        s = r.spec
        fields = {"method": s.method, "status": s.status, "source": s.source,
                  "rationale": s.rationale, "notes": s.notes,
                  "tags": _compact(list(s.tags)) if s.tags else None,
                  "attributes": _compact(s.attributes) if s.attributes else None}
        lines += _requirement_block(rid, titles[rid], s.statement, fields, s.criteria,
                                    BASE_REQUIREMENT) + [""]
    parents = [(p, oid) for oid, o in sorted(project.objectives.items()) for p in o.parents]
    parents += [(p, rid) for rid, r in sorted(project.requirements.items())
                for p in r.spec.parents]
    for parent, child in parents:
        lines.append(f"    #derivation connection {{ end #original ::> {name(parent)}; "
                     f"end #derive ::> {name(child)}; }}")
    if parents:
        lines.append("")
    by_case = {c["id"]: c for c in (results or {}).get("cases", []) if isinstance(c, dict)}
    known = set(project.requirements) | set(project.objectives)
    for cid, c in sorted(project.cases.items()):
        lines += _case_block(c, by_case.get(cid), results_digest, known) + [""]
    while lines and lines[-1] == "":
        lines.pop()
    return "\n".join(lines) + "\n}\n"
