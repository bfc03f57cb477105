"""identify -> write -> simulate: the FSM delay is identified, written to ``fsm.delay_s`` and
simulated by the compiled loop.

The bench record (``identify.synth.fsm_bench``: the base model's FSM with a 0.1 ms delay,
half a sample at 5 kHz, and 1 urad angle noise) is identified by the CLI; the written
model's delay interval holds the truth, its header no longer says the delay is not
simulated, and the compiled kernel driven by the record's commands with the written model's
FSM reproduces the recorded angles to the sensor noise, which the same model without its
delay does not.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pytest

from fgs_verify.cli import main
from fgs_verify.disturbance.telemetry import read_telemetry, write_telemetry
from fgs_verify.identify.synth import fsm_bench
from fgs_verify.plant.fsm import build_fsm
from fgs_verify.sim.loop import run_loop
from fgs_verify.spec import load_model

DELAY_S = 1.0e-4
NOISE_RAD = 1.0e-6


@dataclass(frozen=True)
class CommandFeed:
    """A 'controller' whose command is the kernel's input (u = d; see test_fsm_delay)."""

    c: np.ndarray
    ts_s: float
    u_limit_rad: float = 1e9
    name: str = "feed"

    def kernel_arrays(self):
        dc = np.hstack([np.eye(2), -self.c])
        return (np.zeros((0, 0)), np.zeros((0, 6)), np.zeros((2, 0)), dc, np.zeros((0, 2)))


@pytest.fixture(scope="module")
def identified(tmp_path_factory):
    d = tmp_path_factory.mktemp("delay")
    bench = d / "bench.npz"
    write_telemetry(fsm_bench(load_model("superbit").spec, seed=3, delay_s=DELAY_S,
                              noise_rad=NOISE_RAD), bench)
    out = d / "identified.yaml"
    assert main(["identify", "--base", "superbit", "--out", str(out), str(bench)]) == 0
    return bench, out


def test_the_delay_is_written_with_an_interval_that_holds_the_truth(identified):
    _, out = identified
    text = out.read_text()
    assert "NOT SIMULATED" not in text
    model = load_model(out)
    rec = model.spec.pedigree.parameters["fsm.delay_s"]
    lo, hi = rec.interval_95
    assert rec.pedigree == "identified" and rec.synthetic
    assert lo <= DELAY_S <= hi
    assert model.spec.fsm.delay_s == pytest.approx(DELAY_S, rel=0.2)


def _kernel_angles(fsm, u: np.ndarray, dt: float) -> np.ndarray:
    out = run_loop(fsm.discretize(dt), CommandFeed(fsm.c, dt), u, sensors="ideal",
                   ticks_per_control=1)
    return out.residual_arcsec - u


def test_the_written_model_simulates_the_record_to_its_noise(identified):
    bench, out = identified
    tel = read_telemetry(bench).telemetry
    u = np.asarray(tel.sensor("CMD").xy, dtype=float)
    y = np.asarray(tel.sensor("ANGLE").xy, dtype=float)
    t = np.asarray(tel.sensor("CMD").t_s, dtype=float)
    dt = float(t[1] - t[0])
    spec = load_model(out).spec
    fsm = build_fsm(spec.fsm, (1.0, 1.0))            # output = the angles, rad
    assert fsm.delay_s == spec.fsm.delay_s > 0.0
    with_delay = np.std(_kernel_angles(fsm, u, dt) - y, axis=0)
    without = np.std(_kernel_angles(replace(fsm, delay_s=0.0), u, dt) - y, axis=0)
    assert np.all(with_delay < 1.1 * NOISE_RAD)
    assert np.all(without > 1.5 * with_delay)
