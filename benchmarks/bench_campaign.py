#!/usr/bin/env python3
"""Speed of verification campaigns: the result cache and the executors (issue 12 targets).

Measures (medians over repeats, whole ``fgs-verify`` processes, on this machine):

1. ``fgs-verify run`` on a copy of the shipped project, every report format, with an empty
   result cache (a fresh ``--cache-dir`` each time: every run is simulated, figures drawn)
   and again with the warm cache and nothing changed (every run read back, figures from
   the figure cache). Target: warm <= 25 % of cold, report rendering included. The numba
   and LQR design caches are warm in both (a first run fills them; they are not the
   result cache);
2. ``fgs-verify simulate --runs N`` (a Monte Carlo of the superbit LQR fsc+gyro scenario,
   310 s each) on ``--executor processes --jobs 2`` and on a 2-worker Dask ``LocalCluster``
   (``--executor dask --jobs 2``), start-up of the workers included. Target: Dask <= 1.3x
   processes. ``serial`` is shown for scale. And the same Monte Carlo on an executor already
   open (the distribution alone, without the pool's or the cluster's start).

3. ``fgs-verify run --no-cache`` (everything simulated, drawn and rendered again; numba
   warm): the default (local processes on both CPUs, the cases without simulations
   evaluated meanwhile, the report's second process) against one process (``--jobs 1``,
   ``FGS_VERIFY_RENDER_WORKER=0``: the pipeline before), alternated pair by pair, and the
   ratio. Target (issue 14): <= 6 s.

Usage: ``python benchmarks/bench_campaign.py [--repeats 3] [--seeds 100] [--quick]
[--json FILE]``. The figures depend on the machine and its load: quote medians from a
quiet machine.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONWARNINGS": "ignore"}


def timed(cmd: list[str], env: dict | None = None) -> float:
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, env=env or ENV, check=False)
    elapsed = time.perf_counter() - t0
    if proc.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(cmd)} failed ({proc.returncode}):\n"
                         f"{proc.stderr.decode()[-2000:]}")
    return elapsed


def fgs(*args: str) -> list[str]:
    return [sys.executable, "-m", "fgs_verify", *args]


def bench_cache(work: Path, repeats: int, max_runs: int | None) -> dict:
    project = work / "project"
    for name in ("requirements", "verification", "models"):
        shutil.copytree(ROOT / name, project / name)
    extra = ["--max-runs", str(max_runs)] if max_runs else []

    def run(out: str, cache: Path) -> float:
        return timed(fgs("--project", str(project), "run", "--out", str(work / out),
                         "--no-progress", "--cache-dir", str(cache), *extra))

    run("prime", work / "prime-cache")           # numba / LQR caches warm for both sides
    cold = [run("cold", work / f"cold-{i}") for i in range(repeats)]
    warm_cache = work / "warm-cache"
    run("fill", warm_cache)
    warm = [run("warm", warm_cache) for _ in range(repeats)]
    c, w = statistics.median(cold), statistics.median(warm)
    return {"cold_s": c, "warm_s": w, "ratio": w / c, "target": 0.25,
            "cold_all_s": cold, "warm_all_s": warm}


def bench_no_cache(work: Path, repeats: int, max_runs: int | None) -> dict:
    project = work / "project"
    extra = ["--max-runs", str(max_runs)] if max_runs else []
    cmd = fgs("--project", str(project), "run", "--out", str(work / "nc"), "--no-progress",
              "--no-cache", *extra)
    one = {**ENV, "FGS_VERIFY_RENDER_WORKER": "0"}
    default, single = [], []
    for _ in range(repeats):
        default.append(timed(cmd))
        single.append(timed([*cmd, "--jobs", "1"], env=one))
    d, s1 = statistics.median(default), statistics.median(single)
    ratios = sorted(a / b for a, b in zip(default, single, strict=True))
    return {"default_s": d, "one_process_s": s1, "ratio": statistics.median(ratios),
            "target_s": 6.0, "default_all_s": default, "one_process_all_s": single}


def bench_executors(repeats: int, seeds: int) -> dict:
    base = ["--project", str(ROOT), "simulate", "--model", "superbit", "--controller", "lqr",
            "--sensors", "fsc+gyro", "--runs", str(seeds), "--json"]
    out = {}
    timed(fgs(*base, "--executor", "serial", "--runs", "2"))     # compile caches warm
    for label, extra in (("serial", ["--executor", "serial"]),
                         ("processes x2", ["--executor", "processes", "--jobs", "2"]),
                         ("dask LocalCluster x2", ["--executor", "dask", "--jobs", "2"])):
        out[label] = statistics.median(timed(fgs(*base, *extra)) for _ in range(repeats))
    out["dask_over_processes"] = out["dask LocalCluster x2"] / out["processes x2"]
    out["target"] = 1.3
    return out


def bench_monte_carlo_phase(repeats: int, seeds: int) -> dict:
    """The Monte Carlo alone on an executor already open (what distributing costs, without
    the one-off start of a pool or a cluster): ``run_scenarios`` of ``seeds`` new seeds per
    repeat, medians; the first repeat of each executor also warms its workers."""
    from fgs_verify.campaign.engine import ScenarioRequest, run_scenarios
    from fgs_verify.sim.scenario import Scenario
    from fgs_verify.campaign.executors import ExecutorSpec
    from fgs_verify.campaign.progress import Progress
    from fgs_verify.spec import load_model

    model = load_model(ROOT / "models" / "superbit.yaml")
    out = {}
    for kind in ("processes", "dask"):
        times = []
        with ExecutorSpec(kind, 2).open() as ex:
            for rep in range(repeats + 1):
                req = ScenarioRequest(model, Scenario(controller="lqr", sensors="fsc+gyro",
                                                      duration_s=310.0),
                                      list(range(10_000 * (rep + 1), 10_000 * (rep + 1) + seeds)))
                t0 = time.perf_counter()
                run_scenarios([req], executor=ex, cache=None, progress=Progress(None),
                              warn=lambda _line: None)
                if rep:   # the first one warms the workers
                    times.append(time.perf_counter() - t0)
        out[kind] = statistics.median(times)
    out["dask_over_processes"] = out["dask"] / out["processes"]
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seeds", type=int, default=100, help="Monte Carlo seeds (default 100)")
    ap.add_argument("--quick", action="store_true",
                    help="1 repeat, 20 seeds, --max-runs 3 (checks the script works)")
    ap.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    args = ap.parse_args()
    repeats, seeds = (1, 20) if args.quick else (args.repeats, args.seeds)
    with tempfile.TemporaryDirectory(prefix="bench-campaign-") as tmp:
        cache = bench_cache(Path(tmp), repeats, 3 if args.quick else None)
        no_cache = bench_no_cache(Path(tmp), repeats, 3 if args.quick else None)
    execs = bench_executors(repeats, seeds)
    phase = bench_monte_carlo_phase(repeats, seeds)
    print(f"fgs-verify run, all reports (median of {repeats}):")
    print(f"  empty result cache   {cache['cold_s']:8.2f} s")
    print(f"  warm, nothing changed{cache['warm_s']:8.2f} s   ratio {cache['ratio']:.2f} "
          f"(target <= {cache['target']})")
    print(f"fgs-verify run --no-cache, all reports (median of {repeats}, alternated):")
    print(f"  default               {no_cache['default_s']:8.2f} s   (target <= "
          f"{no_cache['target_s']:g} s)")
    print(f"  one process           {no_cache['one_process_s']:8.2f} s   ratio default / one "
          f"process {no_cache['ratio']:.2f}")
    print(f"simulate --runs {seeds} (whole process, median of {repeats}):")
    for label in ("serial", "processes x2", "dask LocalCluster x2"):
        print(f"  {label:<22}{execs[label]:8.2f} s")
    print(f"  dask / processes      {execs['dask_over_processes']:8.2f}   "
          f"(target <= {execs['target']}; the cluster's start is in it)")
    print(f"the {seeds}-seed Monte Carlo on an open executor (median of {repeats}):")
    print(f"  processes x2          {phase['processes']:8.2f} s")
    print(f"  dask LocalCluster x2  {phase['dask']:8.2f} s")
    print(f"  dask / processes      {phase['dask_over_processes']:8.2f}   "
          f"(target <= {execs['target']})")
    if args.json:
        Path(args.json).write_text(json.dumps({"run_cache": cache, "run_no_cache": no_cache,
                                               "monte_carlo": execs,
                                               "monte_carlo_phase": phase,
                                               "seeds": seeds, "repeats": repeats},
                                              indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
