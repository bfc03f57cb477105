"""Where the time of ``fgs-verify run`` goes (issue 24): one run, in this process, with
wall-clock spans and CPU times per stage, the worker processes' CPU, and the simulation
floor (not a test; nothing here judges).

    python benchmarks/profile_run.py [--no-cache] [--project DIR] [--kernel] [--json FILE]

``--no-cache``: ``run --no-cache`` (every run simulated, every figure drawn, the PDF typeset);
without it the default cached rerun (run it once first to fill the caches). The stages are
the project's own functions, wrapped here before the command runs; each span prints its
start and end (seconds since the interpreter started), its wall time and the CPU time of
the thread that ran it. The worker processes (the campaign's pool, the report's drawing
process, the fork server that preloads the simulation) are sampled with ``psutil`` (when
installed) every 0.25 s for their CPU time (a process's last < 0.25 s before it exits is
missed; the sampler's own CPU is printed as the thread ``profile-sampler``).

``--kernel``: afterwards, the CPU cost of one simulated run of each scenario the shipped
project plans (4 seeds each, in this process, kernels warm), times its runs, and the floor
that gives on 2 CPUs: the simulations alone, perfectly shared.

The machine is shared: quote CPU times (they hold under load far better than wall times)
and the load average printed first.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import json
import os
import re
import sys
import threading
import time
from pathlib import Path

T_START = time.perf_counter()
REPO = Path(__file__).resolve().parents[1]


def _process_age_s() -> float:
    """Seconds since this interpreter started (the imports before ``T_START`` included)."""
    try:
        import psutil

        return time.time() - psutil.Process().create_time()
    except ImportError:
        return time.perf_counter() - T_START


T0 = time.perf_counter() - _process_age_s()   # perf_counter value at process start

#: (dotted module, attribute path, label): the stages wrapped with a span.
STAGES = [
    ("fgs_verify.verify.project", "load_project", "load + validate the project"),
    ("fgs_verify.report.document", "load_document_settings", "document settings"),
    ("fgs_verify.api", "project_trades", "trade results (design guidance)"),
    ("fgs_verify.api", "run_verification", "run_verification (all)"),
    ("fgs_verify.verify.runner", "run_cases", "run_cases"),
    ("fgs_verify.verify.runner", "plan_cases", "planning"),
    ("fgs_verify.verify.runner", "scenario_products", "scenario products"),
    ("fgs_verify.verify.runner", "engine_records", "campaign (cache + simulations)"),
    ("fgs_verify.verify.runner", "_static_outcomes", "cases without simulation (optics)"),
    ("fgs_verify.verify.consistency", "requirement_consistency", "requirement consistency"),
    ("fgs_verify.campaign.engine", "_plan_runs", "run keys"),
    ("fgs_verify.campaign.engine", "_prepare", "prepare scenario"),
    ("fgs_verify.campaign.engine", "_simulate", "simulate (pool)"),
    ("fgs_verify.campaign.engine", "_collect", "collect + store records"),
    ("fgs_verify.campaign.executors", "ProcessExecutor._new_pool", "new process pool"),
    ("fgs_verify.campaign.executors", "ProcessExecutor.map", "pool map"),
    ("fgs_verify.campaign.executors", "ProcessExecutor.close", "pool close"),
    ("fgs_verify.verify.results", "build_results", "build results document"),
    ("fgs_verify.credibility.attach", "attach_credibility", "validation cases + credibility"),
    ("fgs_verify.validation.cases", "run_validation_case", "validation case (simulate)"),
    ("fgs_verify.validation.cache", "cached_validation_case", "validation case (cached?)"),
    ("fgs_verify.trace.document", "check_results", "check results document"),
    ("fgs_verify.report.writer", "publish_reports", "publish reports (all)"),
    ("fgs_verify.report.view", "build_view", "report view"),
    ("fgs_verify.report.figures", "render_figures", "figures (all)"),
    ("fgs_verify.report.figures", "draw_batch", "draw figures here"),
    ("fgs_verify.report.figures", "rasterise_svgs", "rasterise SVGs (typst)"),
    ("fgs_verify.report.html", "render_html", "HTML"),
    ("fgs_verify.report.pdf", "render_pdf", "PDF (typst)"),
    ("fgs_verify.report.tables", "render_json", "results.json"),
    ("fgs_verify.report.writer", "write_atomically", "write the set"),
    ("fgs_verify.report.render_worker", "_preload_matplotlib", "matplotlib preload"),
    ("fgs_verify.report.render_worker", "RenderWorker.start", "start render worker"),
    ("fgs_verify.report.render_worker", "RenderWorker.close", "close render worker"),
]
#: Functions called often: totals only (count, wall, CPU).
COUNTED = [
    ("fgs_verify.campaign.cache", "ResultCache.get", "cache reads"),
    ("fgs_verify.campaign.cache", "ResultCache.put", "cache writes"),
]

SPANS: list[dict] = []
COUNTS: dict[str, list[float]] = {}
PIDS: dict[int, str] = {}


def _now() -> float:
    return time.perf_counter() - T0


def _wrap(fn, label: str, counted: bool):
    @functools.wraps(fn)
    def inner(*args, **kwargs):
        w, c = _now(), time.thread_time()
        try:
            return fn(*args, **kwargs)
        finally:
            dw, dc = _now() - w, time.thread_time() - c
            if counted:
                acc = COUNTS.setdefault(label, [0, 0.0, 0.0])
                acc[0] += 1
                acc[1] += dw
                acc[2] += dc
            else:
                SPANS.append({"label": label, "thread": threading.current_thread().name,
                              "start": w, "end": w + dw, "cpu": dc})
    return inner


def _install() -> None:
    for table, counted in ((STAGES, False), (COUNTED, True)):
        for mod, attr, label in table:
            owner = importlib.import_module(mod)
            *path, name = attr.split(".")
            for p in path:
                owner = getattr(owner, p)
            setattr(owner, name, _wrap(getattr(owner, name), label, counted))
    from fgs_verify.campaign import executors
    from fgs_verify.report import render_worker

    def remember(pool, role: str) -> None:
        for pid in list(getattr(pool, "_processes", None) or {}):
            PIDS[pid] = role

    close_ex, close_rw = executors.ProcessExecutor.close, render_worker.RenderWorker.close

    def ex_close(self):
        if self._pool is not None:
            remember(self._pool, "campaign worker")
        return close_ex(self)

    def rw_close(self):
        if self._pool is not None:
            remember(self._pool, "report worker")
        return close_rw(self)

    executors.ProcessExecutor.close, render_worker.RenderWorker.close = ex_close, rw_close


class ChildSampler(threading.Thread):
    """Samples the CPU time of every descendant process (psutil), keeping the last seen."""

    def __init__(self, period_s: float = 0.25) -> None:
        super().__init__(daemon=True, name="profile-sampler")
        self.period_s, self.cpu, self.name_of, self.first = period_s, {}, {}, {}
        self.threads: dict[int, float] = {}
        self.thread_name: dict[int, str] = {}
        self._halt = threading.Event()
        try:
            import psutil

            self.me = psutil.Process()
        except ImportError:
            self.me = None

    def run(self) -> None:
        while self.me is not None and not self._halt.is_set():
            names = {t.native_id: t.name for t in threading.enumerate()}
            try:
                for t in self.me.threads():
                    self.threads[t.id] = t.user_time + t.system_time
                    if t.id not in self.thread_name or t.id in names:
                        self.thread_name[t.id] = names.get(t.id, self.thread_name.get(
                            t.id, "native (not a Python thread: typst, numba, ...)"))
            except Exception:
                pass
            for p in self.me.children(recursive=True):
                try:
                    t = p.cpu_times()
                    self.cpu[p.pid] = t.user + t.system
                    if p.pid not in self.name_of:
                        cmd = " ".join(p.cmdline())
                        self.name_of[p.pid] = ("fork server (simulation preload)"
                                               if "forkserver" in cmd else
                                               "resource tracker" if "resource_tracker" in cmd
                                               else "worker")
                        self.first[p.pid] = _now()
                except Exception:
                    pass
            time.sleep(self.period_s)

    def stop(self) -> None:
        self._halt.set()
        self.join()


def _kernel_floor(project: Path) -> list[str]:
    """Per-run CPU of each planned scenario, in this process (module docstring)."""
    from fgs_verify.campaign.tasks import SimTask, run_task, warm_plans, warm_up
    from fgs_verify.sim.api import prepare_scenario
    from fgs_verify.verify.builtin import default_registry
    from fgs_verify.verify.planning import plan_cases, scenario_products
    from fgs_verify.verify.project import load_project

    p = load_project(project)
    cases = list(p.cases.values())
    plans, needs = plan_cases(p, default_registry(), cases, None)
    products = scenario_products(p, cases, plans)
    prepared = {k: prepare_scenario(p.models[k.model], k) for k in needs}
    warm_up(warm_plans(list(prepared.values())))
    lines, total, runs = [], 0.0, 0
    for k, seeds in needs.items():
        sp = products.get(k)
        prods = tuple(sp.products.values()) if sp else ()
        n = min(4, len(seeds))
        c = time.process_time()
        run_task(SimTask(prepared[k], tuple(seeds[:n]), tuple(prods for _ in range(n))))
        per = (time.process_time() - c) / n
        total += per * len(seeds)
        runs += len(seeds)
        lines.append(f"  {per * 1e3:7.1f} ms/run x {len(seeds):4d} runs  {k.label()[:80]}")
    lines.append(f"  simulations: {runs} runs, {total:.2f} CPU s; floor on 2 CPUs "
                 f"{total / 2:.2f} s (perfect sharing)")
    return lines


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-cache", action="store_true", help="profile run --no-cache")
    ap.add_argument("--project", type=Path, default=Path("."), help="the project (default: .)")
    ap.add_argument("--out", type=Path, default=None, help="--out of the run (default: temp)")
    ap.add_argument("--kernel", action="store_true", help="also the simulation floor")
    ap.add_argument("--json", type=Path, default=None, help="write the spans as JSON")
    args = ap.parse_args()
    load = " ".join(f"{x:.1f}" for x in os.getloadavg())
    import tempfile

    t_imp = _now()
    c_imp = time.process_time()
    from fgs_verify import cli

    _install()
    imports = (_now() - t_imp, time.process_time() - c_imp)
    out = args.out or Path(tempfile.mkdtemp(prefix="fgs-profile-"))
    argv = ["run", "--project", str(args.project), "--out", str(out), "--no-progress"]
    if args.no_cache:
        argv.append("--no-cache")
    sampler = ChildSampler()
    sampler.start()
    t_run, c_run = _now(), time.process_time()
    import contextlib
    import io

    with contextlib.redirect_stdout(io.StringIO()):
        code = cli.main(argv)
    t_end, c_end = _now(), time.process_time()
    sampler.stop()
    print(f"load average before: {load}; exit {code}; mode "
          f"{'run --no-cache' if args.no_cache else 'cached rerun'}")
    print(f"interpreter start -> profiler start {T_START - T0:.3f} s; import fgs_verify.cli + "
          f"wrappers {imports[0]:.3f} s wall ({imports[1]:.3f} CPU)")
    print(f"cli.main: {t_run:.3f} -> {t_end:.3f} s = {t_end - t_run:.3f} s wall; this "
          f"process {c_end - c_run:.3f} CPU s (all threads)")
    print(f"{'start':>7} {'end':>7} {'wall':>7} {'cpu':>7}  stage [thread]")
    for s in sorted(SPANS, key=lambda s: s["start"]):
        th = "" if s["thread"] == "MainThread" else f" [{s['thread']}]"
        print(f"{s['start']:7.3f} {s['end']:7.3f} {s['end'] - s['start']:7.3f} "
              f"{s['cpu']:7.3f}  {s['label']}{th}")
    for label, (n, w, c) in COUNTS.items():
        print(f"{'':15} {w:7.3f} {c:7.3f}  {label}: {n} calls")
    roles: dict[str, list[float]] = {}
    for pid, cpu in sampler.cpu.items():
        role = PIDS.get(pid, sampler.name_of.get(pid, "?"))
        roles.setdefault(role, []).append(cpu)
    for role, cpus in sorted(roles.items()):
        print(f"child processes: {role}: {len(cpus)} process(es), "
              f"{sum(cpus):.3f} CPU s ({', '.join(f'{c:.2f}' for c in cpus)})")
    by_name: dict[str, list[float]] = {}
    for tid, cpu in sampler.threads.items():
        name = re.sub(r"[-_]\d+(_\d+)?$", "", sampler.thread_name.get(tid, "?"))
        by_name.setdefault(name, []).append(cpu)
    for name, cpus in sorted(by_name.items(), key=lambda kv: -sum(kv[1])):
        print(f"this process, threads {name}: {len(cpus)}, {sum(cpus):.3f} CPU s")
    if args.kernel:
        print("simulation cost (this process, kernels warm):")
        print("\n".join(_kernel_floor(args.project)))
    if args.json:
        args.json.write_text(json.dumps({"spans": SPANS, "counts": COUNTS,
                                         "children": roles}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
