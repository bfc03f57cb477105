"""``fgs-verify schema [KIND] [--out DIR]``: the JSON Schema of a spec kind, for editors."""

from __future__ import annotations

import argparse
import sys

#: Kept in step with ``fgs_verify.interchange.schemas.KINDS`` (a test checks it).
KINDS = ("requirement", "case", "objectives", "model", "trade", "results")


def register(sub) -> None:
    p = sub.add_parser(
        "schema", help="print or write the JSON Schema of requirement, case, model ... files",
        description="Print the JSON Schema (2020-12) of one spec kind, generated from the "
                    "pydantic models (field descriptions, units from the field names: "
                    "'Unit: s' for duration_s), or write <kind>.schema.json files into a "
                    "folder. Editors with the YAML language server (VS Code's YAML "
                    "extension) then complete and check a spec file that starts with "
                    "'# yaml-language-server: $schema=../.fgs-verify/schemas/<kind>"
                    ".schema.json' (the templates of 'fgs-verify new' do; it also keeps "
                    ".fgs-verify/schemas/ current).",
        epilog="Examples: fgs-verify schema requirement > requirement.schema.json; "
               "fgs-verify schema --out .fgs-verify/schemas (every kind). Exit codes: 0 ok, "
               "2 unknown or unavailable kind.")
    p.add_argument("kind", nargs="?", choices=KINDS, metavar="KIND",
                   help=f"spec kind: {' | '.join(KINDS)} (objectives: "
                        "requirements/_science_objectives.yaml; results: the results.json "
                        "that 'run' writes); with --out and no KIND, "
                        "every kind available in this build")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="write KIND.schema.json files into DIR (created if needed) instead "
                        "of printing; files already up to date are left alone")
    p.set_defaults(func=_schema)


def _schema(args: argparse.Namespace) -> int:
    from ..errors import NO_PLACE, Issue, SpecError
    from ..interchange.schemas import available_kinds, schema_text, write_schemas

    if args.out is None:
        if args.kind is None:
            raise SpecError(Issue("<command line>", *NO_PLACE, "name a KIND "
                                  f"({' | '.join(KINDS)}) or give --out DIR"))
        sys.stdout.write(schema_text(args.kind))
        return 0
    kinds = [args.kind] if args.kind else available_kinds()
    written = write_schemas(args.out, kinds)
    print(f"fgs-verify: {len(kinds)} schema(s) in {args.out} ({len(written)} written, "
          f"{len(kinds) - len(written)} already up to date)", file=sys.stderr)
    return 0
