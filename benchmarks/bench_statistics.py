"""What the ECSS pointing statistics add to a Monte Carlo verification case (issue 10:
<= 10 %), measured on the whole case, as the runner runs it.

    .venv/bin/python benchmarks/bench_statistics.py [--runs 45] [--repeats 5] [--duration 320]

Two copies of the shipped GB-FGS-010 case (GigaBIT, LQR, FSC + gyro, 10 s settle) with the
same seeds, each verified with the result cache off on the serial executor:

* **plain**: the old criterion, ``los_residual_std < 30 mas`` with ``statistic: p95``;
* **ECSS**: the shipped criterion, ``pointing_index`` RPE over the exposure, both-max,
  P_C 95 % at 90 % confidence (mixed), which adds the per-run index product, the
  Clopper-Pearson verdict, the pooled CDF values and the first run's PSD cross-check.

Prints the median wall time of each over ``--repeats`` alternated repeats and their ratio.
A third variant, **ECSS sliding**, states 10 s sliding windows (1 s step): every run then
keeps its series for the windows (a different, more expensive question; shown for scale).
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

REQ = """\
id: GB-FGS-010
title: LOS stability
statement: LOS stability.
parents: [SCI-WL-01]
method: analysis
status: approved
criteria:
  - id: main
    operator: "<"
    threshold: 30 mas
CRITERION"""

PLAIN = "    metric: los_residual_std\n    conditions: {axis: both-max}\n"
ECSS = ("    metric: pointing_index\n    index: RPE\n    window_s: WINDOW\n    axis: both-max\n"
        "    interpretation: mixed\n    probability: 0.95\n    confidence: 0.90\n")

CASE = """\
id: VC-FGS-010-01
title: case
verifies: [GB-FGS-010]
scenario:
  model: gigabit
  controller: lqr
  sensors: fsc+gyro
  duration_s: DURATION
  monte_carlo: {runs: RUNS, seed: 1000}
window: {settle_s: 10.0}
metric: METRIC
STAT"""


def _project(root: Path, kind: str, runs: int, duration: float) -> Path:
    (root / "requirements").mkdir(parents=True)
    (root / "verification").mkdir()
    shutil.copytree(REPO / "models", root / "models")
    shutil.copy(REPO / "requirements" / "_science_objectives.yaml", root / "requirements")
    if kind == "plain":
        req, metric, stat = REQ.replace("CRITERION", PLAIN), "los_residual_std", \
            "statistic: p95\n"
    else:
        window = f"{duration - 10.0:g}" if kind == "ecss" else "10"
        extra = "    placement: sliding\n    step_s: 1.0\n" if kind == "ecss sliding" else ""
        req = REQ.replace("CRITERION", ECSS.replace("WINDOW", window) + extra)
        metric, stat = "pointing_index", ""
    (root / "requirements" / "GB-FGS-010.yaml").write_text(req)
    (root / "verification" / "VC-FGS-010-01.yaml").write_text(
        CASE.replace("DURATION", f"{duration:g}").replace("RUNS", str(runs))
        .replace("METRIC", metric).replace("STAT", stat))
    return root


def _time_case(project_dir: Path) -> float:
    from fgs_verify.campaign.executors import ExecutorSpec
    from fgs_verify.verify import load_project, run_verification

    project = load_project(project_dir)
    project.raise_for_errors()
    t0 = time.perf_counter()
    run_verification(project, executor=ExecutorSpec("serial"), cache=None)
    return time.perf_counter() - t0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=45, help="Monte Carlo runs (default 45)")
    ap.add_argument("--repeats", type=int, default=5, help="timed repeats (default 5)")
    ap.add_argument("--duration", type=float, default=320.0, help="run length, s (320)")
    args = ap.parse_args()
    kinds = ("plain", "ecss", "ecss sliding")
    with tempfile.TemporaryDirectory() as tmp:
        projects = {k: _project(Path(tmp) / k.replace(" ", "-"), k, args.runs, args.duration)
                    for k in kinds}
        for k in kinds:                      # warm-up: compile, caches, imports
            _time_case(projects[k])
        times: dict[str, list[float]] = {k: [] for k in kinds}
        for _ in range(args.repeats):
            for k in kinds:
                times[k].append(_time_case(projects[k]))
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"{args.runs} runs of {args.duration:g} s (GigaBIT LQR fsc+gyro), serial, "
          f"cache off; medians of {args.repeats}")
    for k in kinds:
        print(f"  {k:<14} {med[k]:7.3f} s  (min {min(times[k]):.3f}, max {max(times[k]):.3f})")
    ratio = med["ecss"] / med["plain"]
    print(f"ECSS statistics / plain case: {ratio:.3f} (+{100 * (ratio - 1):.1f} %; target "
          f"<= +10 %: {'met' if ratio <= 1.10 else 'MISSED'})")
    print(f"sliding 10 s windows / plain: {med['ecss sliding'] / med['plain']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
