"""The Scenario value, the mock executor, the cache's identity note and the typed results
document: each checked against an independent reference (the previous code's run keys,
jsonschema as a second validator, counted simulations)."""

from __future__ import annotations

import copy
import dataclasses
import json

import jsonschema
import pytest
from pydantic import ValidationError

from fgs_verify.api import load_project, run_verification
from fgs_verify.campaign.cache import ResultCache
from fgs_verify.campaign.engine import run_key
from fgs_verify.campaign.fingerprint import code_identity, file_digest
from fgs_verify.campaign.mock import MockExecutor
from fgs_verify.campaign.record import RunRecord
from fgs_verify.interchange import schemas
from fgs_verify.sim.scenario import ModelChange, Scenario
from fgs_verify.spec.overrides import parse_set
from fgs_verify.trace.document import ResultsDocument, check_results
from fgs_verify.verify.sim_runs import CampaignLog

from verify_builders import FakeSimulator, empty_project, requirement, sim_case, write

M, C = "sha256:" + "1" * 64, "sha256:" + "2" * 64


def test_scenario_is_frozen_hashable_and_keyword_only():
    a = Scenario(controller="lqr", sensors="fsc+gyro", duration_s=310, settle_s=10)
    b = Scenario(controller="lqr", sensors="fsc+gyro", duration_s=310.0, settle_s=10.0)
    assert a == b and hash(a) == hash(b) and {a: 1}[b] == 1     # 310 and 310.0: one scenario
    assert isinstance(a.duration_s, float)
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.duration_s = 1.0
    with pytest.raises(TypeError):
        Scenario("lqr", "fsc+gyro", 310.0)                       # never by position
    assert a.replace(elevation_deg=40.0) != a and a.replace(elevation_deg=40.0).elevation_deg == 40


def test_model_changes_are_part_of_the_scenario_and_hashable():
    ov = parse_set("sensors.fsc.cameras=[{x: 1}, {y: [2, 3]}]")   # a list value: unhashable
    a = Scenario(controller="p", sensors="fsc", duration_s=5.0, model="models/m.yaml")
    b = a.with_overrides([ov])
    assert b != a and hash(b) != hash(a)
    assert b.overrides == (ModelChange("sensors.fsc.cameras", '[{"x":1},{"y":[2,3]}]'),)
    assert b.overrides[0].value == [{"x": 1}, {"y": [2, 3]}]
    assert "[sensors.fsc.cameras=" in b.label() and b.label().startswith("m [")
    assert sorted([b, a], key=Scenario.sort_key) == [a, b]


@pytest.mark.parametrize("scenario, seed, key", [
    # computed with e55025e's ScenarioSettings(...).key_content() and run_key: the keys of
    # unchanged runs do not change with the Scenario value
    (Scenario(controller="lqr", sensors="fsc+gyro", duration_s=320.0, settle_s=10.0), 1000,
     "sha256:534048b1ba9c1c81e0f301f1e7ef5ec4c5dbdfc8ccddb61322c2e2edf48922d2"),
    (Scenario(controller="pid", sensors="fsc", duration_s=20, settle_s=2.0, elevation_deg=40.0,
              model="models/x.yaml"), 7,
     "sha256:0b276f4814e17bacde3bb35bad3cc4ace94399e930d12db6f8d130fc15da1762"),
])
def test_run_keys_equal_the_previous_codes(scenario, seed, key):
    assert run_key(M, scenario.key_content(file_digest), seed, C) == key


def test_replayed_telemetry_enters_the_key_by_content(tmp_path):
    f, g = tmp_path / "a.csv", tmp_path / "b.csv"
    f.write_text("t,x\n0,1\n")
    g.write_text("t,x\n0,1\n")
    a = Scenario(controller="p", sensors="fsc", duration_s=5.0, disturbance=str(f))
    b = a.replace(disturbance=str(g))
    assert a != b and a.key_content(file_digest) == b.key_content(file_digest)
    g.write_text("t,x\n0,2\n")
    assert a.key_content(file_digest) != b.key_content(file_digest)


@pytest.fixture
def proj(tmp_path):
    root = empty_project(tmp_path / "proj")
    write(root / "requirements" / "GB-FGS-010.yaml", requirement("GB-FGS-010"))
    write(root / "verification" / "VC-1.yaml", sim_case("VC-1", "[GB-FGS-010]", runs=3))
    return root


def test_mock_executor_runs_through_the_cache_under_its_own_identity(proj, tmp_path):
    cache = ResultCache(tmp_path / "cache")
    sim, log = FakeSimulator(), CampaignLog()
    first = run_verification(load_project(proj), executor=sim.executor(), cache=cache, log=log)
    assert (sim.simulations, log.simulated, log.reused) == (3, 3, 0)
    again, log2 = FakeSimulator(), CampaignLog()
    second = run_verification(load_project(proj), executor=again.executor(), cache=cache,
                              log=log2)
    assert (again.simulations, log2.reused) == (0, 3)          # served by the cache
    assert [c["value"] for c in first["cases"]] == [c["value"] for c in second["cases"]]
    mock = MockExecutor(sim, name="FakeSimulator").code_identity()
    assert mock["source_digest"] == "mock:FakeSimulator" and mock != code_identity()


def test_the_cache_says_once_why_its_runs_are_simulated_again(tmp_path):
    cache = ResultCache(tmp_path / "c")
    a = {"version": "1", "source_digest": "sha256:aaaa" + "0" * 60, "environment": {}}
    b = {**a, "source_digest": "sha256:bbbb" + "0" * 60}
    assert cache.identity_change(a) is None                     # empty: nothing to say
    cache.put("sha256:" + "3" * 64, RunRecord(1, {"m": 1.0}))
    assert cache.identity_change(a) is None                     # same code
    line = ResultCache(tmp_path / "c").identity_change(b)
    assert "simulation source aaaa" in line and "simulated again" in line
    assert ResultCache(tmp_path / "c").identity_change(b) is None   # said once
    legacy = ResultCache(tmp_path / "old")
    legacy.put("sha256:" + "4" * 64, RunRecord(1, {"m": 1.0}))
    assert not (tmp_path / "old" / "code-identity.json").exists()   # as e55025e left it
    assert "recorded no code identity" in ResultCache(tmp_path / "old").identity_change(b)


def test_results_document_validates_with_pydantic_and_jsonschema_alike(proj):
    doc = run_verification(load_project(proj), executor=FakeSimulator().executor())
    doc = json.loads(json.dumps(doc))                           # as results.json holds it
    typed = ResultsDocument.model_validate(doc)
    assert typed.cases[0].id == "VC-1" and typed.summary.simulations == 3
    schema = json.loads(schemas.shipped_schema("results"))
    jsonschema.Draft7Validator.check_schema(schema)
    jsonschema.validate(doc, schema)
    for mutate in (lambda d: d["cases"][0].update(extra=1),
                   lambda d: d["cases"][0].update(verdict="maybe"),
                   lambda d: d["summary"].pop("scenarios"),
                   lambda d: d["scenarios"][0].update(duration_s="long")):
        bad = copy.deepcopy(doc)
        mutate(bad)
        with pytest.raises(ValidationError):
            check_results(bad)
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(bad, schema)
