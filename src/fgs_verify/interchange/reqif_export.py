"""A project (and optionally its results) as an OMG ReqIF 1.2 document.

Layout (names from the ReqIF Implementation Guide where it has one):

* SPEC-OBJECT-TYPE ``fgs-verify requirement`` (science objectives, requirements and the
  chapter headings): ``ReqIF.ForeignID`` (id), ``ReqIF.Name`` (title), ``ReqIF.Text``
  (statement, XHTML), ``ReqIF.ChapterName`` (headings only), and ``fgs.Kind``
  (objective | requirement), ``fgs.Rationale`` / ``fgs.Notes`` (XHTML), ``fgs.Source``,
  ``fgs.Method``, ``fgs.SpecStatus``, ``fgs.Tags`` (enumerations), ``fgs.Criteria`` (the
  criteria as compact JSON, read back by the import), every entry of ``attributes`` under
  its own name; with results ``fgs.VerificationStatus``, ``fgs.Verdicts`` (per criterion:
  status, cases, values, margins) and ``fgs.ResultsDigest`` (sha256 of results.json).
* SPEC-OBJECT-TYPE ``fgs-verify verification case``: ``ReqIF.ForeignID``, ``ReqIF.Name``,
  ``ReqIF.Text`` (description), ``fgs.Verifies``, ``fgs.Role``, ``fgs.Metric``,
  ``fgs.Statistic``, ``fgs.Scenario`` (JSON), ``fgs.Assumptions``, ``fgs.Tags``; with results
  ``fgs.Verdict``, ``fgs.Value``, ``fgs.Unit``, ``fgs.Threshold``, ``fgs.Margin``,
  ``fgs.MarginPercent``, ``fgs.Reason``, ``fgs.ResultsDigest``.
* SPEC-RELATIONs ``fgs-verify parent`` (source = child, target = parent) and
  ``fgs-verify verified by`` (source = requirement, target = case).
* One SPECIFICATION: objectives under the heading "Science objectives", each requirement
  under its first parent, each case under the first requirement it verifies; headings
  collect the rest.

Identifiers derive from the ids (:mod:`.reqif_build`); every LAST-CHANGE and the header's
CREATION-TIME is one timestamp (:func:`export_timestamp`), so the same inputs give a
byte-identical file.
"""

from __future__ import annotations

import datetime as _dt
import os
import zipfile
from io import BytesIO

from reqif.models.reqif_core_content import ReqIFCoreContent
from reqif.models.reqif_namespace_info import ReqIFNamespaceInfo
from reqif.models.reqif_req_if_content import ReqIFReqIFContent
from reqif.models.reqif_reqif_header import ReqIFReqIFHeader
from reqif.models.reqif_spec_object import ReqIFSpecObject
from reqif.models.reqif_spec_object_type import ReqIFSpecObjectType
from reqif.models.reqif_spec_relation import ReqIFSpecRelation
from reqif.models.reqif_spec_relation_type import ReqIFSpecRelationType
from reqif.models.reqif_specification import ReqIFSpecification
from reqif.models.reqif_specification_type import ReqIFSpecificationType
from reqif.object_lookup import ReqIFObjectLookup
from reqif.reqif_bundle import ReqIFBundle
from reqif.unparser import ReqIFUnparser

from .. import __version__
from ..errors import SpecError
from ..verify.schema import split_link
from .reqif_build import TypeBuilder, enum_datatype, enum_value_ident, ident, plain_datatypes
from .reqif_hierarchy import build_hierarchy
from .reqif_values import ExtraAttributes, case_values, requirement_values
from .xhtml import normalize_line

REQUIREMENT_TYPE = "fgs-verify requirement"
CASE_TYPE = "fgs-verify verification case"
PARENT_RELATION = "fgs-verify parent"
VERIFIED_BY_RELATION = "fgs-verify verified by"
SPECIFICATION_NAME = "fgs-verify requirements and verification cases"
#: LAST-CHANGE when neither results nor SOURCE_DATE_EPOCH give a time.
FIXED_TIMESTAMP = "1970-01-01T00:00:00Z"

