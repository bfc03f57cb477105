"""What changed between two results documents (``fgs-verify diff BASE NEW``).

:func:`diff_results` returns a JSON-able dict:

* ``requirements``: ``changed`` (status base -> new, ``regressed`` when it was ``verified``
  and is not now), ``added``, ``removed`` (the NEW run's project no longer has it: not a
  regression), ``not_run`` (the project still has it but NEW did not run it, e.g.
  ``--only``: ``why`` "not run (--only)"; ``regressed`` when it was ``verified``);
* ``cases``: ``changed`` (verdict, value, binding margin and its delta, in the case's unit;
  margin % points), ``added``, ``removed``, ``not_run``;
* ``inputs``: the input files that differ, with the changed fields when both documents
  recorded contents (``inputs`` section), else by file digest (``provenance.files``);
  ``code``: a simulation code / environment change; ``options``: run options that differ;
* ``regressions`` (requirement ids) and ``exit_code`` (1 when any requirement regressed).

:func:`format_text` and :func:`format_markdown` render it; the markdown (a heading and
pipe tables) fits a CI job summary or a pull-request comment.
"""

from __future__ import annotations

from ..campaign.fingerprint import identity_mismatch
from .document import ResultsDocument
from .status import input_changes


def _by_id(items) -> dict:
    return {i.id: i for i in items}


def project_ids(doc: ResultsDocument, kind: str) -> set[str] | None:
    """Ids of the ``kind`` ("requirement" | "case") files the project held when ``doc`` was
    made (its ``inputs``; else its ``provenance.files``, file name = id); None when the
    document records neither."""
    if doc.inputs:
        return {e.content["id"] for e in doc.inputs.values()
                if e.kind == kind and isinstance(e.content, dict)
                and isinstance(e.content.get("id"), str)}
    folder = {"requirement": "requirements/", "case": "verification/"}[kind]
    files = doc.provenance.files
    if not files:
        return None
    return {p[len(folder):-len(".yaml")] for p in files
            if p.startswith(folder) and p.endswith(".yaml") and "/_" not in "/" + p[len(folder):]}


def _missing(base_items: dict, new: ResultsDocument, kind: str
             ) -> tuple[list[str], list[str]]:
    """Ids in BASE but not in NEW, split into (not run: the project still has them,
    removed: it no longer does, or NEW does not say)."""
    gone = sorted(set(base_items) - set(_by_id(getattr(new, kind + "s"))))
    held = project_ids(new, kind)
    if held is None:
        return [], gone
    return [i for i in gone if i in held], [i for i in gone if i not in held]


def not_run_reason(new: ResultsDocument) -> str:
    """How the diff names what NEW did not run although its project has it."""
    return "not run (--only)" if new.provenance.options.get("only") else "not run"


def _requirements(base: ResultsDocument, new: ResultsDocument) -> dict:
    b, n = _by_id(base.requirements), _by_id(new.requirements)
    changed = []
    for rid in sorted(set(b) & set(n)):
        if b[rid].status != n[rid].status:
            changed.append({"id": rid, "title": n[rid].title,
                            "base": b[rid].status, "new": n[rid].status,
                            "regressed": b[rid].status == "verified"})
    not_run, removed = _missing(b, new, "requirement")
    # a verified requirement the project still has but NEW did not run is not shown
    # verified any more: a regression (a removed one is not)
    return {"changed": changed,
            "added": [{"id": i, "status": n[i].status} for i in sorted(set(n) - set(b))],
            "removed": [{"id": i, "status": b[i].status} for i in removed],
            "not_run": [{"id": i, "status": b[i].status, "why": not_run_reason(new),
                         "regressed": b[i].status == "verified"} for i in not_run]}


def _delta(new: float | None, base: float | None) -> float | None:
    return new - base if new is not None and base is not None else None


