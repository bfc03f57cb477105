"""Speed of the disturbance and sensor generators (not a test; run by hand).

    /work/venv/bin/python benchmarks/bench_disturbance.py [--runs 100]

Prints the mean wall time of: one 310 s jitter series at 1 kHz; 100 of them (the Monte
Carlo case); an 840 s FSC schedule; 840 s of 300 Hz gyro; a full 840 s synthetic flight.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from fgs_verify.disturbance.jitter import generate_jitter
from fgs_verify.disturbance.synthetic import synthesize_flight
from fgs_verify.seeds import random_streams
from fgs_verify.sensors import draw_fsc_schedule, gyro_times_s, simulate_gyro
from fgs_verify.spec import load_model

ROOT = Path(__file__).resolve().parents[1]


def _time(fn, runs: int) -> float:
    fn(0)
    t = time.perf_counter()
    for k in range(runs):
        fn(k)
    return (time.perf_counter() - t) / runs


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=100)
    args = ap.parse_args()
    model = load_model(ROOT / "models" / "superbit.yaml").spec
    d, s = model.disturbance, model.sensors
    jit = _time(lambda k: generate_jitter(d, duration_s=310.0, rate_hz=1000.0,
                                          elevation_deg=None, rng=random_streams(k)["jitter"]),
                args.runs)
    print(f"jitter 310 s @ 1 kHz: {jit * 1e3:.1f} ms/series, {args.runs} series "
          f"{jit * args.runs:.2f} s")
    fsc = _time(lambda k: draw_fsc_schedule(s.fsc, duration_s=840.0,
                                            rng=random_streams(k)["fsc_schedule"]), 20)
    print(f"FSC schedule 840 s: {fsc * 1e3:.2f} ms")
    t = gyro_times_s(s.gyro, 840.0)
    zero = np.zeros((t.size, 2))
    gyr = _time(lambda k: simulate_gyro(s.gyro, t_s=t, true_rate_arcsec_per_s=zero,
                                        rng=random_streams(k)["gyro"]), 20)
    print(f"gyro 840 s @ 300 Hz: {gyr * 1e3:.1f} ms")
    syn = _time(lambda k: synthesize_flight(model, duration_s=840.0, seed=k), 5)
    print(f"synthetic flight 840 s: {syn * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
