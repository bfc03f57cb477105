"""``fgs-verify export reqif OUT.reqif [--results RESULTS.json]``: requirements, science
objectives, verification cases and (optionally) their results as an OMG ReqIF 1.2 file;
``fgs-verify export sysml OUT.sysml``: the same as one SysML v2 textual package."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .verify_args import add_project_argument


def register(sub) -> None:
    p = sub.add_parser(
        "export", help="write the project's requirements and cases as ReqIF (DOORS, Polarion "
                       "...) or SysML v2",
        description="reqif: write every science objective, requirement and verification case "
                    "of the project as one OMG ReqIF 1.2 document: ReqIF Implementation Guide "
                    "attribute names (ReqIF.ForeignID = id, ReqIF.Name = title, ReqIF.Text = "
                    "statement in XHTML, ReqIF.ChapterName for headings) and fgs.* attributes "
                    "for the rest (rationale, method, status, tags, criteria as JSON), "
                    "SPEC-RELATIONs for parent links and 'verified by', and one SPECIFICATION "
                    "holding the tree. Identifiers derive from the ids and every timestamp is "
                    "the results' generated_at (else $SOURCE_DATE_EPOCH, else "
                    "1970-01-01T00:00:00Z): exporting the same inputs gives the same bytes. "
                    "'fgs-verify import reqif' reads the file back. sysml: one SysML v2 "
                    "package: requirement usages with the ids as short names (<'GB-FGS-010'>), "
                    "doc = statement, a subject part (FGS, OTA or the telescope), a require "
                    "constraint per criterion with its threshold typed by ISQ and in SI units "
                    "(0.03 [arcsec]), parents as #derivation connections, cases as "
                    "verification defs with objective { verify ... } and a verification usage "
                    "carrying the last run's verdict, value and margin as metadata; 'fgs-verify "
                    "import sysml' reads it back.",
        epilog="Exit codes: 0 written, 2 invalid project or results file, 3 internal error.")
    p.add_argument("format", choices=("reqif", "sysml"), help="interchange format")
    p.add_argument("out", metavar="OUT",
                   help="file to write (atomically): OUT.reqif (a name ending in .reqifz "
                        "writes a zip archive holding the .reqif document) or OUT.sysml")
    p.add_argument("--package", metavar="NAME", default=None,
                   help="(sysml) the package name (default: the project folder's name)")
    p.add_argument("--results", metavar="RESULTS.json", default=None,
                   help="a results document of 'fgs-verify run' (reports/results.json): adds "
                        "each requirement's verification status, each case's verdict, value, "
                        "threshold and margin (in the metric's unit and %%), and the results' "
                        "sha256 digest")
    add_project_argument(p)
    p.set_defaults(func=_export)


def _export(args: argparse.Namespace) -> int:
    from ..interchange.files import write_atomic
    from ..interchange.reqif_export import export_project, results_record
    from ..verify import load_project

    notes: list[str] = []
    results, digest = results_record(args.results, notes) if args.results else (None, None)
    for line in notes:
        print(f"fgs-verify: note: {line}", file=sys.stderr)
    project = load_project(args.project)
    project.raise_for_errors()
    for issue in project.warnings:
        print(issue.format(), file=sys.stderr)
    out = Path(args.out)
    if args.format == "sysml":
        from ..interchange.sysml_export import export_sysml

        package = args.package or Path(args.project).resolve().name or "project"
        write_atomic(out, export_sysml(project, package, results, digest))
        print(f"fgs-verify: wrote {out}: package {package!r}, "
              f"{len(project.objectives)} objective(s), {len(project.requirements)} "
              f"requirement(s), {len(project.cases)} case(s)"
              + (f", results {digest[:19]}..." if digest else ""), file=sys.stderr)
        return 0
    member = out.with_suffix(".reqif").name if out.suffix.lower() == ".reqifz" else None
    data, notes = export_project(project, results, digest, archive_member=member)
    for note in notes:
        print(f"fgs-verify: note: {note}", file=sys.stderr)
    write_atomic(out, data)
    print(f"fgs-verify: wrote {out}: {len(project.objectives)} objective(s), "
          f"{len(project.requirements)} requirement(s), {len(project.cases)} case(s)"
          + (f", results {digest[:19]}..." if digest else ""), file=sys.stderr)
    return 0