def _cases(base: ResultsDocument, new: ResultsDocument) -> dict:
    b, n = _by_id(base.cases), _by_id(new.cases)
    changed = []
    for cid in sorted(set(b) & set(n)):
        x, y = b[cid], n[cid]
        if (x.verdict, x.value, x.margin, x.margin_pct) == (y.verdict, y.value, y.margin,
                                                             y.margin_pct):
            continue
        changed.append({"id": cid, "unit": y.unit, "base_verdict": x.verdict,
                        "new_verdict": y.verdict, "base_value": x.value,
                        "new_value": y.value, "base_margin": x.margin, "new_margin": y.margin,
                        "margin_delta": _delta(y.margin, x.margin),
                        "margin_pct_delta": _delta(y.margin_pct, x.margin_pct)})
    not_run, removed = _missing(b, new, "case")
    return {"changed": changed,
            "added": [{"id": i, "verdict": n[i].verdict} for i in sorted(set(n) - set(b))],
            "removed": [{"id": i, "verdict": b[i].verdict} for i in removed],
            "not_run": [{"id": i, "verdict": b[i].verdict, "why": not_run_reason(new)}
                        for i in not_run]}


def _inputs(base: ResultsDocument, new: ResultsDocument) -> list[dict]:
    if base.inputs and new.inputs:
        return [{"path": path, "fields": [c.field for c in cs]}
                for path, cs in input_changes(base.inputs, new.inputs).items()]
    fb, fn = base.provenance.files, new.provenance.files
    out = []
    for path in sorted(set(fb) | set(fn)):
        if fb.get(path) != fn.get(path):
            what = "added" if path not in fb else "removed" if path not in fn else "content"
            out.append({"path": path, "fields": [what]})
    return out


def diff_results(base: ResultsDocument, new: ResultsDocument) -> dict:
    """See the module docstring. Both documents come validated
    (:func:`fgs_verify.trace.reading.load_results`), so nothing here guesses at a shape."""
    reqs = _requirements(base, new)
    pb, pn = base.provenance, new.provenance
    cb, cn = pb.simulation_code.model_dump(), pn.simulation_code.model_dump()
    ob, on = pb.options, pn.options
    regressions = sorted(r["id"] for r in reqs["changed"] + reqs["not_run"] if r["regressed"])
    return {
        "base": {"generated_at": base.generated_at, "commit": pb.git.commit},
        "new": {"generated_at": new.generated_at, "commit": pn.git.commit},
        "requirements": reqs, "cases": _cases(base, new), "inputs": _inputs(base, new),
        "code": identity_mismatch(cb, cn),
        "options": {k: {"base": ob.get(k), "new": on.get(k)}
                    for k in sorted(set(ob) | set(on)) if ob.get(k) != on.get(k)},
        "regressions": regressions, "exit_code": 1 if regressions else 0,
    }


def _g(x) -> str:
    return "—" if x is None else f"{x:.4g}" if isinstance(x, float) else str(x)


def _signed(x) -> str:
    return "—" if x is None else f"{x:+.4g}"


def _headline(d: dict) -> str:
    n = len(d["regressions"])
    if n:
        return f"{n} requirement(s) regressed: {', '.join(d['regressions'])}"
    if any(d["requirements"].get(k) or d["cases"].get(k)
           for k in ("changed", "added", "removed", "not_run")):
        return "no regression"
    return "no requirement or case changed"


