"""Speed and size of the reports rendered from a results document (not a test; by hand).

    python benchmarks/bench_report.py [--results FILE] [--repeat 5] [--baseline REV|none]

Without ``--results`` it first runs ``fgs-verify run --format json`` on the shipped project
(a minute when numba's cache is cold). It then prints, as medians over ``--repeat`` runs:

* ``render_all`` for ``html``, ``pdf`` and all five outputs in a warm process, and all five
  with the figure cache filled (the rerun with nothing changed);
* one whole fresh process rendering all five (imports, matplotlib's and Typst's first-use
  costs included: what ``fgs-verify run`` pays), split into its phases;
* the same document rendered by the report package of git revision ``--baseline`` (default
  ``f1a3ae2``, the implementation before issue 14), extracted into a temporary package, and
  the ratio;
* sizes: report.html, report.pdf and its page count, distinct figures / places shown.

Before issue 14 (measured on this 2-core machine, 2026-12-15, inside ``fgs-verify run``):
24 matplotlib figures in ~5.3 s (the same figures drawn again per requirement), WeasyPrint
~6.9 s for a 33-page PDF of 1.47 MB, report.html 3.0 MB (25 data URIs, 21 distinct).
Run on a quiet machine and quote medians; the machine is shared while others work.
"""

from __future__ import annotations

import argparse
import importlib
import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BASELINE_REV = "f1a3ae2"
FORMATS = ("html", "pdf", "junit", "json", "csv")

#: A whole fresh process: imports and first-use costs included. Prints JSON phase times.
FRESH = r"""
import json, resource, sys, time
t = [time.perf_counter()]
from fgs_verify.report.view import build_view
from fgs_verify.report import figures, html as html_mod
results = json.load(open(sys.argv[1]))
t.append(time.perf_counter())
view = build_view(results)
t.append(time.perf_counter())
import matplotlib.figure, matplotlib.backends.backend_agg
t.append(time.perf_counter())
figs = figures.render_figures(view.figures)
t.append(time.perf_counter())
html = html_mod.render_html(view, figs)
t.append(time.perf_counter())
import typst
from fgs_verify.report.pdf import render_pdf
t.append(time.perf_counter())
pdf = render_pdf(view, {k: f.print_svg for k, f in figs.items()})
t.append(time.perf_counter())
from fgs_verify.report.junit import render_junit
from fgs_verify.report.tables import render_csv, render_json
render_junit(results); render_csv(results); render_json(results)
t.append(time.perf_counter())
names = ("import report + read json", "view", "matplotlib import",
         "figures (draw; svg + raster)", "html template", "typst import", "pdf (typst)",
         "junit + json + csv")
out = {n: b - a for n, a, b in zip(names, t, t[1:])}
ru = resource.getrusage(resource.RUSAGE_SELF)
out["total wall"] = t[-1] - t[0]
out["total cpu (user + sys)"] = ru.ru_utime + ru.ru_stime
print(json.dumps(out))
"""


def _median_time(fn, repeat: int) -> tuple[float, float, float]:
    """(median wall s, min wall s, median CPU s of this process)."""
    ts, cpu = [], []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        fn()
        ts.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return statistics.median(ts), min(ts), statistics.median(cpu)


def _results_file(path: str | None, tmp: Path) -> Path:
    if path:
        return Path(path)
    out = tmp / "run"
    print("running fgs-verify run --format json on the shipped project ...", flush=True)
    subprocess.run([sys.executable, "-m", "fgs_verify", "--project", str(REPO), "run",
                    "--out", str(out), "--format", "json", "--no-progress"],
                   check=False, capture_output=True)
    f = out / "results.json"
    if not f.is_file():
        raise SystemExit("fgs-verify run wrote no results.json")
    return f


