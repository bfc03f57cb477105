#!/usr/bin/env python3
"""Speed of the MIL simulator, side by side with the peer implementations in ../shared/bench.

Measures (medians over repeats, after warm-up, on this machine):

1. one 310 s ``fsc+gyro`` LQR run at 1 kHz: the kernel alone (metrics only, and with the
   per-tick signals stored) and the whole run (input generation + kernel + metrics), for
   GigaBIT and SuperBIT; the target is one run <= 15 ms, i.e. <= 2x the kernel;
2. a 100-seed Monte Carlo of that run, input generation included (``simulate_batch``,
   ``--jobs``), for SuperBIT (target <= 1.0 s) and GigaBIT (<= 1.2 s), and the same count of
   seeds of the numba peer (its inputs + its kernel, one process), as a ratio;
3. peak memory of a metrics-only Monte Carlo of 100 and of 1000 seeds (``--memory``; each in
   a fresh process, ``resource.getrusage`` of the process and of its workers): a streaming
   batch peaks within 10 % whatever the count;
4. the cold compile of each kernel variant (``--cold``; fresh processes with an empty
   ``NUMBA_CACHE_DIR``): the inputs (as a run makes them, with the field rotation's std;
   then what SuperBIT's exact normalisation adds), the LQR (LQI) variant with the shared
   sensor code, the P / PID variant, the general loop;
5. ``fgs-verify simulate --duration 300`` as a whole process (warm numba / LQR caches);
6. the peers (``reference_sim.py``: python-control ``input_output_response``, a per-step
   numpy loop, a numba kernel), imported from their folder or run as subprocesses, never
   copied. python-control is run on a shorter span and scaled linearly (it is ~50 s for
   300 s); the table says so.

Usage: ``python benchmarks/bench_sim.py [--repeats 7] [--mc-seeds 100] [--jobs 2]
[--peer-dir ../shared/bench] [--control-span 31] [--memory] [--cold] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MC_KW = dict(controller="lqr", sensors="fsc+gyro", duration_s=310.0)


def median_time(fn, repeats: int) -> float:
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def ours(repeats: int, mc_seeds: int, jobs: int) -> dict:
    from fgs_verify.api import simulate_batch
    from fgs_verify.campaign.executors import ExecutorSpec
    from fgs_verify.seeds import random_streams
    from fgs_verify.sim import Scenario
    from fgs_verify.sim.api import draw_disturbance, prepare_scenario, run_plan
    from fgs_verify.sim.inputs import draw_sensor_inputs
    from fgs_verify.sim.loop import run_loop
    from fgs_verify.spec import load_model

    out: dict = {}
    for name in ("gigabit", "superbit"):
        model = load_model(name, ROOT)
        plan = prepare_scenario(model, **MC_KW)
        d = draw_disturbance(plan, 1).focal_plane_arcsec
        inputs = draw_sensor_inputs(plan.spec.sensors, d, base_rate_hz=plan.base_rate_hz,
                                    streams=random_streams(1), with_gyro=True)

        def kernel(store: bool, plan=plan, d=d, inputs=inputs):
            return run_loop(plan.dfsm, plan.controller, d, sensors="fsc+gyro",
                            ticks_per_control=1, inputs=inputs, estimator=plan.estimator,
                            store=store, window_start_tick=plan.window_start_tick)

        kernel(False)  # warm-up: numba cache load
        run_plan(plan, 2, store_signals=False)
        out[f"{name}_kernel_310s_s"] = median_time(lambda: kernel(False), repeats)
        out[f"{name}_kernel_310s_stored_s"] = median_time(lambda: kernel(True), repeats)
        out[f"{name}_run_310s_with_inputs_s"] = median_time(
            lambda plan=plan: run_plan(plan, 2, store_signals=False), repeats)
        seeds = list(range(mc_seeds))
        sc = Scenario(**MC_KW)
        for j in sorted({1, jobs}):
            ex = ExecutorSpec("processes", j) if j > 1 else ExecutorSpec()
            with ex.open() as opened:
                simulate_batch(model, sc, seeds[:2], executor=opened)
                out[f"{name}_mc_{mc_seeds}_jobs{j}_s"] = median_time(
                    lambda model=model, seeds=seeds, sc=sc, opened=opened: simulate_batch(
                        model, sc, seeds, executor=opened), max(1, repeats // 3))
        out[f"{name}_residual_std_mas_lqr_fsc_gyro"] = [
            run_plan(plan, 1, store_signals=False).metrics[k]
            for k in ("residual_std_mas_x", "residual_std_mas_y")]
    return out


_PEAK = """
import json, resource, sys
from fgs_verify.api import Scenario, simulate_batch
from fgs_verify.campaign.executors import ExecutorSpec
from fgs_verify.spec import load_model
n, jobs = int(sys.argv[1]), int(sys.argv[2])
res = simulate_batch(load_model("gigabit", sys.argv[3]),
                     Scenario(controller="lqr", sensors="fsc+gyro", duration_s=310.0),
                     range(n), executor=ExecutorSpec("processes", jobs) if jobs > 1
                     else ExecutorSpec())
