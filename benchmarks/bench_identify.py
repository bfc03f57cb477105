"""Time of each identification (issue 21): a 2-hour 300 Hz static gyro record and an 840 s
FGS-off flight record (FSC + disturbance), plus a 2 s 5 kHz FSM bench record.

    PYTHONPATH=src python benchmarks/bench_identify.py
"""

from __future__ import annotations

import time

from fgs_verify.disturbance.synthetic import synthesize_flight
from fgs_verify.identify.disturbance import fit_whittle
from fgs_verify.identify.fsc import fsc_parameters
from fgs_verify.identify.fsm import fit_fsm
from fgs_verify.identify.gyro import fit_allan
from fgs_verify.identify.synth import fsm_bench, gyro_static
from fgs_verify.spec import load_model


def main() -> None:
    m = load_model("superbit").spec
    g = gyro_static(m, duration_s=7200.0, seed=1).sensors[0]
    t0 = time.perf_counter()
    fit_allan(g.t_s, g.xy)
    print(f"gyro 2 h at 300 Hz ({g.samples} samples): {time.perf_counter() - t0:.2f} s")
    tel = synthesize_flight(m, duration_s=840.0, seed=1)
    t0 = time.perf_counter()
    fsc_parameters("flight", tel, m.sensors.fsc)
    t1 = time.perf_counter()
    fit_whittle("flight", tel, m.disturbance, exposure_s=m.sensors.fsc.exposure_s)
    t2 = time.perf_counter()
    print(f"flight 840 s: FSC {t1 - t0:.2f} s, disturbance (Whittle) {t2 - t1:.2f} s")
    c, a = fsm_bench(m, seed=1).sensors
    t0 = time.perf_counter()
    fit_fsm("bench", c.t_s, c.xy, a.t_s, a.xy, m.fsm)
    print(f"FSM bench 2 s at 5 kHz: {time.perf_counter() - t0:.2f} s")


if __name__ == "__main__":
    main()