_ENUMS = {   # key -> (long name, values)
    "KIND": ("fgs-verify kind", ["objective", "requirement"]),
    "METHOD": ("fgs-verify verification method",
               ["analysis", "test", "inspection", "demonstration"]),
    "SPECSTATUS": ("fgs-verify specification status",
                   ["draft", "proposed", "approved", "deprecated"]),
    "VSTATUS": ("fgs-verify verification status",
                ["verified", "failed", "partial", "not_verified"]),
    "VERDICT": ("fgs-verify verdict", ["pass", "fail", "inconclusive", "error", "not_run"]),
    "ROLE": ("fgs-verify case role", ["verdict", "informative"]),
    "STATISTIC": ("fgs-verify statistic", ["value", "mean", "median", "p95", "max", "min"]),
}


def export_timestamp(results: dict | None) -> str:
    """The one timestamp of an export: the results' ``generated_at``, else
    ``SOURCE_DATE_EPOCH`` (the reproducible-builds convention), else 1970-01-01T00:00:00Z."""
    if results and isinstance(results.get("generated_at"), str):
        return results["generated_at"]
    epoch = os.environ.get("SOURCE_DATE_EPOCH", "").strip()
    if epoch.isdigit():
        t = _dt.datetime.fromtimestamp(int(epoch), _dt.UTC)
        return t.isoformat().replace("+00:00", "Z")
    return FIXED_TIMESTAMP


def _tags(project) -> list[str]:
    tags = {t for r in project.requirements.values() for t in r.spec.tags}
    tags |= {t for c in project.cases.values() for t in c.spec.tags}
    return sorted({normalize_line(t) for t in tags} - {""})


def _define_standard(req_t: TypeBuilder, case_t: TypeBuilder) -> None:
    """The attribute definitions every export has, in a fixed order."""
    for name, kind, dt, multi in (
            ("ReqIF.ForeignID", "string", None, None), ("ReqIF.Name", "string", None, None),
            ("ReqIF.ChapterName", "string", None, None), ("ReqIF.Text", "xhtml", None, None),
            ("fgs.Kind", "enum", "_DT.KIND", False), ("fgs.Rationale", "xhtml", None, None),
            ("fgs.Source", "string", None, None), ("fgs.Notes", "xhtml", None, None),
            ("fgs.Method", "enum", "_DT.METHOD", False),
            ("fgs.SpecStatus", "enum", "_DT.SPECSTATUS", False),
            ("fgs.Tags", "enum", "_DT.TAGS", True), ("fgs.Criteria", "string", None, None)):
        req_t.define(name, kind, dt, multi=multi)
    for name, kind, dt, multi in (
            ("ReqIF.ForeignID", "string", None, None), ("ReqIF.Name", "string", None, None),
            ("ReqIF.Text", "xhtml", None, None), ("fgs.Verifies", "string", None, None),
            ("fgs.Role", "enum", "_DT.ROLE", False), ("fgs.Metric", "string", None, None),
            ("fgs.Statistic", "enum", "_DT.STATISTIC", False),
            ("fgs.Scenario", "string", None, None), ("fgs.Assumptions", "xhtml", None, None),
            ("fgs.Tags", "enum", "_DT.TAGS", True)):
        case_t.define(name, kind, dt, multi=multi)


def _stale_notes(project, results: dict) -> list[str]:
    notes = []
    for kind, records, loaded in (("requirement", results.get("requirements", []),
                                   project.requirements),
                                  ("case", results.get("cases", []), project.cases)):
        for rec in records:
            item = loaded.get(rec.get("id"))
            if item is None:
                notes.append(f"results hold {kind} {rec.get('id')}, which the project no "
                             "longer has (not exported)")
            elif rec.get("sha256") and rec["sha256"] != item.sha256:
                notes.append(f"{item.path} changed since the results were written: the "
                             f"exported status of {rec['id']} may be stale (re-run "
                             "'fgs-verify run')")
    return notes


