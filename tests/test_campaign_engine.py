"""The campaign engine: records equal to the public simulator, batching and executors never
change a bit, equal runs are simulated once, products are kept and merged, failures are
per scenario, and results made by other code are refused."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fgs_verify.campaign.cache import ResultCache
from fgs_verify.campaign.engine import ScenarioRequest, run_scenarios
from fgs_verify.sim.scenario import Scenario
from fgs_verify.campaign.executors import (AUTO_MIN_RUNS, ExecutorSpec, ExecutorUnavailable,
                                           SerialExecutor, resolve_executor)
from fgs_verify.campaign.tasks import Product
from fgs_verify.spec import load_model

SETTINGS = Scenario(controller="lqr", sensors="fsc+gyro", duration_s=3.0, settle_s=1.0)


@pytest.fixture(scope="module")
def model(superbit_path):
    return load_model(superbit_path)


def residual_minmax(sim) -> dict:
    """A test product: per-axis extremes of the stored residual (needs the signals)."""
    r = np.asarray(sim.signals["residual_arcsec"].values)
    return {"lo": r.min(axis=0), "hi": r.max(axis=0)}


MINMAX = Product("test:minmax", residual_minmax)


def metrics_of(result, i=0) -> dict:
    return {s: dict(r.metrics) for s, r in result.outcomes[i].records.items()}


def test_records_equal_the_public_simulator_bit_for_bit(model):
    from fgs_verify.sim.api import simulate_scenario

    res = run_scenarios([ScenarioRequest(model, SETTINGS, [3, 1, 2])])
    assert sorted(res.outcomes[0].records) == [1, 2, 3] and res.simulated == 3
    for seed, rec in res.outcomes[0].records.items():
        ref = simulate_scenario(model, SETTINGS, seed=seed, store_signals=False)
        assert dict(rec.metrics) == ref.metrics


def test_batching_and_executor_never_change_a_result(model):
    seeds = list(range(10, 22))
    req = [ScenarioRequest(model, SETTINGS, seeds, evidence=MINMAX, evidence_seed=10)]
    ref = run_scenarios(req, seeds_per_task=1)
    for spec, per_task in ((ExecutorSpec(), 5), (ExecutorSpec(), None),
                           (ExecutorSpec("processes", 2), 3)):
        got = run_scenarios(req, executor=spec, seeds_per_task=per_task)
        assert metrics_of(got) == metrics_of(ref)
        a = got.outcomes[0].records[10].products["test:minmax"]
        b = ref.outcomes[0].records[10].products["test:minmax"]
        assert a["lo"].tobytes() == b["lo"].tobytes() and a["hi"].tobytes() == b["hi"].tobytes()
        assert "test:minmax" not in got.outcomes[0].records[11].products   # first seed only


def test_equal_runs_asked_twice_are_simulated_once(model, tmp_path):
    copy = dataclasses.replace(model)                 # another object, the same content
    res = run_scenarios([ScenarioRequest(model, SETTINGS, [1, 2]),
                         ScenarioRequest(copy, SETTINGS, [2, 3])])
    assert res.runs == 3 and res.simulated == 3
    assert res.outcomes[0].records[2] is res.outcomes[1].records[2]


def test_a_new_product_resimulates_and_keeps_the_old_ones(model, tmp_path):
    cache = ResultCache(tmp_path / "c")
    first = run_scenarios([ScenarioRequest(model, SETTINGS, [1, 2], evidence=MINMAX,
                                           evidence_seed=1)], cache=cache)
    other = Product("test:other", lambda sim: {"n": np.array([len(sim.metrics)])},
                    needs_signals=False)
    again = run_scenarios([ScenarioRequest(model, SETTINGS, [1, 2], products=(other,))],
                          cache=cache)
    assert (again.simulated, again.reused) == (2, 0)
    rec = ResultCache(tmp_path / "c").get(_key_of(cache, 1))
    assert set(rec.products) == {"test:minmax", "test:other"}      # merged, not replaced
    assert dict(rec.metrics) == dict(first.outcomes[0].records[1].metrics)
    third = run_scenarios([ScenarioRequest(model, SETTINGS, [1, 2], products=(other,),
                                           evidence=MINMAX, evidence_seed=1)], cache=cache)
    assert (third.simulated, third.reused) == (0, 2)


def _key_of(cache: ResultCache, seed: int) -> str:
    for p in sorted((cache.root / "runs").glob("*/*.json")):
        rec = cache.get("sha256:" + p.stem)
        if rec is not None and rec.seed == seed:
            return "sha256:" + p.stem
    raise AssertionError(f"no record of seed {seed}")


def test_a_scenario_that_cannot_be_prepared_fails_alone(model):
    bad = dataclasses.replace(SETTINGS, settle_s=5.0)               # settle beyond the run
    res = run_scenarios([ScenarioRequest(model, bad, [1]),
                         ScenarioRequest(model, SETTINGS, [1])])
    assert res.outcomes[0].status == "error" and "settle_s" in res.outcomes[0].reason
    assert res.outcomes[1].status == "ok" and res.outcomes[1].records


def test_results_from_other_code_are_refused(model, tmp_path):
    class OtherCode(SerialExecutor):
        def map(self, fn, tasks, *, keys=None, on_done=None):
            out = super().map(fn, tasks, keys=keys, on_done=on_done)
            return [dataclasses.replace(r, identity={**r.identity, "source_digest": "x"})
                    for r in out]

    cache = ResultCache(tmp_path / "c")
    with pytest.raises(ExecutorUnavailable, match="other code"):
        run_scenarios([ScenarioRequest(model, SETTINGS, [1])], executor=OtherCode(),
                      cache=cache)
    assert cache.info().entries == 0                                # nothing was stored


def test_executor_options_resolve_or_fail_clearly(monkeypatch):
    monkeypatch.delenv("DASK_SCHEDULER_ADDRESS", raising=False)
    # no option: every CPU when there are several (serial below AUTO_MIN_RUNS runs)
    assert resolve_executor(cpus=1) == ExecutorSpec("serial", 1, None)
    auto = resolve_executor(cpus=4)
    assert auto == ExecutorSpec("processes", 4, None, auto=True)
    assert auto.for_runs(AUTO_MIN_RUNS) == auto
    assert auto.for_runs(AUTO_MIN_RUNS - 1) == ExecutorSpec()
    assert resolve_executor(jobs=1, cpus=4) == ExecutorSpec("serial", 1, None)
    assert resolve_executor("processes", cpus=4) == ExecutorSpec("processes", 4, None)
    assert ExecutorSpec("processes", 4).for_runs(1).kind == "processes"   # asked for: kept
    assert resolve_executor(jobs=3) == ExecutorSpec("processes", 3, None)
    assert resolve_executor(scheduler="tcp://h:1").kind == "dask"
    monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", "tcp://env:8786")
    assert resolve_executor("dask", 2).scheduler == "tcp://env:8786"
    assert resolve_executor("processes", 2).scheduler is None        # only dask reads it
    with pytest.raises(Exception, match="--scheduler needs --executor dask"):
        resolve_executor("processes", scheduler="tcp://h:1")
    with pytest.raises(Exception, match="serial runs one"):
        resolve_executor("serial", 4)
    with pytest.raises(Exception, match="--jobs must be >= 1"):
        resolve_executor("processes", 0)


def test_progress_on_start_runs_once_when_something_is_to_be_counted():
    from fgs_verify.campaign.progress import Progress

    calls = []
    p = Progress(None, on_start=lambda: calls.append(1))
    p.start(0)                  # nothing to simulate (everything from the cache)
    assert calls == []
    p.start(5)
    p.start(5)
    assert calls == [1]
