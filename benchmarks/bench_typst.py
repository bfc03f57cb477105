"""Issue 24: the whole run, the PDF alone and the re-render, this tree against a base tree
(default: the previous main, e55025e, WeasyPrint), paired and alternated (not a test).

    python benchmarks/bench_typst.py [--base /work/wt/base] [--pairs 3] [--what run,pdf,report]

* ``run``: ``fgs-verify run --no-cache`` of the shipped project (every run simulated, every
  figure drawn, both documents), whole process, wall time; pairs alternate which tree goes
  first; also this tree with ``FGS_VERIFY_RENDER_WORKER=0`` (one process for the report)
  when ``--worker`` is given;
* ``cached``: the default rerun (result, figure and PDF caches warm);
* ``pdf``: the PDF alone in a warm process from the drawn figures (median of 5 renders):
  Typst here, WeasyPrint in the base tree;
* ``report``: ``fgs-verify report results.json`` with the figure cache warm.

Each line states the load average before it (the machine is shared); quote medians.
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

HERE = Path(__file__).resolve().parents[1]
FGS = [sys.executable, "-m", "fgs_verify"]

#: The PDF alone, warm: figures drawn first, then the PDF rendered 5 times (median printed).
PDF_HERE = r"""
import json, statistics, sys, time
from fgs_verify.report.view import build_view
from fgs_verify.report import figures, pdf
view = build_view(json.load(open(sys.argv[1])))
svgs = {k: f.print_svg for k, f in figures.render_figures(view.figures, ["print"]).items()}
times = []
for _ in range(5):
    t = time.perf_counter(); out = pdf.render_pdf(view, svgs); times.append(time.perf_counter() - t)
print(json.dumps({"pdf_s": statistics.median(times), "bytes": len(out)}))
"""
PDF_BASE = r"""
import json, statistics, sys, time
from fgs_verify.report.view import build_view
from fgs_verify.report import figures, html
from fgs_verify.report.figure_source import FigureMemory
from fgs_verify.report.pdf import render_pdf, pdf_backend_notes
view = build_view(json.load(open(sys.argv[1])))
figs = figures.render_figures(view.figures, ["print"])
doc = html.render_html(view, "print")
pdf_backend_notes()
times = []
for _ in range(5):
    t = time.perf_counter()
    out = render_pdf(doc, FigureMemory({k: f.print_png for k, f in figs.items()}))
    times.append(time.perf_counter() - t)
print(json.dumps({"pdf_s": statistics.median(times), "bytes": len(out)}))
"""


def _load() -> str:
    return " ".join(f"{x:.1f}" for x in os.getloadavg())


def _env(tree: Path, **extra: str) -> dict:
    return {**os.environ, "PYTHONPATH": str(tree / "src"), **extra}


def _timed(cmd: list[str], tree: Path, **extra: str) -> float:
    t = time.perf_counter()
    subprocess.run(cmd, cwd=tree, env=_env(tree, **extra), stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL, check=False)
    return time.perf_counter() - t


def _pairs(label: str, pairs: int, runs: dict[str, tuple[list[str], Path, dict]]) -> dict:
    names = list(runs)
    got: dict[str, list[float]] = {n: [] for n in names}
    for i in range(pairs):
        order = names if i % 2 == 0 else names[::-1]
        for n in order:
            cmd, tree, extra = runs[n]
            load = _load()
            got[n].append(_timed(cmd, tree, **extra))
            print(f"{label} {n:<22} {got[n][-1]:6.2f} s  (load {load})", flush=True)
    med = {n: statistics.median(v) for n, v in got.items()}
    print(f"{label} medians: " + ", ".join(f"{n} {m:.2f} s" for n, m in med.items()), flush=True)
    return med


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", type=Path, default=Path("/work/wt/base"))
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--what", default="run,cached,pdf,report")
    ap.add_argument("--worker", action="store_true",
                    help="also this tree without the report worker")
    a = ap.parse_args(argv)
    what = set(a.what.split(","))
    tmp = Path(tempfile.mkdtemp(prefix="bench-typst-"))
    out_here, out_base = tmp / "here", tmp / "base"
    try:
        if "run" in what:
            runs = {"this tree": ([*FGS, "run", "--no-cache", "--no-progress", "--out",
                                   str(out_here)], HERE, {}),
                    "base": ([*FGS, "run", "--no-cache", "--no-progress", "--out",
                              str(out_base)], a.base, {})}
            if a.worker:
                runs["this tree, no worker"] = (runs["this tree"][0], HERE,
                                                {"FGS_VERIFY_RENDER_WORKER": "0"})
            med = _pairs("run --no-cache", a.pairs, runs)
            print(f"ratio this/base {med['this tree'] / med['base']:.2f}")
        if "cached" in what:   # private cache folders, filled by an untimed first run
            runs = {}
            for name, tree, out in (("this tree", HERE, out_here), ("base", a.base, out_base)):
                cmd = [*FGS, "run", "--no-progress", "--cache-dir", str(tmp / f"cache-{out.name}"),
                       "--out", str(out)]
                _timed(cmd, tree)
                runs[name] = (cmd, tree, {})
            _pairs("run (cached)", a.pairs, runs)
        results = out_here / "results.json"
        if not results.is_file():
            subprocess.run([*FGS, "run", "--no-progress", "--format", "json", "--out",
                            str(out_here)], cwd=HERE, env=_env(HERE), check=False,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        if "pdf" in what:
            for name, tree, code in (("this tree (Typst)", HERE, PDF_HERE),
                                     ("base (WeasyPrint)", a.base, PDF_BASE)):
                load = _load()
                res = subprocess.run([sys.executable, "-c", code, str(results)], cwd=tree,
                                     env=_env(tree), capture_output=True, text=True)
                if res.returncode:
                    print(f"pdf {name}: failed: {res.stderr.strip()[-300:]}")
                    continue
                r = json.loads(res.stdout)
                print(f"pdf alone, warm  {name:<20} {r['pdf_s']:.3f} s, "
                      f"{r['bytes'] / 1e6:.2f} MB  (load {load})", flush=True)
        if "report" in what:
            copy = tmp / "rerender"
            copy.mkdir(exist_ok=True)
            shutil.copy(results, copy / "results.json")
            cmd = [*FGS, "report", str(copy / "results.json"), "--cache-dir",
                   str(tmp / "cache-report")]
            _timed(cmd, HERE)   # fills the figure cache
            _pairs("report (cache warm)", a.pairs, {"this tree": (cmd, HERE, {})})
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
