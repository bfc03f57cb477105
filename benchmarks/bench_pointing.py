"""Speed of the pointing statistics beside one Monte Carlo run (not a test; run by hand).

    .venv/bin/python benchmarks/bench_pointing.py [--repeats 30] [--run-ms 15]

On a 310 s residual at 1 kHz (310 001 x 2 samples) times ``index_values`` for RPE, MPE
and APE with disjoint 310 s windows (the exposure) and sliding 10 s windows with a 1 s step,
for every axis and for the single axis a criterion uses (both-max); the same windows with
numpy ``cumsum`` prefix sums (the vectorised alternative); the verdict of 59 runs. Prints
medians in ms and the ratio to one simulated run of ``--run-ms`` ms (the issue's budget is
<= 10 %).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from fgs_verify.pointing.indices import index_values
from fgs_verify.pointing.statistics import verdict_from_windows
from fgs_verify.pointing.windows import WindowSpec, make_windows, moments_numpy

N = 310_001
RATE = 1000.0
SPECS = {"disjoint 310 s": WindowSpec(310.0),
         "sliding 10 s / 1 s": WindowSpec(10.0, "sliding", 1.0)}


def _median_ms(fn, repeats: int) -> float:
    fn()                                      # compile / warm up
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return 1e3 * statistics.median(times)


def _numpy_index(index: str, e: np.ndarray, spec: WindowSpec) -> dict:
    if index == "APE":
        return {"x": np.abs(e[:, 0]), "y": np.abs(e[:, 1]), "radial": np.hypot(e[:, 0], e[:, 1])}
    mom = moments_numpy(e, make_windows(e.shape[0], RATE, spec))
    v = mom.std if index == "RPE" else mom.mean
    return {"x": np.abs(v[:, 0]), "y": np.abs(v[:, 1]), "radial": np.hypot(v[:, 0], v[:, 1])}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=30)
    ap.add_argument("--run-ms", type=float, default=15.0,
                    help="time of one simulated Monte Carlo run, ms (default 15)")
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    t = np.arange(N) / RATE
    e = (0.02 * rng.standard_normal((N, 2)) + 0.01 * np.column_stack(
        [np.sin(0.3 * t), np.cos(0.17 * t)]))
    print(f"series {N} x 2 at {RATE:g} Hz; one run = {args.run_ms:g} ms; medians of "
          f"{args.repeats}")
    print(f"{'windows':<20}{'index':<6}{'axes':<10}{'compiled':>10}{'% of run':>10}"
          f"{'numpy':>10}{'% of run':>10}")
    for label, spec in SPECS.items():
        for index in ("RPE", "MPE", "APE"):
            for axes in (("x", "y", "radial", "both-max"), ("both-max",)):
                ms = _median_ms(lambda index=index, spec=spec, axes=axes:
                                index_values(index, e, RATE, spec, axes=axes), args.repeats)
                np_ms = _median_ms(lambda index=index, spec=spec:
                                   _numpy_index(index, e, spec), args.repeats)
                name = "all" if len(axes) > 1 else axes[0]
                np_txt = (f"{np_ms:10.2f}{100 * np_ms / args.run_ms:9.1f}%"
                          if len(axes) > 1 else "")
                print(f"{label:<20}{index:<6}{name:<10}{ms:10.2f}"
                      f"{100 * ms / args.run_ms:9.1f}%{np_txt}")
    per_run = [rng.uniform(0.0, 1.0, size=1) for _ in range(59)]
    ms = _median_ms(lambda: verdict_from_windows(per_run, 0.97, "<=", "temporal", 0.95, 0.9),
                    args.repeats)
    print(f"verdict of 59 runs x 1 window (temporal): {ms:.2f} ms per case")
    per_run = [rng.uniform(0.0, 1.0, size=301) for _ in range(59)]
    ms = _median_ms(lambda: verdict_from_windows(per_run, 0.97, "<=", "mixed", 0.95, 0.9),
                    args.repeats)
    print(f"verdict of 59 runs x 301 windows (mixed): {ms:.2f} ms per case")


if __name__ == "__main__":
    main()