def build_bundle(project, results: dict | None = None, results_digest: str | None = None):
    """The ReqIF bundle (``reqif`` library model) of a valid ``project`` and the notes to
    print (stale results, attributes not exported).

    ``results`` is a results document (``results.json``) and ``results_digest`` its
    ``sha256:<hex>``; both optional. Raises :class:`SpecError` when the project has errors
    or a text cannot be written as XML.
    """
    project.raise_for_errors()
    ts = export_timestamp(results)
    enums = dict(_ENUMS, TAGS=("fgs-verify tags", _tags(project)))
    extra = ExtraAttributes.collect(project.requirements.values(), ts)
    datatypes = plain_datatypes(ts) + [enum_datatype(k, v, ts, name)
                                       for k, (name, v) in enums.items()] + extra.datatypes
    req_t, case_t = TypeBuilder("REQ", ts), TypeBuilder("VC", ts)
    _define_standard(req_t, case_t)
    results = results or {}
    by_id = {r["id"]: r for r in results.get("requirements", [])}
    cases_by_id = {c["id"]: c for c in results.get("cases", [])}
    matrix = results.get("matrix", [])

    def ev(key: str, values) -> list[str]:
        return [enum_value_ident(key, v) for v in values]

    objects: list[ReqIFSpecObject] = []
    hierarchy = build_hierarchy(project)
    for heading_ident, heading in hierarchy.headings:
        objects.append(_object(heading_ident, "_T.REQUIREMENT", ts,
                               [req_t.value("ReqIF.ChapterName", "string", heading)]))
    try:
        for oid, o in sorted(project.objectives.items()):
            where = o.document
            values = requirement_values(req_t, ev, kind="objective", ident=oid,
                                        title=o.title, statement=o.statement)
            objects.append(_object(ident("OBJ", oid), "_T.REQUIREMENT", ts, values))
        for rid, r in sorted(project.requirements.items()):
            where = r.document
            values = requirement_values(req_t, ev, kind="requirement", ident=rid,
                                        title=r.spec.title, statement=r.spec.statement,
                                        spec=r.spec, result=by_id.get(rid), matrix=matrix,
                                        digest=results_digest)
            values += extra.values(req_t, r.spec.attributes)
            objects.append(_object(ident("REQ", rid), "_T.REQUIREMENT", ts, values))
        for cid, c in sorted(project.cases.items()):
            where = c.document
            values = case_values(case_t, ev, c.spec, cases_by_id.get(cid), results_digest)
            objects.append(_object(ident("VC", cid), "_T.CASE", ts, values))
    except ValueError as exc:
        raise SpecError(where.issue((), str(exc))) from None
    notes = _stale_notes(project, results)
    notes += [f"{project.requirements[rid].path}: attribute {name!r} not exported (the "
              f"exporter writes that name itself)" for rid, name in extra.skipped]
    relations = _relations(project, ts)
    spec_types = [
        ReqIFSpecObjectType(identifier="_T.REQUIREMENT", last_change=ts,
                            long_name=REQUIREMENT_TYPE,
                            attribute_definitions=list(req_t.definitions.values())),
        ReqIFSpecObjectType(identifier="_T.CASE", last_change=ts, long_name=CASE_TYPE,
                            attribute_definitions=list(case_t.definitions.values())),
        ReqIFSpecRelationType(identifier="_T.PARENT", last_change=ts,
                              long_name=PARENT_RELATION,
                              description="the source flows down from the target"),
        ReqIFSpecRelationType(identifier="_T.VERIFIED-BY", last_change=ts,
                              long_name=VERIFIED_BY_RELATION,
                              description="the source requirement is verified by the target "
                                          "case"),
        ReqIFSpecificationType(identifier="_T.SPECIFICATION", last_change=ts,
                               long_name="fgs-verify specification", is_self_closed=True),
    ]
    specification = ReqIFSpecification(identifier="_SPEC.FGS-VERIFY", last_change=ts,
                                       long_name=SPECIFICATION_NAME,
                                       specification_type="_T.SPECIFICATION",
                                       children=hierarchy.nodes(ts))
    content = ReqIFReqIFContent(data_types=datatypes, spec_types=spec_types,
                                spec_objects=objects, spec_relations=relations,
                                specifications=[specification])
    comment = "exported by fgs-verify; identifiers derive from the requirement and case ids"
    if results_digest:
        comment += f"; results {results_digest}"
    header = ReqIFReqIFHeader(identifier="_HEADER.FGS-VERIFY", comment=comment,
                              creation_time=ts, req_if_tool_id="fgs-verify",
                              req_if_version="1.0",
                              source_tool_id=f"fgs-verify {__version__}",
                              title=SPECIFICATION_NAME)
    bundle = ReqIFBundle(namespace_info=ReqIFNamespaceInfo.create_default(),
                         req_if_header=header,
                         core_content=ReqIFCoreContent(req_if_content=content),
                         tool_extensions_tag_exists=False, lookup=ReqIFObjectLookup.empty(),
                         exceptions=[])
    return bundle, notes


