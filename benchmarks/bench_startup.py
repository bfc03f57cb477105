"""Start-up of the quick commands, as whole processes (what a pre-commit hook pays).

    python benchmarks/bench_startup.py [--runs 9]

Prints the median (and min/max) wall time of ``fgs-verify validate`` on the shipped project
and of the other quick commands, beside a bare ``python -c pass`` on the same machine, and
checks the issue-15 target (validate <= 0.35 s). Run it on a quiet machine; quote medians.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TARGET_VALIDATE_S = 0.35


def _time(cmd: list[str], runs: int) -> list[float]:
    subprocess.run(cmd, cwd=REPO, capture_output=True, check=False)   # warm the file cache
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(cmd, cwd=REPO, capture_output=True, check=False)
        out.append(time.perf_counter() - t0)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=9, help="timed runs per command (default 9)")
    args = ap.parse_args()
    fgs = [sys.executable, "-m", "fgs_verify"]
    commands = {
        "python -c pass (interpreter only)": [sys.executable, "-c", "pass"],
        "fgs-verify --help": fgs + ["--help"],
        "fgs-verify validate": fgs + ["validate"],
        "fgs-verify list": fgs + ["list"],
        "fgs-verify trace": fgs + ["trace"],
    }
    medians = {}
    print(f"{'command':<38}{'median s':>10}{'min':>8}{'max':>8}   ({args.runs} runs)")
    for name, cmd in commands.items():
        ts = _time(cmd, args.runs)
        medians[name] = statistics.median(ts)
        print(f"{name:<38}{medians[name]:>10.3f}{min(ts):>8.3f}{max(ts):>8.3f}")
    v = medians["fgs-verify validate"]
    ok = v <= TARGET_VALIDATE_S
    print(f"validate: {v:.3f} s median (target <= {TARGET_VALIDATE_S} s: "
          f"{'met' if ok else 'MISSED'}); {v / medians['python -c pass (interpreter only)']:.1f}x "
          "a bare interpreter")
    return 0


if __name__ == "__main__":
    sys.exit(main())
