"""The end of every import (ReqIF, SysML v2): print the planned changes, write them or say why
not, and what the project still lacks; shared by :mod:`.import_` and :mod:`.import_sysml`."""

from __future__ import annotations

import sys
from pathlib import Path


def print_changes(changes, root: Path, dry_run: bool) -> None:
    for ch in changes:
        if ch.status == "unchanged":
            continue
        rel = ch.path.relative_to(root) if ch.path.is_relative_to(root) else ch.path
        print(f"{ch.status:<9} {rel}")
        if ch.status == "new" and dry_run:
            print("".join(f"    {line}\n" for line in ch.text.splitlines()), end="")
        for line in ch.diff:
            print(f"    {line}")


def finish(args, root: Path, changes, what: str, ensure_schemas) -> int:
    """Print the planned changes, then write them (or say why not); the exit code."""
    from ..interchange import import_write

    print_changes(changes, root, args.dry_run)
    n = {s: sum(c.status == s for c in changes) for s in ("new", "changed", "unchanged")}
    print(f"fgs-verify: {what}: {n['new']} new file(s), {n['changed']} changed, "
          f"{n['unchanged']} unchanged", file=sys.stderr)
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
        ensure_schemas(root)
    print(f"fgs-verify: wrote {len(written)} file(s) into {root}", file=sys.stderr)
    print(next_step(root), file=sys.stderr)
    return 0


def next_step(root: Path) -> str:
    """What the project still lacks after an import, and how to get it."""
    cases = sorted((root / "verification").glob("*.yaml")) \
        if (root / "verification").is_dir() else []
    if cases:
        return (f"fgs-verify: next: fgs-verify --project {root} validate (the project has "
                f"{len(cases)} verification case file(s))")
    return (f"fgs-verify: the imported project has no verification cases ({root}/verification/ "
            "holds none), so there is nothing to run yet: import into the project that has "
            "its cases (--into PROJECT keeps them), or write one per requirement with "
            "'fgs-verify new case VC-ID-01 --verifies ID', add criteria to the requirements, "
            "then 'fgs-verify validate'")
