"""JUnit XML (xunit2 style): one testcase per verification case.

``fail`` -> ``<failure>``, ``error`` -> ``<error>``, ``not_run`` and ``inconclusive`` ->
``<skipped>``, each with value, threshold and margin in the message; ``<properties>`` carry
the requirement ids, role, metric, value, threshold, margin and seeds, so CI servers (GitLab,
Jenkins, GitHub) show them. Informative cases keep their verdict; their message says they do
not decide the requirement.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from .view import fmt, fmt_signed


def _message(c: dict) -> str:
    prefix = ("[informative: reported, does not decide the requirement] "
              if c.get("role") == "informative" else "")
    return prefix + _value_text(c)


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


def render_junit(results: dict) -> bytes:
    """UTF-8 JUnit XML for the results document."""
    cases = results["cases"]
    n = {v: sum(c["verdict"] == v for c in cases) for v in
         ("fail", "error", "not_run", "inconclusive")}
    root = ET.Element("testsuites", name="fgs-verify", tests=str(len(cases)),
                      failures=str(n["fail"]), errors=str(n["error"]),
                      skipped=str(n["not_run"] + n["inconclusive"]))
    suite = ET.SubElement(root, "testsuite", name="verification", tests=str(len(cases)),
                          failures=str(n["fail"]), errors=str(n["error"]),
                          skipped=str(n["not_run"] + n["inconclusive"]),
                          timestamp=results.get("generated_at", ""))
    for c in cases:
        tc = ET.SubElement(suite, "testcase", name=f"{c['id']}: {c['title']}",
                           classname="fgs_verify." + ".".join(c["verifies"] or ["unlinked"]),
                           file=c.get("file") or "")
        props = ET.SubElement(tc, "properties")
        for rid in c["verifies"]:
            ET.SubElement(props, "property", name="requirement", value=rid)
        for key in ("role", "metric", "unit", "statistic", "verdict", "operator",
                    "threshold_text"):
            if c.get(key) is not None:
                ET.SubElement(props, "property", name=key, value=str(c[key]))
        for key in ("value", "threshold", "margin", "margin_pct"):
            if c.get(key) is not None:
                ET.SubElement(props, "property", name=key, value=repr(float(c[key])))
        if c.get("seeds"):
            ET.SubElement(props, "property", name="seeds",
                          value=",".join(str(s) for s in c["seeds"]))
        msg = _message(c)
        if c["verdict"] == "fail":
            ET.SubElement(tc, "failure", message=msg, type="RequirementNotMet").text = msg
        elif c["verdict"] == "error":
            ET.SubElement(tc, "error", message=msg, type="CaseError").text = msg
        elif c["verdict"] in ("not_run", "inconclusive"):
            ET.SubElement(tc, "skipped", message=msg)
        ET.SubElement(tc, "system-out").text = msg
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"
