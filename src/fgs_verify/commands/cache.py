"""``fgs-verify cache info|clear``: the result cache of simulation runs."""

from __future__ import annotations

import argparse

from .verify_args import add_project_argument


def register(sub) -> None:
    p = sub.add_parser(
        "cache", help="show or clear the result cache of simulation runs",
        description="Each simulation run's metrics (and, for a scenario's first seed, its "
                    "evidence series) are stored content-addressed: keyed by the model's "
                    "validated content, the scenario, the seed, the simulation code and the "
                    "numpy / numba / scipy / python versions, so an unchanged run is read "
                    "back instead of simulated. Location: --cache-dir, else "
                    "$FGS_VERIFY_CACHE_DIR, else <project>/.fgs-verify/cache.")
    p.add_argument("action", choices=("info", "clear"),
                   help="info: location, run entries, report figures, size in bytes; clear: "
                        "remove them all")
    p.add_argument("--cache-dir", metavar="DIR", default=None,
                   help="cache folder (default: $FGS_VERIFY_CACHE_DIR, else "
                        "<project>/.fgs-verify/cache)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    add_project_argument(p)
    p.set_defaults(func=_cache)


def _size(n: int) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    return f"{n} B"   # pragma: no cover


def _cache(args: argparse.Namespace) -> int:
    from ..campaign.cache import ResultCache, resolve_cache_dir
    from .common import print_json

    cache = ResultCache(resolve_cache_dir(args.cache_dir, args.project))
    if args.action == "clear":
        n = cache.clear()
        if args.json:
            print_json({"location": str(cache.root), "removed": n})
        else:
            print(f"removed {n} entries (and the report figures) from {cache.root}")
        return 0
    info = cache.info()
    if args.json:
        print_json({"location": str(info.location), "entries": info.entries,
                    "figures": info.figures, "size_bytes": info.size_bytes})
    else:
        print(f"location  {info.location}\nentries   {info.entries} runs, {info.figures} "
              f"report figures\nsize      {_size(info.size_bytes)} ({info.size_bytes} bytes)")
    return 0