assert len(res) == n
print(json.dumps({"self_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "workers_mib": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024}))
"""


def peak_memory(counts: list[int], jobs: int) -> dict:
    """Peak RSS (MiB) of a metrics-only GigaBIT batch of each seed count, fresh process."""
    out = {}
    for n in counts:
        for j in sorted({1, jobs}):
            r = subprocess.run([sys.executable, "-c", _PEAK, str(n), str(j), str(ROOT)],
                               check=True, capture_output=True, text=True)
            peak = json.loads(r.stdout.strip().splitlines()[-1])
            out[f"peak_rss_{n}_seeds_jobs{j}_mib"] = max(peak["self_mib"], peak["workers_mib"])
    return out


_COLD = """
import json, sys, time
t0 = time.perf_counter()
from fgs_verify.seeds import random_streams
from fgs_verify.sim.api import draw_disturbance, prepare_scenario
from fgs_verify.sim.inputs import draw_sensor_inputs
from fgs_verify.sim.loop import run_loop
from fgs_verify.spec import load_model
model = load_model("gigabit", sys.argv[1])
out = {"import_s": time.perf_counter() - t0}
plans = {c: prepare_scenario(model, controller=c, sensors="fsc+gyro", duration_s=12.0)
         for c in ("lqr", "pid")}
t = time.perf_counter()   # a run's inputs and its field rotation std, as run_plan makes them
p = plans["lqr"]
dist = draw_disturbance(p, 1)
d = dist.focal_plane_arcsec
inp = draw_sensor_inputs(model.spec.sensors, d, base_rate_hz=1000, streams=random_streams(1),
                         with_gyro=True, timing=p.sensor_timing,
                         at_gyro_arcsec=dist.at_gyro_arcsec)
dist.field_rotation_std_arcsec(p.window_start_tick)
out["inputs_s"] = time.perf_counter() - t
exact = prepare_scenario(load_model("superbit", sys.argv[1]), controller="lqr",
                         sensors="fsc+gyro", duration_s=12.0)
t = time.perf_counter()   # what the exact normalisation adds (SuperBIT)
draw_disturbance(exact, 1)
out["inputs_exact_normalisation_s"] = time.perf_counter() - t
for key, ctl, flag in (("lqr_variant_and_sensor_code_s", "lqr", True),
                       ("pid_variant_s", "pid", True), ("general_variant_s", "lqr", False)):
    p = plans[ctl]
    t = time.perf_counter()
    run_loop(p.dfsm, p.controller, d, sensors="fsc+gyro", ticks_per_control=1, inputs=inp,
             estimator=p.estimator, window_start_tick=p.window_start_tick, specialise=flag)
    out[key] = time.perf_counter() - t
print(json.dumps(out))
"""


def cold_compile() -> dict:
    """Compile times from an empty numba cache, in the order a session meets them."""
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        r = subprocess.run([sys.executable, "-c", _COLD, str(ROOT)], env=env, check=True,
                           capture_output=True, text=True)
        cold = json.loads(r.stdout.strip().splitlines()[-1])
        r = subprocess.run([sys.executable, "-c", _COLD, str(ROOT)], env=env, check=True,
                           capture_output=True, text=True)
        warm = json.loads(r.stdout.strip().splitlines()[-1])
    return {f"cold_{k}": v for k, v in cold.items()} | {f"warm_{k}": v for k, v in warm.items()}


def cli_process(repeats: int) -> float:
    exe = Path(sys.executable).with_name("fgs-verify")
    cmd = [str(exe), "simulate", "--model", "superbit", "--duration", "300"]
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)  # warm caches
    return median_time(lambda: subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True),
                       repeats)


def peers(peer_dir: Path, repeats: int, control_span_s: float, mc_seeds: int) -> dict:
    sys.path.insert(0, str(peer_dir))  # the peers import each other lazily: keep it there
    import impl_numba
    import reference_sim as ref
    p = ref.FGSParams()
    model = ref.build_model(p)
    ctrl = ref.make_controller("lqr", model)
    inp = ref.make_inputs(p, 310.0, 1, "full", "realistic", 1.0)
    impl_numba.warmup(p, model, ctrl, inp)
    out = {"peer_numba_stored_s": median_time(lambda: impl_numba.simulate(p, model, ctrl, inp),
                                              repeats),
           "peer_numba_stats_s": median_time(
               lambda: impl_numba.simulate_stats(p, model, ctrl, inp), repeats),
           "peer_inputs_s": median_time(
               lambda: ref.make_inputs(p, 310.0, 2, "full", "realistic", 1.0), 3)}

    def peer_mc():  # the peer's Monte Carlo: its inputs and its kernel, seed by seed
        for s in range(mc_seeds):
            impl_numba.simulate_stats(p, model, ctrl,
                                      ref.make_inputs(p, 310.0, s, "full", "realistic", 1.0))

    out[f"peer_numba_mc_{mc_seeds}_s"] = median_time(peer_mc, max(1, repeats // 3))
    out["peer_numpy_s"] = median_time(lambda: ref.simulate("numpy", p, model, ctrl, inp), 1)
    short = ref.make_inputs(p, control_span_s, 1, "full", "realistic", 1.0)
    t = median_time(lambda: ref.simulate("python-control", p, model, ctrl, short), 1)
    out["peer_python_control_s_scaled"] = t * 310.0 / control_span_s
    out["peer_python_control_span_s"] = control_span_s
    # whole process of the numba peer (imports + JIT cache + inputs + run)
    script = str(peer_dir / "reference_sim.py")
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, script, "--controller", "lqr", "--duration", "300",
               "--impl", "numba", "--json", os.path.join(tmp, "o.json")]
        subprocess.run(cmd, cwd=peer_dir, check=True, capture_output=True)
        out["peer_numba_process_s"] = median_time(
            lambda: subprocess.run(cmd, cwd=peer_dir, check=True, capture_output=True),
            max(1, repeats // 2))
    return out


def _row(name: str, v: float, target: float | None, unit: str = "s") -> str:
    if unit == "MiB":
        return f"{name:58s}{v:9.1f} MiB"
    tgt = ""
    if target is not None:
        tgt = f"<= {target * 1e3:g} ms" if target < 1 else f"<= {target:g} s"
    flag = "" if target is None else ("  ok" if v <= target else "  MISSED")
    return f"{name:58s}{v * 1e3:9.1f} ms{tgt:>12s}{flag}"


def report(res: dict, a) -> None:
    n, j = a.mc_seeds, a.jobs
    print(f"{'measurement':58s}{'median':>12s}{'target':>12s}")
    for name, label in (("gigabit", "GigaBIT"), ("superbit", "SuperBIT")):
        k = res[f"{name}_kernel_310s_s"]
        print(_row(f"{label}: kernel, 310 s fsc+gyro LQR, metrics only", k, 0.010))
        print(_row(f"{label}: kernel, same, signals stored", res[f"{name}_kernel_310s_stored_s"],
                   None))
        run = res[f"{name}_run_310s_with_inputs_s"]
        print(_row(f"{label}: one run incl. inputs ({run / k:.2f}x the kernel)", run, 0.015))
        mc_target = 1.0 if name == "superbit" else 1.2
        for jj in sorted({1, j}):
            print(_row(f"{label}: Monte Carlo {n} seeds incl. inputs, jobs={jj}",
                       res[f"{name}_mc_{n}_jobs{jj}_s"], mc_target if jj == j else None))
    for key in sorted(k for k in res if k.startswith("peak_rss_")):
        print(_row(key.replace("_", " "), res[key], None, "MiB"))
    for key in sorted(k for k in res if k.startswith("cold_") or k.startswith("warm_")):
        print(_row(key.replace("_", " "), res[key], None))
    print(_row("fgs-verify simulate --duration 300 (process)", res["cli_simulate_300s_process_s"],
               3.0))
    if "peer_numba_stored_s" not in res:
        return
    k = res["gigabit_kernel_310s_s"]
    print(f"\n{'peer (../shared/bench, same machine, same run)':58s}{'median':>12s}"
          f"{'ratio peer/ours':>18s}")
    rows = [("numba kernel, trajectories stored", "peer_numba_stored_s",
             res["gigabit_kernel_310s_stored_s"]),
            ("numba kernel, statistics only", "peer_numba_stats_s", k),
            (f"numba peer Monte Carlo, {n} seeds incl. inputs (vs ours jobs=1)",
             f"peer_numba_mc_{n}_s", res[f"gigabit_mc_{n}_jobs1_s"]),
            (f"numba peer Monte Carlo, {n} seeds incl. inputs (vs ours jobs={j})",
             f"peer_numba_mc_{n}_s", res[f"gigabit_mc_{n}_jobs{j}_s"]),
            ("per-step numpy loop", "peer_numpy_s", k),
            (f"python-control input_output_response (x310/{a.control_span:g} s)",
             "peer_python_control_s_scaled", k),
            ("numba peer whole process (300 s)", "peer_numba_process_s",
             res["cli_simulate_300s_process_s"])]
    for name, key, ours_v in rows:
        print(f"{name:58s}{res[key] * 1e3:9.1f} ms{res[key] / ours_v:16.2f}x")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=7, help="repeats per timing (median)")
    ap.add_argument("--mc-seeds", type=int, default=100, help="Monte Carlo seeds")
    ap.add_argument("--jobs", type=int, default=2, help="Monte Carlo worker processes")
    ap.add_argument("--peer-dir", default=str(ROOT.parent / "shared" / "bench"),
                    help="folder with the peer reference_sim.py")
    ap.add_argument("--control-span", type=float, default=31.0,
                    help="seconds simulated by the python-control peer (scaled to 310 s)")
    ap.add_argument("--memory", action="store_true",
                    help="also measure peak RSS of 100- and 1000-seed batches (slow)")
    ap.add_argument("--cold", action="store_true",
                    help="also measure cold compile times from an empty numba cache (slow)")
    ap.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    a = ap.parse_args(argv)
    res = ours(a.repeats, a.mc_seeds, a.jobs)
    res["cli_simulate_300s_process_s"] = cli_process(max(3, a.repeats // 2))
    if a.memory:
        res.update(peak_memory([100, 1000], a.jobs))
    if a.cold:
        res.update(cold_compile())
    print("ours:", json.dumps(res, default=float), flush=True)
    peer_dir = Path(a.peer_dir)
    if (peer_dir / "reference_sim.py").is_file():
        res.update(peers(peer_dir, a.repeats, a.control_span, a.mc_seeds))
    report(res, a)
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=2, default=float))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
