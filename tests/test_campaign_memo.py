"""Issue 24 (speed): the validation cases' runs simulated in the verification's campaign,
served to the validation from an in-memory record memo; a rerun the cache serves starts no
fork server up front."""

from __future__ import annotations

import json

from fgs_verify.builtin_project import example_project_dir
from fgs_verify.campaign import engine
from fgs_verify.campaign.cache import ResultCache
from fgs_verify.campaign.engine import ScenarioRequest, run_scenarios
from fgs_verify.campaign.fingerprint import code_identity
from fgs_verify.campaign.memo import RecordMemo, active_memo, sharing
from fgs_verify.campaign.record import RunRecord
from fgs_verify.commands.executor_args import cache_likely_serves
from fgs_verify.sim.scenario import Scenario
from fgs_verify.spec import load_model
from fgs_verify.validation.cases import load_validation_cases, run_validation_case
from fgs_verify.validation.prefetch import validation_requests

from verify_builders import FakeSimulator

SC = Scenario(controller="lqr", sensors="ideal", duration_s=20.0)


def _request(model, seeds=(1, 2, 3)):
    return ScenarioRequest(model, SC, list(seeds))


def test_a_campaign_in_the_memo_serves_a_later_campaign_the_same_records():
    model = load_model("superbit")
    sim = FakeSimulator()
    memo = RecordMemo()
    with sharing(memo):
        assert active_memo() is memo
        first = run_scenarios([_request(model)], executor=sim.executor())
        n_calls = len(sim.calls)
        again = run_scenarios([_request(model, (2, 3, 4))], executor=sim.executor())
    assert active_memo() is None
    assert first.simulated == 3 and (again.simulated, again.reused) == (1, 2)
    assert len(sim.calls) == n_calls + 1 and sim.calls[-1]["seeds"] == [4]
    for seed in (2, 3):   # the very records, not recomputed ones
        assert again.outcomes[0].records[seed] is first.outcomes[0].records[seed]
    # outside the block nothing is shared: every run is simulated again
    third = run_scenarios([_request(model)], executor=sim.executor())
    assert third.simulated == 3


def test_the_memo_never_serves_a_run_of_other_code():
    model = load_model("superbit")
    memo = RecordMemo()
    with sharing(memo):
        run_scenarios([_request(model)], executor=FakeSimulator().executor())
        other = FakeSimulator()
        from fgs_verify.campaign.mock import MockExecutor

        res = run_scenarios([_request(model)], executor=MockExecutor(other, name="Other"))
    assert res.simulated == 3 and len(other.calls) == 3   # another code identity: other keys


def test_the_validation_finds_every_run_it_asks_for_in_the_memo(monkeypatch):
    """The prefetched requests are exactly the runs the validation's own campaign asks
    for (same keys): after them, the validation simulates nothing, and its entry is the
    entry of a validation that simulated its runs itself."""
    root = example_project_dir()
    cases = [c for c in load_validation_cases(root) if c.spec.reference is not None]
    assert len(cases) >= 2
    requests = validation_requests(root)
    assert len(requests) == len(cases)
    alone = [run_validation_case(c, root) for c in cases]
    simulated: list[int] = []
    real = engine.run_scenarios

    def counting(*args, **kwargs):
        res = real(*args, **kwargs)
        simulated.append(res.simulated)
        return res

    memo = RecordMemo()
    with sharing(memo):
        pre = run_scenarios(requests)
        # VAL-SB-001 and -002 run the same model, scenario and seeds: one run each seed
        assert pre.runs == len({*requests[0].seeds}) < sum(len(r.seeds) for r in requests)
        monkeypatch.setattr(engine, "run_scenarios", counting)
        from fgs_verify.campaign import montecarlo

        monkeypatch.setattr(montecarlo, "run_scenarios", counting)
        served = [run_validation_case(c, root) for c in cases]
    assert simulated and set(simulated) == {0}
    assert json.dumps(served, sort_keys=True) == json.dumps(alone, sort_keys=True)


def test_cached_validation_entries_are_not_asked_for_again(tmp_path):
    from fgs_verify.validation.cache import cached_entry_path

    root = example_project_dir()
    assert len(validation_requests(root, tmp_path)) >= 2        # nothing cached yet
    for case in load_validation_cases(root):
        path = cached_entry_path(case, root, tmp_path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("{}")
    assert validation_requests(root, tmp_path) == []


def test_a_project_whose_validation_does_not_load_prefetches_nothing(tmp_path):
    (tmp_path / "validation").mkdir()
    (tmp_path / "validation" / "VAL-X-001.yaml").write_text("id: [unclosed\n")
    assert validation_requests(tmp_path) == []   # the validation itself reports it


def test_only_a_cache_last_written_by_this_code_is_expected_to_serve(tmp_path):
    assert not cache_likely_serves(None)                         # --no-cache
    cache = ResultCache(tmp_path / "c")
    assert not cache_likely_serves(cache)                        # empty, no identity
    cache.identity_change(code_identity())
    cache.put("sha256:" + "3" * 64, RunRecord(1, {"m": 1.0}))
    assert cache_likely_serves(ResultCache(tmp_path / "c"))
    other = {**code_identity(), "source_digest": "sha256:" + "0" * 64}
    (tmp_path / "c" / "code-identity.json").write_text(json.dumps(other))
    assert not cache_likely_serves(ResultCache(tmp_path / "c"))  # the code changed
