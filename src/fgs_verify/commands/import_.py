"""``fgs-verify import reqif FILE``: SPEC-OBJECTs of a ReqIF file -> requirement YAML files.

(The module is ``import_`` because ``import`` is a Python keyword; the subcommand is
``import``.)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .verify_args import add_project_argument

PROFILES = ("reqif-ig", "doors", "polarion")   # = fgs_verify.interchange.mapping.PROFILES


def register(sub) -> None:
    p = sub.add_parser(
        "import", help="turn a ReqIF file (DOORS, Polarion, ReqIF Studio ...) into "
                       "requirement YAML files",
        description="Read a .reqif file or .reqifz archive and write one "
                    "requirements/<ID>.yaml per requirement SPEC-OBJECT: the id, title and "
                    "statement (XHTML rendered as plain text: lists and tables readable) "
                    "from the mapped attributes, the parents from the mapped relations and "
                    "the SPECIFICATION tree, every other attribute under 'attributes:'. "
                    "Science objectives (fgs.Kind = objective, as 'export reqif' writes "
                    "them) go to requirements/_science_objectives.yaml. A requirement "
                    "without machine-readable criteria is imported as a draft: 'fgs-verify "
                    "validate' warns that it has none and 'run' reports it not_verified. "
                    "Ids that are not valid fgs-verify ids are sanitised (upper case, other "
                    "characters to '-', prefix REQ- when needed; the original is kept as "
                    "attributes['original id']) unless the mapping sets sanitize_ids: "
                    "false. Existing files are never overwritten without --update.",
        epilog="Exit codes: 0 imported, 2 invalid input (malformed XML, a missing id "
               "attribute, duplicate ids, a bad mapping file: file:line:col), no "
               "requirement found, or existing files that differ without --update (nothing "
               "is written then), 3 internal error.")
    p.add_argument("format", choices=("reqif",), help="interchange format (reqif)")
    p.add_argument("file", metavar="FILE.reqif|FILE.reqifz", help="the ReqIF file to read")
    p.add_argument("--profile", choices=PROFILES, default="reqif-ig",
                   help="attribute mapping of the exporting tool: reqif-ig (ReqIF "
                        "Implementation Guide names and fgs-verify's own, default), doors "
                        "(DOORS 9.x / DOORS Next: Object Identifier, Object Heading, Object "
                        "Text, Satisfies links), polarion (id, title, description, parent "
                        "links)")
    p.add_argument("--mapping", metavar="MAP.yaml", default=None,
                   help="a mapping file refining the profile (same keys as the shipped "
                        "profiles in fgs_verify/interchange/mappings/: types, fields, values, "
                        "relations, drop, id_prefix, sanitize_ids, defaults; 'extends: NAME' "
                        "starts from another profile)")
    p.add_argument("--into", metavar="DIR", default=None,
                   help="project folder to write into (default: --project, i.e. the current "
                        "directory)")
    p.add_argument("--dry-run", action="store_true",
                   help="write nothing; print the files that would be written and the "
                        "field-level changes to existing ones")
    p.add_argument("--update", action="store_true",
                   help="overwrite existing requirement files that differ, printing each "
                        "changed field (criteria, status and a hand-set method are kept when "
                        "the ReqIF has none)")
    add_project_argument(p)
    p.set_defaults(func=_import)


def _print_changes(changes, root: Path, dry_run: bool) -> None:
    for ch in changes:
        if ch.status == "unchanged":
            continue
        rel = ch.path.relative_to(root) if ch.path.is_relative_to(root) else ch.path
        print(f"{ch.status:<9} {rel}")
        if ch.status == "new" and dry_run:
            print("".join(f"    {line}\n" for line in ch.text.splitlines()), end="")
        for line in ch.diff:
            print(f"    {line}")


def _import(args: argparse.Namespace) -> int:
    from ..interchange import import_write
    from ..interchange.mapping import load_mapping
    from ..interchange.reqif_import import import_documents
    from ..interchange.reqif_read import read_reqif
    from ..interchange.schemas import ensure_project_schemas

    mapping = load_mapping(args.profile, args.mapping)
    result = import_documents(read_reqif(args.file), mapping)
    for w in result.warnings:
        print(w.format(), file=sys.stderr)
    root = Path(args.into or args.project)
    changes = import_write.plan(result, root, args.file)
    _print_changes(changes, root, args.dry_run)
    n = {s: sum(c.status == s for c in changes) for s in ("new", "changed", "unchanged")}
    what = (f"{len(result.requirements)} requirement(s)"
            + (f" and {len(result.objectives)} objective(s)" if result.objectives else ""))
    print(f"fgs-verify: {what} read from {args.file} (profile {mapping.name}): "
          f"{n['new']} new file(s), {n['changed']} changed, {n['unchanged']} unchanged",
          file=sys.stderr)
    for why, count in sorted(result.skipped.items()):
        print(f"fgs-verify: skipped {count} {why}", file=sys.stderr)
    if result.sanitized:
        shown = ", ".join(f"{a!r} -> {b}" for a, b in result.sanitized[:5])
        more = f" (+{len(result.sanitized) - 5} more)" if len(result.sanitized) > 5 else ""
        print(f"fgs-verify: {len(result.sanitized)} id(s) sanitised: {shown}{more}",
              file=sys.stderr)
    if args.dry_run:
        print("fgs-verify: --dry-run: nothing written", file=sys.stderr)
        return 0
    if n["changed"] and not args.update:
        print(f"fgs-verify: error: {n['changed']} existing file(s) differ from the import "
              "(changes above); nothing written. Re-run with --update to apply them.",
              file=sys.stderr)
        return 2
    written = import_write.apply(changes, update=args.update)
    if written:
        ensure_project_schemas(root)
    print(f"fgs-verify: wrote {len(written)} file(s) into {root / 'requirements'}; next: "
          "fgs-verify validate", file=sys.stderr)
    return 0
