#!/usr/bin/env python3
"""Speed of a trade study: the shipped ``gyro-vs-latency`` (8 x 8 grid, runs: auto = 45 at
95 %/90 %, LQR with FSC + gyro over the 320 s verdict case) on this machine.

Measures, each as a whole ``fgs-verify trade run`` process in a copy of the project (the
repository is never written):

1. cold: empty result cache (``--cache-dir`` in a temp folder), ``--jobs N`` processes;
   the target of issue 11 is <= 60 s on the 2-core machine;
2. the simulations that took: runs simulated (the early look stops clear failures after 10
   runs; passes need all 45), and the rate in runs/s;
3. warm: the same trade again with the filled cache (nothing re-simulated; analysis,
   figures and writing only);
4. for scale: one 100-seed Monte Carlo of the base scenario through the same runner path
   (``simulate_batch``), i.e. the cost per run the trade is made of.

Medians over ``--repeats`` (default 1: a cold run is a minute or more). Usage:
``python benchmarks/bench_trade.py [--jobs 2] [--repeats 1] [--points N] [--runs N]``
(``--points``/``--runs`` shrink the trade for a quick check of the script).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TRADE = "gyro-vs-latency"


def _copy_project(dest: Path) -> Path:
    for name in ("models", "requirements", "verification", "trades"):
        shutil.copytree(ROOT / name, dest / name)
    return dest


def _trade_run(proj: Path, cache: Path, jobs: int, extra: list[str]) -> tuple[float, int]:
    """Wall time of one ``trade run`` process and the runs it simulated (not from the cache;
    a warm run that simulates means the sources changed in between: re-run)."""
    cmd = [sys.executable, "-m", "fgs_verify", "--project", str(proj), "trade", "run", TRADE,
           "--jobs", str(jobs), "--cache-dir", str(cache), *extra]
    t0 = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    elapsed = time.perf_counter() - t0
    if out.returncode not in (0, 1):
        raise SystemExit(f"trade run failed ({out.returncode}):\n{out.stderr}")
    simulated = sum(int(m.group(1)) for m in re.finditer(r"(\d+) to simulate", out.stderr))
    return elapsed, simulated


def _batch_rate(jobs: int, seeds: int) -> float:
    from fgs_verify.api import Scenario, simulate_batch
    from fgs_verify.campaign.executors import ExecutorSpec
    from fgs_verify.spec import load_model

    model = load_model("gigabit", ROOT)
    sc = Scenario(controller="lqr", sensors="fsc+gyro", duration_s=320.0, settle_s=10.0)
    simulate_batch(model, sc, [1])             # warm-up (kernel cache)
    t0 = time.perf_counter()
    simulate_batch(model, sc, range(1000, 1000 + seeds),
                   executor=ExecutorSpec("processes", jobs) if jobs > 1 else ExecutorSpec())
    return seeds / (time.perf_counter() - t0)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--points", type=int, default=None)
    ap.add_argument("--runs", type=int, default=None)
    ap.add_argument("--mc-seeds", type=int, default=100)
    args = ap.parse_args()
    extra = (["--points", str(args.points)] if args.points else []) + (
        ["--runs", str(args.runs)] if args.runs else [])
    cold, warm = [], []
    for _ in range(args.repeats):
        with tempfile.TemporaryDirectory(prefix="bench-trade-") as tmp:
            proj = _copy_project(Path(tmp) / "proj")
            cache = Path(tmp) / "cache"
            t, simulated = _trade_run(proj, cache, args.jobs, extra)
            cold.append(t)
            doc = json.loads((proj / "reports" / "trades" / TRADE / "trade.json").read_text())
            points = len(doc["points"])
            per_point = doc["verdict_rule"]["runs_per_point"]
            t, resimulated = _trade_run(proj, cache, args.jobs, extra)
            warm.append(t)
    rate = _batch_rate(args.jobs, args.mc_seeds)
    rows = [
        (f"trade run {TRADE}, {points} points, cold cache, --jobs {args.jobs}",
         f"{statistics.median(cold):.1f} s", "<= 60 s (8 x 8, runs auto)"),
        ("runs simulated (early look stops clear failures)", f"{simulated}",
         f"{points} x {per_point} = {points * per_point} without it"),
        ("rate during the trade", f"{simulated / statistics.median(cold):.1f} runs/s", ""),
        ("same trade, warm cache", f"{statistics.median(warm):.1f} s",
         f"{resimulated} runs re-simulated (0 unless the sources changed meanwhile)"),
        (f"simulate_batch, {args.mc_seeds} seeds of the base scenario, --jobs {args.jobs}",
         f"{rate:.1f} runs/s", "the cost the trade is made of"),
    ]
    print(f"# bench_trade ({os.cpu_count()} CPUs; machine load matters: re-run when quiet)")
    print("| measurement | median | note |\n|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]} | {r[2]} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
