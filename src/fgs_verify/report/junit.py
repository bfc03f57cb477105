"""JUnit XML in the xunit2 convention (valid against Jenkins' ``junit-10.xsd``, the schema
pytest's ``junit_family=xunit2`` follows): one testcase per verification case.

* A case that decides a requirement (``role: verdict``): ``fail`` -> ``<failure>``,
  ``error`` -> ``<error>``, ``not_run`` and ``inconclusive`` -> ``<skipped>``; the message
  gives value, threshold and margin (or why there is none, e.g. how many more runs would
  decide an inconclusive case).
* An informative case (another reading of an ambiguous requirement) never counts as a
  failure: when it does not pass it is ``<skipped>`` with a message saying so, so CI shows it
  without turning red for it.

xunit2 has no per-testcase ``<properties>``: each case's details (requirement ids, metric,
value, threshold, margin, seeds) go into its ``<system-out>`` as ``key: value`` lines; the
suite's ``<properties>`` carry the run (package version, git commit) and each requirement's
status. The counts (``failures``, ``errors``, ``skipped``) are those of the elements written.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from .view import fmt, fmt_signed

INFORMATIVE = "[informative: reported, does not decide a requirement] "


def _value_text(c: dict) -> str:
    unit = f" {c['unit']}" if c.get("unit") else ""    # dimensionless: no unit, no gap
    if c.get("value") is None:
        return f"{c['verdict']}: {c.get('reason') or 'no value'}"
    text = f"{c['metric']} = {fmt(c['value'])}{unit} ({c['statistic']})"
    if c.get("threshold") is not None:
        text += (f"; threshold {c['operator']} {fmt(c['threshold'])}{unit} "
                 f"({c['threshold_text']}); margin {fmt_signed(c['margin'])}{unit} "
                 f"({fmt_signed(c['margin_pct'])} %)")
    if c.get("reason"):
        text += f"; {c['reason']}"
    return text


def outcome_element(c: dict) -> tuple[str | None, str]:
    """(``failure`` | ``error`` | ``skipped`` | None for a pass, message) of one case."""
    informative = c.get("role") == "informative"
    verdict = c["verdict"]
    msg = (INFORMATIVE if informative else "") + _value_text(c)
    if verdict == "pass":
        return None, msg
    if informative:
        return "skipped", f"{msg} (verdict {verdict.upper()})"
    if verdict == "fail":
        return "failure", msg
    if verdict == "error":
        return "error", msg
    return "skipped", msg


def _details(c: dict) -> str:
    lines = [f"verdict: {c['verdict']}", f"role: {c.get('role', 'verdict')}",
             f"requirements: {', '.join(c.get('verifies') or []) or 'none'}"]
    for key in ("metric", "unit", "statistic", "operator", "threshold_text"):
        if c.get(key) not in (None, ""):
            lines.append(f"{key}: {c[key]}")
    for key in ("value", "threshold", "margin", "margin_pct"):
        if c.get(key) is not None:
            lines.append(f"{key}: {float(c[key])!r}")
    stats = c.get("statistics")
    if stats:
        lines.append("statistics: " + ", ".join(f"{k}={v}" for k, v in stats.items()))
    if c.get("seeds"):
        lines.append("seeds: " + ",".join(str(s) for s in c["seeds"]))
    if c.get("file"):
        lines.append(f"file: {c['file']}")
    return "\n".join(lines)


def render_junit(results: dict) -> bytes:
    """UTF-8 JUnit XML (xunit2) for the results document."""
    cases = results["cases"]
    outcomes = [outcome_element(c) for c in cases]
    n = {kind: sum(k == kind for k, _ in outcomes) for kind in ("failure", "error", "skipped")}
    root = ET.Element("testsuites", name="fgs-verify", tests=str(len(cases)),
                      failures=str(n["failure"]), errors=str(n["error"]))
    suite = ET.SubElement(root, "testsuite", name="verification", tests=str(len(cases)),
                          failures=str(n["failure"]), errors=str(n["error"]),
                          skipped=str(n["skipped"]),
                          timestamp=results.get("generated_at", ""))
    prov = results.get("provenance", {})
    props = ET.SubElement(suite, "properties")
    ET.SubElement(props, "property", name="package_version",
                  value=str(prov.get("package_version", "")))
    ET.SubElement(props, "property", name="git_commit",
                  value=str(prov.get("git", {}).get("commit", "unknown")))
    for r in results.get("requirements", []):
        ET.SubElement(props, "property", name=f"requirement {r['id']}", value=r["status"])
    for c, (kind, msg) in zip(cases, outcomes, strict=True):
        tc = ET.SubElement(suite, "testcase", name=f"{c['id']}: {c['title']}",
                           classname="fgs_verify." + ".".join(c["verifies"] or ["unlinked"]))
        if kind == "failure":
            ET.SubElement(tc, "failure", message=msg, type="RequirementNotMet").text = msg
        elif kind == "error":
            ET.SubElement(tc, "error", message=msg, type="CaseError").text = msg
        elif kind == "skipped":
            ET.SubElement(tc, "skipped", message=msg)
        ET.SubElement(tc, "system-out").text = f"{msg}\n{_details(c)}"
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"
