"""Physical invariants of the compiled controllers in the loop (hypothesis)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fgs_verify.control import build_controller
from fgs_verify.optics.los import build_los_model
from fgs_verify.plant.fsm import build_fsm
from fgs_verify.sim.loop import run_loop
from fgs_verify.spec import load_model

DT = 1e-3
N = 1500


@pytest.fixture(scope="module")
def parts():
    spec = load_model("superbit").spec
    jac = np.diag(build_los_model(spec.los).jacobian_arcsec_per_rad())
    jt = (float(jac[0]), float(jac[1]))
    fsm = build_fsm(spec.fsm, jt)
    ctrls = {n: build_controller(n, spec.control, fsm, jt) for n in ("p", "pid", "lqr")}
    return fsm.discretize(DT), ctrls


def _dist(seed: int, scale: float) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(N) * DT
    f = rng.uniform(0.05, 5.0, 2)
    ph = rng.uniform(0, 2 * np.pi, 2)
    return scale * np.column_stack([np.sin(2 * np.pi * f[0] * t + ph[0]),
                                    np.cos(2 * np.pi * f[1] * t + ph[1])])


@settings(max_examples=15, deadline=None)
@given(name=st.sampled_from(["p", "pid", "lqr"]), seed=st.integers(0, 10_000),
       scale=st.floats(0.01, 200.0))
def test_command_never_exceeds_the_fsm_range(parts, name, seed, scale):
    dfsm, ctrls = parts
    out = run_loop(dfsm, ctrls[name], _dist(seed, scale), sensors="ideal", ticks_per_control=1)
    limit = ctrls[name].u_limit_rad
    assert np.max(np.abs(out.command_rad)) <= limit
    touched = np.any(np.abs(out.command_rad) == limit, axis=1).sum()
    assert out.saturated_updates >= touched            # every clipped update is counted
    if scale * 2 / 8558.0 < 0.5 * limit and name != "lqr":
        assert out.saturated_updates == 0


@settings(max_examples=10, deadline=None)
@given(name=st.sampled_from(["p", "pid", "lqr"]), s1=st.integers(0, 1000),
       s2=st.integers(0, 1000), a=st.floats(-2.0, 2.0), b=st.floats(-2.0, 2.0))
def test_unsaturated_loop_is_linear(parts, name, s1, s2, a, b):
    """Superposition: residual(a d1 + b d2) = a residual(d1) + b residual(d2)."""
    dfsm, ctrls = parts
    d1, d2 = _dist(s1, 0.3), _dist(s2, 0.3)
    run = lambda d: run_loop(dfsm, ctrls[name], d, sensors="ideal",  # noqa: E731
                             ticks_per_control=1).residual_arcsec
    lhs = run(a * d1 + b * d2)
    rhs = a * run(d1) + b * run(d2)
    np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-12 * (1 + abs(a) + abs(b)))


@pytest.mark.parametrize("name", ["p", "pid", "lqr"])
def test_anti_windup_speeds_recovery_after_saturation(parts, name):
    """A step larger than the FSM range saturates the command; when it ends, the loop with
    anti-windup returns the residual to < 0.1" much sooner than the same controller with its
    anti-windup gain zeroed (a wound-up integrator overshoots)."""
    import dataclasses

    dfsm, ctrls = parts
    n, k_off = 4000, 1000
    d = np.zeros((n, 2))
    d[:k_off] = [40.0, -25.0]                      # arcsec: beyond +-2 mrad x J on both axes
    recovery = {}
    for with_aw in (True, False):
        c = ctrls[name] if with_aw else dataclasses.replace(
            ctrls[name], aw=np.zeros_like(ctrls[name].aw))
        out = run_loop(dfsm, c, d, sensors="ideal", ticks_per_control=1)
        assert out.saturated_updates > 0
        late = np.nonzero(np.any(np.abs(out.residual_arcsec[k_off:]) > 0.1, axis=1))[0]
        recovery[with_aw] = late[-1] + 1
    assert recovery[True] < 0.7 * recovery[False], recovery
