"""``fgs-verify init DIR``: write a ready project from the shipped GigaBIT example."""

from __future__ import annotations

import argparse
import sys


def register(sub) -> None:
    p = sub.add_parser(
        "init", help="write a ready project (the GigaBIT example) into a folder",
        description="Create DIR (default: the current folder) with the example project "
                    "shipped in the package: models/ (superbit, gigabit), requirements/ "
                    "(GB-OTA-*, GB-FGS-*), verification/ (their cases), trades/, a "
                    ".gitignore for reports/ and .fgs-verify/ (caches), and a short README. "
                    "'fgs-verify --project DIR run' then verifies it with the same verdicts "
                    "as the repository's own files. A folder that is not empty is refused "
                    "unless --force is given (then the example files are written over files "
                    "of the same name; other files are kept).",
        epilog="Exit codes: 0 written, 2 the folder is not empty (without --force) or cannot "
               "be written.")
    p.add_argument("dir", metavar="DIR", nargs="?", default=None,
                   help="project folder to create (default: --project, i.e. the current "
                        "folder)")
    p.add_argument("--force", action="store_true",
                   help="write into a folder that is not empty")
    p.set_defaults(func=_init)


def _init(args: argparse.Namespace) -> int:
    from ..project_init import init_project

    if args.dir is None:
        args.dir = getattr(args, "project", ".")
    written = init_project(args.dir, force=args.force)
    print(f"fgs-verify: wrote {len(written)} file(s) into {args.dir}; next: "
          f"fgs-verify --project {args.dir} validate, then run", file=sys.stderr)
    return 0
