"""``fgs-verify import reqif FILE``: SPEC-OBJECTs of a ReqIF file -> requirement YAML files;
``fgs-verify import sysml FILE|DIR``: SysML v2 requirements and verifications -> requirement
and case YAML files.

(The module is ``import_`` because ``import`` is a Python keyword; the subcommand is
``import``.)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..interchange.profiles import PROFILES
from .import_finish import finish
from .verify_args import add_project_argument


def register(sub) -> None:
    p = sub.add_parser(
        "import", help="turn a ReqIF file (DOORS, Polarion, ReqIF Studio ...) or a SysML v2 "
                       "model into requirement (and case) YAML files",
        description="reqif: read a .reqif file or .reqifz archive and write one "
                    "requirements/<ID>.yaml per requirement SPEC-OBJECT: the id, title and "
                    "statement (XHTML rendered as plain text: lists and tables readable) "
                    "from the mapped attributes, the parents from the mapped relations and "
                    "the SPECIFICATION tree, every other attribute under 'attributes:'. "
                    "Science objectives (fgs.Kind = objective, as 'export reqif' writes "
                    "them) go to requirements/_science_objectives.yaml. A requirement "
                    "without machine-readable criteria is imported as a draft: 'fgs-verify "
                    "validate' warns that it has none and 'run' reports it not_verified. "
                    "The profile follows the exporting tool named in the header "
                    "(SOURCE-TOOL-ID, REQ-IF-TOOL-ID) or its attribute names; --profile "
                    "overrides. An object without the id attribute takes its IDENTIFIER "
                    "(prefix REQ-); ids that are not valid fgs-verify ids are sanitised "
                    "(upper case, other characters to '-'; the original is kept as "
                    "attributes['original id']); a taken id gets a stable suffix. What "
                    "cannot be read (a malformed value, an unresolvable reference, an unknown "
                    "datatype) is a located warning and is skipped; --strict makes each an "
                    "error. sysml: read a .sysml file or every .sysml file under DIR "
                    "(parsed with longeron): requirement definitions and usages become "
                    "requirements (short name = id, doc = statement, comparisons of "
                    "attributes with units = criteria), verifications with 'verify' become "
                    "case stubs; what cannot be mapped is listed (file:line:col) and skipped. "
                    "Existing files are never overwritten without --update.",
        epilog="Exit codes: 0 imported, 2 invalid input (malformed XML or SysML v2, no "
               "requirement left after skipping what cannot be read, a warning under "
               "--strict, a bad mapping file: file:line:col) or existing files that differ "
               "without --update (nothing is written then), 3 internal error.")
    p.add_argument("format", choices=("reqif", "sysml"), help="interchange format")
    p.add_argument("file", metavar="FILE", help="the .reqif / .reqifz file, or the .sysml "
                                                "file or folder, to read")
    p.add_argument("--profile", choices=PROFILES, default=None,
                   help="(reqif) attribute mapping of the exporting tool (default: detected "
                        "from the file; printed): reqif-ig (ReqIF Implementation Guide names "
                        "and fgs-verify's own), doors (DOORS 9.x / DOORS Next: Object "
                        "Identifier, Object Heading, Object Text, Satisfies links), polarion "
                        "(id, title, description, parent links), enterprise-architect (Alias, "
                        "Derive connectors)")
    p.add_argument("--strict", action="store_true",
                   help="(reqif) every warning (a value, reference or object skipped, an id "
                        "renamed) is an error: nothing is written")
    p.add_argument("--mapping", metavar="MAP.yaml", default=None,
                   help="a mapping file refining the profile (same keys as the shipped "
                        "profiles in fgs_verify/interchange/mappings/: types, fields, values, "
                        "relations, drop, id_prefix, sanitize_ids, defaults; 'extends: NAME' "
                        "starts from another profile)")
    p.add_argument("--into", metavar="DIR", default=None,
                   help="project folder to write into (default: --project, i.e. the current "
                        "directory)")
    p.add_argument("--dry-run", action="store_true",
                   help="write nothing; print the import summary, the files that would be "
                        "written and the field-level changes to existing ones")
    p.add_argument("--update", action="store_true",
                   help="overwrite existing requirement files that differ, printing each "
                        "changed field (criteria, status and a hand-set method are kept when "
                        "the ReqIF has none)")
    add_project_argument(p)
    p.set_defaults(func=_import)


def _import(args: argparse.Namespace) -> int:
    if args.format == "sysml":
        from .import_sysml import import_sysml

        return import_sysml(args)
    return _import_reqif(args)


def _import_reqif(args: argparse.Namespace) -> int:
    from ..interchange import import_write
    from ..interchange.mapping import load_mapping
    from ..interchange.profiles import detect_profile
    from ..interchange.reqif_import import import_documents
    from ..interchange.reqif_read import attribute_names, read_reqif
    from ..interchange.schemas import ensure_project_schemas

    docs = read_reqif(args.file)
    if args.profile:
        profile, why = args.profile, "--profile"
    else:
        profile, why = detect_profile(docs[0].header, attribute_names(docs))
    mapping = load_mapping(profile, args.mapping)
    shown = profile + (f" refined by {args.mapping}" if args.mapping else "")
    print(f"fgs-verify: profile {shown} (from {why})", file=sys.stderr)
    result = import_documents(docs, mapping, strict=args.strict)
    for w in result.warnings:
        print(w.format(), file=sys.stderr)
    for line in result.summary():
        print(f"fgs-verify: {line}", file=sys.stderr)
    root = Path(args.into or args.project)
    changes = import_write.plan(result, root, args.file)
    return finish(args, root, changes, f"{len(result.requirements)} requirement(s)"
                  + (f" and {len(result.objectives)} objective(s)" if result.objectives
                     else "") + f" read from {args.file}", ensure_project_schemas)
