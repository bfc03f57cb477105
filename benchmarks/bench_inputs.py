#!/usr/bin/env python3
"""Speed of a simulation's random inputs, beside the library code they replaced.

For one 310 s run at 1 kHz (medians over repeats, after warm-up, on this machine; freed
memory kept for reuse as in a run, ``sim.allocator``):

1. the disturbance (``sim.api.draw_disturbance``: jitter, spline, the exact normalisation's
   std, the focal plane and its values at the gyro times) and the sensor events
   (``sim.inputs.draw_sensor_inputs``: FSC schedule, gyro, from those values, as
   ``run_plan`` calls it) of SuperBIT (``exact`` normalisation) and GigaBIT (``expected``),
   the field rotation's std (a metric of every run), and the scenario preparation
   (``prepare``, a memo hit) next to a fresh design (``use_cache=False``);
2. each compiled piece against the library call it reproduces bit for bit (same draws, same
   numbers): numpy's unit normals, scipy's ``CubicSpline`` fit, numpy
   normals + ``scipy.signal.lfilter``, ``np.std`` of the evaluated calibration series,
   the focal plane + ``np.interp`` at the gyro times, ``np.interp`` + ``np.diff`` for the
   gyro's true rate, the numpy gyro model. The ratio library / ours is the speed-up of the
   compiled piece (numba's own ``rng.standard_normal()`` loop is shown for the normals).

Usage: ``python benchmarks/bench_inputs.py [--repeats 21] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

import bench_sim  # this folder (the script's own) is on sys.path

ROOT = Path(__file__).resolve().parents[1]


def median_time(fn, repeats: int) -> float:
    """:func:`bench_sim.median_time` after one warm-up call."""
    fn()
    return bench_sim.median_time(fn, repeats)


def scenario_inputs(repeats: int) -> dict:
    from fgs_verify.seeds import random_streams
    from fgs_verify.sim.allocator import keep_freed_memory
    from fgs_verify.sim.api import draw_disturbance, prepare_scenario
    from fgs_verify.sim.inputs import draw_sensor_inputs
    from fgs_verify.spec import load_model

    keep_freed_memory()   # as run_plan does: no page faults for the per-run arrays
    out = {}
    for name in ("superbit", "gigabit"):
        model = load_model(name, ROOT)
        kw = dict(controller="lqr", sensors="fsc+gyro", duration_s=310.0)
        plan = prepare_scenario(model, **kw)
        dist = draw_disturbance(plan, 1)
        out[f"{name}_disturbance_s"] = median_time(lambda p=plan: draw_disturbance(p, 2),
                                                   repeats)
        out[f"{name}_sensors_s"] = median_time(
            lambda p=plan, dist=dist: draw_sensor_inputs(
                p.spec.sensors, dist.focal_plane_arcsec, base_rate_hz=p.base_rate_hz,
                streams=random_streams(2), with_gyro=True, timing=p.sensor_timing,
                at_gyro_arcsec=dist.at_gyro_arcsec), repeats)
        out[f"{name}_rotation_std_s"] = median_time(
            lambda p=plan, dist=dist: dist.field_rotation_std_arcsec(p.window_start_tick),
            repeats)
        out[f"{name}_prepare_memo_s"] = median_time(
            lambda m=model, kw=kw: prepare_scenario(m, **kw), repeats)
        out[f"{name}_prepare_fresh_s"] = median_time(
            lambda m=model, kw=kw: prepare_scenario(m, use_cache=False, **kw),
            max(3, repeats // 4))
    return out


def pieces(repeats: int) -> dict:
    import scipy.signal
    from numba import njit
    from scipy.interpolate import CubicSpline

    from fgs_verify.disturbance.processes import add_filtered_noise, resonator
    from fgs_verify.disturbance.projection import projection_matrix
    from fgs_verify.disturbance.spline import Spline, fit_not_a_knot
    from fgs_verify.normals import standard_normals
    from fgs_verify.seeds import random_streams
    from fgs_verify.sensors import gyro_times_s, simulate_gyro
    from fgs_verify.sim.inputs import gyro_true_rate, interpolation_grid
    from fgs_verify.spec import load_model

    @njit
    def numba_normals(rng, buf):
        for k in range(buf.shape[0]):
            buf[k] = rng.standard_normal()

    out = {}
    g = np.random.default_rng(5)
    buf = np.empty(6 * 93_001)            # a run's gyro normals
    out["normals_numpy_s"] = median_time(lambda: g.standard_normal(out=buf), repeats)
    out["normals_numba_s"] = median_time(lambda: numba_normals(g, buf), repeats)
    out["normals_ours_s"] = median_time(lambda: standard_normals(g, buf), repeats)

    n_base = 15_501                     # 310 s at the 50 Hz base rate
    y = np.cumsum(np.random.default_rng(1).standard_normal((n_base, 3)), axis=0)
    x = np.arange(n_base) / 50.0
    out["spline_fit_scipy_s"] = median_time(lambda: CubicSpline(x, y, axis=0), repeats)
    out["spline_fit_ours_s"] = median_time(lambda: fit_not_a_knot(x, y), repeats)
    sp = Spline.fit(y, 50.0, 20)
    n_out = 310_001
    cal = projection_matrix(40.0)[:2]
    out["cal_std_numpy_s"] = median_time(
        lambda: np.std(sp.evaluate_mapped(n_out, cal, by_channel=True), axis=1), repeats)
    out["cal_std_ours_s"] = median_time(lambda: sp.window_std(n_out, cal), repeats)

    filt = resonator(0.4, 3.0, 50.0)
    rng = np.random.default_rng(2)
    z0 = np.zeros((3, filt.order))
    w = np.ones(3)
    acc = np.zeros((n_base, 3))
    out["filter_lfilter_s"] = median_time(
        lambda: scipy.signal.lfilter(filt.b, filt.a, rng.standard_normal((3, n_base)),
                                     axis=-1, zi=z0), repeats)
    out["filter_ours_s"] = median_time(
        lambda: add_filtered_noise(rng, filt.b, filt.a, z0, w, acc), repeats)

    n = 310_001
    d = np.cumsum(np.random.default_rng(3).standard_normal((n, 2)), axis=0)
    gspec = load_model("gigabit", ROOT).spec.sensors.gyro
    t_g = gyro_times_s(gspec, 310.0)
    dt_g = np.diff(t_g, prepend=t_g[0])
    ticks = np.arange(n) / 1000.0
    rate = np.empty((t_g.size, 2))

    def numpy_true_rate():
        d_at = np.column_stack([np.interp(t_g, ticks, d[:, a]) for a in range(2)])
        r = np.zeros_like(d_at)
        r[1:] = np.diff(d_at, axis=0) / dt_g[1:, None]
        r[0] = r[1]
        return r

    grid = interpolation_grid(n, 1000.0, t_g)   # seed-independent: once per scenario
    out["gyro_true_rate_numpy_s"] = median_time(numpy_true_rate, repeats)
    out["gyro_true_rate_ours_s"] = median_time(
        lambda: gyro_true_rate(d, 1000.0, t_g, dt_g, rate, grid), repeats)

    def numpy_plane():
        fp = sp.evaluate_mapped(n, cal)
        return fp, np.column_stack([np.interp(t_g, ticks, fp[:, a]) for a in range(2)])

    out["plane_points_numpy_s"] = median_time(numpy_plane, repeats)
    out["plane_points_ours_s"] = median_time(lambda: sp.evaluate_plane(n, cal, None, grid),
                                             repeats)

    def numpy_gyro():
        g = random_streams(4)["gyro"]
        dt = 1.0 / gspec.rate_hz
        k = t_g.size
        white = g.standard_normal((k, 2)) * (gspec.arw_arcsec_per_sqrt_s / math.sqrt(dt))
        e_gm = g.standard_normal((k, 2))
        e_rw = g.standard_normal((k, 2))
        phi = math.exp(-dt / gspec.bias_correlation_time_s)
        drive = e_gm * (gspec.bias_instability_arcsec_per_s * math.sqrt(1.0 - phi * phi))
        gm = scipy.signal.lfilter([1.0], [1.0, -phi], drive, axis=0)
        rw = np.cumsum(e_rw * gspec.rate_random_walk_arcsec_per_s_per_sqrt_s * math.sqrt(dt),
                       axis=0)
        return rate + (np.asarray(gspec.initial_bias_arcsec_per_s) + gm + rw) + white

    out["gyro_model_numpy_s"] = median_time(numpy_gyro, repeats)
    out["gyro_model_ours_s"] = median_time(
        lambda: simulate_gyro(gspec, t_s=t_g, true_rate_arcsec_per_s=rate,
                              rng=random_streams(4)["gyro"]), repeats)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=21, help="repeats per timing (median)")
    ap.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    a = ap.parse_args(argv)
    res = scenario_inputs(a.repeats)
    res.update(pieces(a.repeats))
    print(f"{'one 310 s run at 1 kHz':44s}{'SuperBIT':>12s}{'GigaBIT':>12s}")
    for label, key in (("disturbance (jitter, spline, projection)", "disturbance"),
                       ("sensor events (FSC schedule, gyro)", "sensors"),
                       ("field rotation std (metric)", "rotation_std"),
                       ("prepare_scenario, memo hit", "prepare_memo"),
                       ("prepare_scenario, fresh design", "prepare_fresh")):
        print(f"{label:44s}{res[f'superbit_{key}_s'] * 1e3:9.2f} ms"
              f"{res[f'gigabit_{key}_s'] * 1e3:9.2f} ms")
    print(f"\n{'piece (same numbers as the library)':44s}{'library':>12s}{'ours':>12s}"
          f"{'speed-up':>10s}")
    for label, lib, ours in (("unit normals, 558 006", "normals_numpy", "normals_ours"),
                             ("  (numba rng.standard_normal() loop)", "normals_numba",
                              "normals_ours"),
                             ("spline fit, 15 501 knots x 3", "spline_fit_scipy",
                              "spline_fit_ours"),
                             ("exact normalisation std, 2 x 310 001", "cal_std_numpy",
                              "cal_std_ours"),
                             ("resonator noise, 3 x 15 501", "filter_lfilter", "filter_ours"),
                             ("focal plane + values at 93 001 gyro times", "plane_points_numpy",
                              "plane_points_ours"),
                             ("gyro true rate (interp + diff)", "gyro_true_rate_numpy",
                              "gyro_true_rate_ours"),
                             ("gyro model, 93 001 x 2", "gyro_model_numpy", "gyro_model_ours")):
        li, ou = res[f"{lib}_s"], res[f"{ours}_s"]
        print(f"{label:44s}{li * 1e3:9.2f} ms{ou * 1e3:9.2f} ms{li / ou:9.1f}x")
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