def _object(identifier: str, type_ref: str, ts: str, values: list) -> ReqIFSpecObject:
    return ReqIFSpecObject(identifier=identifier, spec_object_type=type_ref, attributes=values,
                           last_change=ts)


def _relations(project, ts: str) -> list[ReqIFSpecRelation]:
    out = []

    def rel(kind: str, type_ref: str, source: str, target: str) -> None:
        out.append(ReqIFSpecRelation(identifier=ident(kind, source[1:], target[1:]),
                                     relation_type_ref=type_ref, source=source, target=target,
                                     last_change=ts))

    def obj(i: str) -> str:
        return ident("OBJ", i) if i in project.objectives else ident("REQ", i)

    for oid, o in sorted(project.objectives.items()):
        for p in o.parents:
            rel("PARENT", "_T.PARENT", ident("OBJ", oid), obj(p))
    for rid, r in sorted(project.requirements.items()):
        for p in r.spec.parents:
            rel("PARENT", "_T.PARENT", ident("REQ", rid), obj(p))
    for cid, c in sorted(project.cases.items()):
        for rid in dict.fromkeys(split_link(link)[0] for link in c.spec.verifies):
            if rid in project.requirements:
                rel("VERIFIED-BY", "_T.VERIFIED-BY", ident("REQ", rid), ident("VC", cid))
    return out


def reqif_text(bundle) -> str:
    """The XML text of a bundle."""
    return ReqIFUnparser.unparse(bundle)


def reqifz_bytes(member: str, text: str) -> bytes:
    """A ``.reqifz`` archive holding ``member`` (deterministic: fixed member timestamp)."""
    buf = BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        info = zipfile.ZipInfo(member, date_time=(1980, 1, 1, 0, 0, 0))
        info.compress_type = zipfile.ZIP_DEFLATED
        info.external_attr = 0o644 << 16
        zf.writestr(info, text.encode("utf-8"))
    return buf.getvalue()


def results_record(path, notes: list[str] | None = None) -> tuple[dict, str]:
    """Read a results document through the one validated loader
    (:func:`fgs_verify.trace.reading.load_results`); return it as JSON values and the
    ``sha256:<hex>`` digest of the file (``notes``: as ``load_results``'s).

    Raises :class:`SpecError` (located at the file and field) when it is not a valid
    results document."""
    from ..campaign.fingerprint import bytes_digest
    from ..trace.reading import parse_results, read_bounded

    data = read_bounded(path)
    return parse_results(data, str(path), notes).as_json(), bytes_digest(data)


def export_project(project, results: dict | None = None, results_digest: str | None = None,
                   *, archive_member: str | None = None) -> tuple[bytes, list[str]]:
    """The bytes of the ReqIF document of ``project`` (a ``.reqifz`` archive holding
    ``archive_member`` when given) and the notes to print."""
    bundle, notes = build_bundle(project, results, results_digest)
    text = reqif_text(bundle)
    data = reqifz_bytes(archive_member, text) if archive_member else text.encode("utf-8")
    return data, notes