def _baseline(rev: str, tmp: Path):
    """``render_all`` of the report package at git ``rev`` (None if it cannot be loaded)."""
    name = "fgs_verify_report_baseline"
    pkg = tmp / name
    try:
        listing = subprocess.run(["git", "ls-tree", "-r", "--name-only", rev,
                                  "src/fgs_verify/report/"], cwd=REPO, check=True,
                                 capture_output=True, text=True).stdout.split()
        for path in listing:
            text = subprocess.run(["git", "show", f"{rev}:{path}"], cwd=REPO, check=True,
                                  capture_output=True, text=True).stdout
            target = pkg / Path(path).relative_to("src/fgs_verify/report")
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(text.replace('"fgs_verify.report"', f'"{name}"'))
        sys.path.insert(0, str(tmp))
        return importlib.import_module(f"{name}.writer").render_all
    except Exception as exc:   # a benchmark reports and goes on
        print(f"baseline {rev}: not available ({exc})")
        return None


def _pages(pdf: bytes) -> int:
    import io

    import pypdf

    return len(pypdf.PdfReader(io.BytesIO(pdf)).pages)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", help="a results.json (default: run the shipped project)")
    ap.add_argument("--repeat", type=int, default=5, help="timed runs per row (default 5)")
    ap.add_argument("--baseline", default=BASELINE_REV,
                    help=f"git revision of the old report package (default {BASELINE_REV}; "
                         "'none' to skip)")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="bench-report-"))
    try:
        _run(args, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _run(args, tmp: Path) -> None:
    from fgs_verify.report import render_all
    from fgs_verify.report.view import build_view

    path = _results_file(args.results, tmp)
    results = json.loads(path.read_text())
    view = build_view(results)
    places = sum(len(c.figures) for r in view.requirements for c in r.cases) + bool(
        view.margin_figure)
    print(f"results: {path} ({len(results['cases'])} cases, {len(results['scenarios'])} "
          f"scenarios); figures: {len(view.figures)} distinct, shown in {places} places")

    render_all(results, FORMATS)   # warm: imports, fonts, numba-free
    rows: dict[str, tuple[float, float, float]] = {}
    for label, formats in (("html", ["html"]), ("pdf", ["pdf"]), ("all five", FORMATS)):
        rows[label] = _median_time(lambda f=formats: render_all(results, f), args.repeat)
    cache = tmp / "figure-cache"
    render_all(results, FORMATS, figure_cache_dir=cache)
    rows["all five, figure cache filled"] = _median_time(
        lambda: render_all(results, FORMATS, figure_cache_dir=cache), args.repeat)

    fresh = [json.loads(subprocess.run([sys.executable, "-c", FRESH, str(path)], check=True,
                                       capture_output=True, text=True).stdout.splitlines()[-1])
             for _ in range(max(1, min(args.repeat, 3)))]
    phases = {k: statistics.median(f[k] for f in fresh) for k in fresh[0]}

    print(f"\n{'render_all (warm process)':<44}{'median s':>10}{'min s':>8}{'cpu s':>8}")
    for label, (med, lo, cpu) in rows.items():
        print(f"{label:<44}{med:>10.2f}{lo:>8.2f}{cpu:>8.2f}")
    print(f"\n{'fresh process, all five: phase':<44}{'median s':>10}")
    for k, v in phases.items():
        print(f"{k:<44}{v:>10.2f}")

    if args.baseline != "none":
        old = _baseline(args.baseline, tmp)
        if old is not None:
            old(results, FORMATS)
            med_old, lo_old, cpu_old = _median_time(lambda: old(results, FORMATS),
                                                    max(1, args.repeat // 2))
            new, _, cpu_new = rows["all five"]
            print(f"\nbaseline {args.baseline}, all five (warm): median {med_old:.2f} s, min "
                  f"{lo_old:.2f} s, cpu {cpu_old:.2f} s -> old / new = {med_old / new:.1f}x "
                  f"(cpu {cpu_old / cpu_new:.1f}x)")
            old_html = old(results, ["html"])["report.html"]
            print(f"baseline report.html {len(old_html) / 1e6:.2f} MB")

    files = render_all(results, ["html", "pdf"])
    print(f"\nreport.html {len(files['report.html']) / 1e6:.2f} MB (target < 1.5 MB), "
          f"report.pdf {len(files['report.pdf']) / 1e6:.2f} MB (target <= 1.5 MB), "
          f"{_pages(files['report.pdf'])} pages")


if __name__ == "__main__":
    main()
