"""Issue 24's speed targets, this tree against a base tree: ratios pair by pair (not a test).

    python benchmarks/bench_speed.py --base /tmp/base320 [--pairs 5] [--what nocache,cached]
                                     [--breakdown]

* ``nocache``: ``fgs-verify run --no-cache`` of the shipped project (every run simulated,
  every figure drawn, both documents), whole process, wall time;
* ``cached``: the default rerun, each tree with a private cache folder filled by an untimed
  first run (results, figures and the PDF served by the caches).

The two trees run in turn (A B, then B A, ...) and each pair gives a ratio this/base, so a
machine whose speed drifts (shared, loaded) still gives a usable ratio; the medians of the
times and of the ratios are printed with the load average before each run. Both trees'
``results.json`` are then compared field by field (``compare_results.comparable``: the
timestamps, git state and code digest aside); any difference is printed and the exit status
is 1. ``--breakdown`` also prints where this tree's time goes (``profile_run.py``, one
``--no-cache`` run with ``--kernel``: spans, CPU per thread and process, the simulation
floor). Targets (issue 24): ``--no-cache`` <= 5 s on 2 CPUs, the cached rerun <= 2.5 s.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(HERE / "benchmarks"))
from bench_typst import _env, _load, _timed  # noqa: E402
from compare_results import compare_files  # noqa: E402

FGS = [sys.executable, "-m", "fgs_verify"]


def paired(label: str, pairs: int, here: list[str], base: list[str], base_tree: Path) -> None:
    """``pairs`` alternated pairs; prints each, the medians and the median ratio."""
    t_here, t_base, ratios = [], [], []
    for i in range(pairs):
        order = [("this", here, HERE), ("base", base, base_tree)]
        got = {}
        for name, cmd, tree in (order if i % 2 == 0 else order[::-1]):
            load = _load()
            got[name] = _timed(cmd, tree)
            print(f"{label} pair {i + 1} {name:<5} {got[name]:7.2f} s  (load {load})",
                  flush=True)
        t_here.append(got["this"])
        t_base.append(got["base"])
        ratios.append(got["this"] / got["base"])
    print(f"{label}: median this {statistics.median(t_here):.2f} s, base "
          f"{statistics.median(t_base):.2f} s; ratio this/base median "
          f"{statistics.median(ratios):.3f} (min {min(ratios):.3f}, max {max(ratios):.3f}, "
          f"{pairs} pairs)", flush=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", type=Path, required=True, help="a checkout of the base commit")
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--what", default="nocache,cached")
    ap.add_argument("--breakdown", action="store_true", help="also profile_run.py --kernel")
    a = ap.parse_args(argv)
    what = set(a.what.split(","))
    tmp = Path(tempfile.mkdtemp(prefix="bench-speed-"))
    print(f"CPUs {os.cpu_count()}; load {_load()}", flush=True)
    outs = {"this": tmp / "this", "base": tmp / "base"}
    if "nocache" in what:
        cmd = {k: [*FGS, "run", "--no-cache", "--no-progress", "--out", str(v)]
               for k, v in outs.items()}
        paired("run --no-cache", a.pairs, cmd["this"], cmd["base"], a.base)
    if "cached" in what:
        cmd = {k: [*FGS, "run", "--no-progress", "--cache-dir", str(tmp / f"cache-{k}"),
                   "--out", str(v)] for k, v in outs.items()}
        _timed(cmd["this"], HERE)
        _timed(cmd["base"], a.base)
        paired("run (cached rerun)", a.pairs, cmd["this"], cmd["base"], a.base)
    status = 0
    results = [outs[k] / "results.json" for k in ("base", "this")]
    if all(p.is_file() for p in results):
        diffs = compare_files(*results)
        print("results.json: identical to the base's" if not diffs else
              "results.json DIFFERS from the base's:\n  " + "\n  ".join(diffs[:20]))
        status = 1 if diffs else 0
    if a.breakdown:
        subprocess.run([sys.executable, str(HERE / "benchmarks" / "profile_run.py"),
                        "--no-cache", "--kernel"], cwd=HERE, env=_env(HERE), check=False,
                       stderr=subprocess.DEVNULL)
    return status


if __name__ == "__main__":
    raise SystemExit(main())
