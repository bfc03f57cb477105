"""Scenario plans: prepared once per scenario content, small to ship, consistent when copied."""

from __future__ import annotations

import dataclasses
import pickle
from pathlib import Path

import numpy as np
import pytest

from fgs_verify.sim import api
from fgs_verify.api import simulate_batch
from fgs_verify.campaign.executors import ExecutorSpec
from fgs_verify.sim.api import prepare_scenario, run_plan, warm_copy
from fgs_verify.sim.scenario import Scenario
from fgs_verify.sim.kernel import SHAPE_LQI, SHAPE_PID, loop_shape, structure_flags
from fgs_verify.sim.loop import padded_controller
from fgs_verify.spec import load_model

ROOT = Path(__file__).resolve().parents[1]
KW = dict(controller="lqr", sensors="fsc+gyro", duration_s=14.0, settle_s=2.0)


@pytest.fixture(scope="module")
def superbit():
    return load_model(ROOT / "models" / "superbit.yaml")


def test_same_content_gives_the_same_plan(superbit):
    """Memoised on the model's content: a reloaded model (another object) hits the cache;
    another argument or another model content does not."""
    plan = prepare_scenario(superbit, **KW)
    again = load_model(ROOT / "models" / "superbit.yaml")
    assert again is not superbit
    assert prepare_scenario(again, **KW) is plan
    assert prepare_scenario(again.spec, **KW) is plan          # ModelSpec or LoadedModel
    assert prepare_scenario(superbit, **{**KW, "duration_s": 15.0}) is not plan
    other = again.spec.model_copy(update={"name": "superbit-copy"})
    assert prepare_scenario(other, **KW) is not plan
    assert prepare_scenario(superbit, use_cache=False, **KW) is not plan


def test_plan_cache_is_bounded(superbit):
    for i in range(api.PLAN_CACHE_SIZE + 5):
        prepare_scenario(superbit, **{**KW, "duration_s": 14.0 + i})
    assert len(api._PLANS) == api.PLAN_CACHE_SIZE


def test_bad_arguments_are_still_rejected_after_a_hit(superbit):
    from fgs_verify.errors import BuildError

    prepare_scenario(superbit, **KW)
    with pytest.raises(BuildError, match="settle_s"):
        prepare_scenario(superbit, **{**KW, "settle_s": 20.0})


def test_plan_pickles_small_and_runs_the_same(superbit):
    plan = prepare_scenario(superbit, **KW)
    ref = run_plan(plan, 4, store_signals=False)       # builds the per-tick gyro grid
    assert plan.sensor_timing is not None
    blob = pickle.dumps(plan)
    assert len(blob) < 64 * 1024                       # the per-tick grids stay behind
    back = pickle.loads(blob)
    assert "sensor_timing" not in back.__dict__
    assert run_plan(back, 4, store_signals=False).metrics == ref.metrics


def test_replaced_plan_rebuilds_what_depends_on_its_fields(superbit):
    """dataclasses.replace (executors shorten plans to warm up) keeps the derived parts
    consistent with the new duration / disturbance."""
    plan = prepare_scenario(superbit, **KW)
    run_plan(plan, 1, store_signals=False)
    short = warm_copy(plan)
    assert short.duration_s == pytest.approx(3.0)
    assert short.sensor_timing.n_ticks == short.n_ticks != plan.n_ticks
    r = run_plan(short, 1, store_signals=False)
    assert r.metrics["exposure_window_s"] == pytest.approx(1.0)
    direct = prepare_scenario(superbit, **{**KW, "duration_s": 3.0})
    assert run_plan(direct, 1, store_signals=False).metrics == r.metrics
    replayed = dataclasses.replace(plan, disturbance="x.csv")
    assert replayed.jitter is None


def test_batch_bit_identical_across_jobs_and_to_single_runs(superbit):
    seeds = [3, 8, 5, 13, 2]
    one = simulate_batch(superbit, Scenario(**KW), seeds)
    two = simulate_batch(superbit, Scenario(**KW), seeds, executor=ExecutorSpec("processes", 2))
    assert [r.seed for r in two] == sorted(seeds)
    plan = prepare_scenario(superbit, **KW)
    for a, b in zip(one, two, strict=True):
        assert a.metrics == b.metrics == run_plan(plan, a.seed, store_signals=False).metrics
        assert a.products == {}                              # metrics only: no series kept


@pytest.mark.parametrize("name, shape", [("lqr", SHAPE_LQI), ("pid", SHAPE_PID),
                                         ("p", SHAPE_PID)])
def test_shipped_controllers_take_one_specialised_variant(superbit, name, shape):
    """LQR runs (metrics only or with signals) share the LQI tick loop; P and PID share the
    P / PID one: a verification run compiles one variant of the kernel."""
    plan = prepare_scenario(superbit, controller=name, sensors="ideal", duration_s=14.0)
    ac, bc, cc, dc, aw = plan.controller.kernel_arrays()
    gm, _, cflags = padded_controller(ac, bc, cc, dc, aw, plan.dfsm.c)
    flags = structure_flags(np.asarray(plan.dfsm.c), gm, cflags)
    assert loop_shape(flags, plan.spec.control.ticks_per_control) == shape
    assert loop_shape(flags, 2) == loop_shape(flags, 1, specialise=False) == 0
