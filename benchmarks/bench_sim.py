#!/usr/bin/env python3
"""Speed of the MIL simulator, side by side with the peer implementations in ../shared/bench.

Measures (medians over repeats, after warm-up, on this machine):

1. one 310 s ``fsc+gyro`` LQR run at 1 kHz: the kernel alone (metrics only, and with the
   per-tick signals stored) and the whole run (input generation + kernel + metrics);
2. a 100-seed Monte Carlo of that run, input generation included (``simulate_batch``);
3. ``fgs-verify simulate --duration 300`` as a whole process (warm numba / LQR caches);
4. the peers (``reference_sim.py``: python-control ``input_output_response``, a per-step
   numpy loop, a numba kernel), imported from their folder or run as subprocesses, never
   copied. python-control is run on a shorter span and scaled linearly (it is ~50 s for
   300 s); the table says so.

Usage: ``python benchmarks/bench_sim.py [--repeats 7] [--mc-seeds 100] [--jobs 2]
[--peer-dir ../shared/bench] [--control-span 31] [--quick]``.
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


def median_time(fn, repeats: int) -> float:
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def ours(repeats: int, mc_seeds: int, jobs: int) -> dict:
    from fgs_verify.seeds import random_streams
    from fgs_verify.sim import simulate_batch
    from fgs_verify.sim.api import draw_disturbance, prepare_scenario, run_plan
    from fgs_verify.sim.inputs import draw_sensor_inputs
    from fgs_verify.sim.loop import run_loop
    from fgs_verify.spec import load_model

    model = load_model("superbit", ROOT)
    plan = prepare_scenario(model, controller="lqr", sensors="fsc+gyro", duration_s=310.0)
    d = draw_disturbance(plan, 1).focal_plane_arcsec
    inputs = draw_sensor_inputs(plan.spec.sensors, d, base_rate_hz=plan.base_rate_hz,
                                streams=random_streams(1), with_gyro=True)

    def kernel(store: bool):
        return run_loop(plan.dfsm, plan.controller, d, sensors="fsc+gyro", ticks_per_control=1,
                        inputs=inputs, estimator=plan.estimator, store=store,
                        window_start_tick=plan.window_start_tick)

    kernel(False)  # warm-up: numba cache load
    out = {"kernel_310s_fsc_gyro_lqr_s": median_time(lambda: kernel(False), repeats),
           "kernel_310s_stored_s": median_time(lambda: kernel(True), repeats),
           "run_310s_with_inputs_s": median_time(lambda: run_plan(plan, 2, store_signals=False),
                                                 repeats)}
    seeds = list(range(mc_seeds))
    kw = dict(controller="lqr", sensors="fsc+gyro", duration_s=310.0)
    simulate_batch(model, seeds=seeds[:2], jobs=jobs, **kw)
    out[f"mc_{mc_seeds}_seeds_jobs{jobs}_s"] = median_time(
        lambda: simulate_batch(model, seeds=seeds, jobs=jobs, **kw), max(1, repeats // 3))
    out["residual_std_mas_lqr_fsc_gyro"] = [run_plan(plan, 1, store_signals=False).metrics[k]
                                            for k in ("residual_std_mas_x", "residual_std_mas_y")]
    return out


def cli_process(repeats: int) -> float:
    exe = Path(sys.executable).with_name("fgs-verify")
    cmd = [str(exe), "simulate", "--model", "superbit", "--duration", "300"]
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)  # warm caches
    return median_time(lambda: subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True),
                       repeats)


def peers(peer_dir: Path, repeats: int, control_span_s: float) -> dict:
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


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=7, help="repeats per timing (median)")
    ap.add_argument("--mc-seeds", type=int, default=100, help="Monte Carlo seeds")
    ap.add_argument("--jobs", type=int, default=2, help="Monte Carlo worker processes")
    ap.add_argument("--peer-dir", default=str(ROOT.parent / "shared" / "bench"),
                    help="folder with the peer reference_sim.py")
    ap.add_argument("--control-span", type=float, default=31.0,
                    help="seconds simulated by the python-control peer (scaled to 310 s)")
    ap.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    a = ap.parse_args(argv)
    res = ours(a.repeats, a.mc_seeds, a.jobs)
    res["cli_simulate_300s_process_s"] = cli_process(max(3, a.repeats // 2))
    print("ours:", json.dumps(res, default=float), flush=True)
    peer_dir = Path(a.peer_dir)
    if (peer_dir / "reference_sim.py").is_file():
        res.update(peers(peer_dir, a.repeats, a.control_span))
    k = res["kernel_310s_fsc_gyro_lqr_s"]
    rows = [("kernel, 310 s fsc+gyro LQR, metrics only", k, 0.010),
            ("kernel, same, signals stored", res["kernel_310s_stored_s"], None),
            ("one run incl. input generation", res["run_310s_with_inputs_s"], None),
            (f"Monte Carlo {a.mc_seeds} seeds, jobs={a.jobs}, incl. inputs",
             res[f"mc_{a.mc_seeds}_seeds_jobs{a.jobs}_s"], 5.0),
            ("fgs-verify simulate --duration 300 (process)", res["cli_simulate_300s_process_s"],
             3.0)]
    print(f"{'measurement':52s}{'median':>12s}{'target':>10s}")
    for name, v, target in rows:
        tgt = (f"<= {target * 1e3:g} ms" if target < 1 else f"<= {target:g} s") if target else ""
        flag = "" if target is None else ("  ok" if v <= target else "  MISSED")
        print(f"{name:52s}{v * 1e3:10.1f} ms{tgt:>10s}{flag}")
    if "peer_numba_stored_s" in res:
        print(f"\n{'peer (../shared/bench, same machine, same run)':52s}{'median':>12s}"
              f"{'ratio peer/ours':>18s}")
        for name, key, ours_v in [
                ("numba kernel, trajectories stored", "peer_numba_stored_s",
                 res["kernel_310s_stored_s"]),
                ("numba kernel, statistics only", "peer_numba_stats_s", k),
                ("per-step numpy loop", "peer_numpy_s", k),
                (f"python-control input_output_response (x310/{a.control_span:g} s)",
                 "peer_python_control_s_scaled", k),
                ("numba peer whole process (300 s)", "peer_numba_process_s",
                 res["cli_simulate_300s_process_s"])]:
            print(f"{name:52s}{res[key] * 1e3:10.1f} ms{res[key] / ours_v:16.2f}x")
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=2, default=float))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