def format_text(d: dict, base_name: str, new_name: str) -> str:
    """Plain text for a terminal."""
    lines = [f"fgs-verify diff {base_name} -> {new_name}: {_headline(d)}"]
    r = d["requirements"]
    for ch in r["changed"]:
        tag = "REGRESSED" if ch["regressed"] else "changed"
        lines.append(f"  {tag:<10} {ch['id']:<14} {ch['base']} -> {ch['new']}")
    lines += [f"  {'added':<10} {a['id']:<14} {a['status']}" for a in r["added"]]
    lines += [f"  {'removed':<10} {a['id']:<14} (was {a['status']}; no longer in the project)"
              for a in r["removed"]]
    lines += [f"  {'REGRESSED' if a['regressed'] else 'not run':<10} {a['id']:<14} "
              f"{a['status']} -> {a['why']}" for a in r.get("not_run", [])]
    c = d["cases"]
    if c["changed"] or c["added"] or c["removed"] or c.get("not_run"):
        lines.append("cases:")
    for ch in c["changed"]:
        unit = f" {ch['unit']}" if ch["unit"] else ""
        lines.append(f"  {ch['id']:<16} {ch['base_verdict']} -> {ch['new_verdict']}   value "
                     f"{_g(ch['base_value'])} -> {_g(ch['new_value'])}{unit}   margin "
                     f"{_signed(ch['base_margin'])} -> {_signed(ch['new_margin'])}{unit} "
                     f"(delta {_signed(ch['margin_delta'])}{unit})")
    lines += [f"  {a['id']:<16} added ({a['verdict']})" for a in c["added"]]
    lines += [f"  {a['id']:<16} removed (was {a['verdict']})" for a in c["removed"]]
    lines += [f"  {a['id']:<16} {a['why']} (was {a['verdict']})" for a in c.get("not_run", [])]
    if d["inputs"] or d["code"] or d["options"]:
        lines.append("inputs changed:")
    lines += [f"  {i['path']}: {', '.join(i['fields'])}" for i in d["inputs"]]
    if d["code"]:
        lines.append(f"  simulation code / environment: {d['code']}")
    lines += [f"  option {k}: {v['base']!r} -> {v['new']!r}" for k, v in d["options"].items()]
    return "\n".join(lines)


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _table(head: list[str], rows: list[list]) -> list[str]:
    out = ["| " + " | ".join(head) + " |", "|" + "|".join(" --- " for _ in head) + "|"]
    out += ["| " + " | ".join(_cell(x) for x in row) + " |" for row in rows]
    return out + [""]


def format_markdown(d: dict, base_name: str, new_name: str) -> str:
    """GitHub-flavoured markdown: a heading, then pipe tables."""
    lines = [f"### fgs-verify diff: {_headline(d)}", "",
             f"`{base_name}` → `{new_name}`", ""]
    r = d["requirements"]
    rows = [[ch["id"], ch["base"], ch["new"], "**regressed**" if ch["regressed"] else "changed"]
            for ch in r["changed"]]
    rows += [[a["id"], "—", a["status"], "added"] for a in r["added"]]
    rows += [[a["id"], a["status"], "—", "removed"] for a in r["removed"]]
    rows += [[a["id"], a["status"], a["why"], "**regressed**" if a["regressed"] else "not run"]
             for a in r.get("not_run", [])]
    if rows:
        lines += _table(["Requirement", "Base", "New", "Change"], rows)
    c = d["cases"]
    rows = [[ch["id"], ch["base_verdict"], ch["new_verdict"],
             f"{_g(ch['base_value'])} → {_g(ch['new_value'])} {ch['unit']}".strip(),
             f"{_signed(ch['margin_delta'])} {ch['unit']}".strip(),
             _signed(ch["margin_pct_delta"])] for ch in c["changed"]]
    rows += [[a["id"], "—", a["verdict"], "added", "—", "—"] for a in c["added"]]
    rows += [[a["id"], a["verdict"], "—", "removed", "—", "—"] for a in c["removed"]]
    rows += [[a["id"], a["verdict"], a["why"], "—", "—", "—"] for a in c.get("not_run", [])]
    if rows:
        lines += _table(["Case", "Base verdict", "New verdict", "Value", "Margin Δ",
                         "Margin Δ (% points)"], rows)
    rows = [[f"`{i['path']}`", ", ".join(f"`{f}`" for f in i["fields"])] for i in d["inputs"]]
    if d["code"]:
        rows.append(["simulation code / environment", _cell(d["code"])])
    rows += [[f"option `{k}`", f"{v['base']!r} → {v['new']!r}"] for k, v in d["options"].items()]
    if rows:
        lines += ["**Inputs changed**", ""] + _table(["Input", "Changed"], rows)
    return "\n".join(lines).rstrip() + "\n"
