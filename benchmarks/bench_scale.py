"""Cost of `fgs-verify run` as a project grows (issue 25): not a test; run by hand.

    python benchmarks/bench_scale.py [--cases 18 100 673] [--max-runs 1] [--keep DIR]

For each size it generates a project of K renamed copies of the shipped requirements and
verification cases (K = round(cases / shipped cases); ids get a ``-Knnn`` suffix, parents and
links follow), sharing the shipped models — so the copies share their simulations, as in
the probe that filed issue 25 (673 cases, few distinct simulations) — and times, each in a
fresh process:

* the first run with an empty cache (``run --max-runs N``),
* the rerun with everything cached,

and prints for each: wall time, time per case, the peak resident memory of the largest
process (the run and its workers, from ``getrusage``), and the sizes of report.html,
report.pdf, results.json and the count of files in the figure cache. The cost should grow at
most linearly in the number of cases. Targets (issue 25, 2 CPUs, 673 cases): first run
<= 40 s, cached rerun <= 5 s, no process above 600 MB, report.html <= 5 MB, report.pdf
<= 10 MB, results.json <= 3 MB. State the machine's load with the figures.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

#: Measures one command in a child process: wall time and the largest peak RSS (kB) of it and
#: of its children (workers), as JSON on stdout.
_TIMED = r"""
import json, resource, subprocess, sys, time
t0 = time.perf_counter()
rc = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE).returncode
wall = time.perf_counter() - t0
kids = resource.getrusage(resource.RUSAGE_CHILDREN)
print(json.dumps({"rc": rc, "wall_s": wall, "peak_rss_mb": kids.ru_maxrss / 1024.0}))
"""


def shipped_ids(folder: Path) -> list[str]:
    """The ids of the shipped requirement / case files (file name = id)."""
    return sorted(p.stem for p in folder.glob("*.yaml") if not p.name.startswith("_"))


def generate(dest: Path, copies: int) -> tuple[int, int]:
    """A project of ``copies`` renamed copies of the shipped requirements and cases in
    ``dest``; returns (requirements, cases)."""
    dest.mkdir(parents=True)
    shutil.copytree(REPO / "models", dest / "models")
    (dest / "requirements").mkdir()
    (dest / "verification").mkdir()
    for extra in (REPO / "requirements").glob("_*.yaml"):
        shutil.copy(extra, dest / "requirements" / extra.name)
    reqs = shipped_ids(REPO / "requirements")
    cases = shipped_ids(REPO / "verification")
    pattern = re.compile(r"(?<![A-Z0-9-])(" + "|".join(map(re.escape, reqs + cases))
                         + r")(?![A-Z0-9])")
    for k in range(copies):
        suffix = f"-K{k:03d}"
        for folder, ids in (("requirements", reqs), ("verification", cases)):
            for ident in ids:
                text = (REPO / folder / f"{ident}.yaml").read_text(encoding="utf-8")
                text = pattern.sub(lambda m, s=suffix: m.group(1) + s, text)
                (dest / folder / f"{ident}{suffix}.yaml").write_text(text, encoding="utf-8")
    return len(reqs) * copies, len(cases) * copies


def timed(cmd: list[str], env: dict) -> dict:
    out = subprocess.run([sys.executable, "-c", _TIMED, *cmd], capture_output=True,
                         text=True, env=env, check=True)
    return json.loads(out.stdout)


def sizes(out: Path, cache: Path) -> dict:
    def mb(name: str) -> float | None:
        p = out / name
        return round(p.stat().st_size / 1e6, 2) if p.exists() else None

    figs = sum(1 for p in cache.rglob("*") if p.is_file() and "fig" in str(p.relative_to(cache)))
    return {"report.html MB": mb("report.html"), "report.pdf MB": mb("report.pdf"),
            "results.json MB": mb("results.json"), "figure files": figs}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, nargs="+", default=[18, 100, 673])
    ap.add_argument("--max-runs", type=int, default=1)
    ap.add_argument("--keep", type=Path, help="keep the generated projects here")
    args = ap.parse_args(argv)
    fgs = shutil.which("fgs-verify") or str(Path(sys.executable).with_name("fgs-verify"))
    per_copy = len(shipped_ids(REPO / "verification"))
    root = Path(tempfile.mkdtemp(prefix="fgs-scale-")) if args.keep is None else args.keep
    env = {**os.environ}
    print(f"load average {os.getloadavg()[0]:.2f}; {per_copy} shipped cases per copy")
    rows = []
    for n in args.cases:
        copies = max(1, round(n / per_copy))
        proj = root / f"p{n}"
        n_req, n_case = generate(proj, copies)
        cache = proj / ".cache"
        base = [fgs, "--project", str(proj), "run", "--max-runs", str(args.max_runs),
                "--no-progress", "--cache-dir", str(cache), "--out", str(proj / "reports")]
        first = timed(base, env)
        again = timed(base, env)
        row = {"cases": n_case, "requirements": n_req, "first_s": round(first["wall_s"], 2),
               "first_per_case_ms": round(1e3 * first["wall_s"] / n_case, 1),
               "first_peak_mb": round(first["peak_rss_mb"]),
               "rerun_s": round(again["wall_s"], 2),
               "rerun_per_case_ms": round(1e3 * again["wall_s"] / n_case, 1),
               "rerun_peak_mb": round(again["peak_rss_mb"]), "exit": first["rc"],
               **sizes(proj / "reports", cache)}
        rows.append(row)
        print(json.dumps(row))
    if args.keep is None:
        shutil.rmtree(root, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
