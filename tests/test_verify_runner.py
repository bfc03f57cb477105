"""The runner with fake simulators / registries: sharing, not_run, error, inconclusive."""

from __future__ import annotations

import json

import pytest

from fgs_verify.api import load_project, run_verification
from fgs_verify.verify import Metric, MetricUnavailable, NoConditions, default_registry
from fgs_verify.verify.results import exit_code_for

from verify_builders import (FakeSimulator, MissingSimulator, empty_project, requirement,
                             sim_case, write)


def case(results, cid):
    return next(c for c in results["cases"] if c["id"] == cid)


def req(results, rid):
    return next(r for r in results["requirements"] if r["id"] == rid)


@pytest.fixture
def proj(tmp_path):
    root = empty_project(tmp_path)
    write(root / "requirements" / "GB-FGS-010.yaml", requirement("GB-FGS-010"))
    write(root / "requirements" / "GB-FGS-020.yaml", requirement(
        "GB-FGS-020", metric="exposure_window", op=">=", threshold="15 s", conditions="{}"))
    write(root / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]", runs=4))
    write(root / "verification" / "VC-FGS-020-01.yaml",
          sim_case("VC-FGS-020-01", "[GB-FGS-020]", runs=4, metric="exposure_window",
                   statistic="min"))
    return root


def test_one_simulation_per_scenario_and_seed_serves_every_case(proj):
    sim = FakeSimulator()
    res = run_verification(load_project(proj), executor=sim.executor())
    assert sim.simulations == 4                       # not 8: both cases share the scenario
    # evidence from seed 1 only
    assert [c["store_signals"] for c in sim.calls] == [True, False, False, False]
    assert res["summary"]["simulations"] == 4 and res["summary"]["scenarios"] == 1
    c = case(res, "VC-FGS-010-01")
    # fake std = 10 + seed (y axis; x is half of it); seeds 1..4 -> max 14 mas (both-max)
    assert c["value"] == pytest.approx(14.0)
    assert c["verdict"] == "pass" and c["margin"] == pytest.approx(16.0)
    assert c["margin_pct"] == pytest.approx(100 * 16 / 30)
    mu = c["checks"][0]["margin_in_threshold_unit"]
    assert mu["unit"] == "arcsec" and mu["value"] == pytest.approx(0.016)
    assert case(res, "VC-FGS-020-01")["value"] == 18.0
    assert req(res, "GB-FGS-010")["status"] == "verified"
    assert exit_code_for(res) == 0
    assert res["scenarios"][0]["evidence"]["signals"]["residual_x"]["unit"] == "mas"


def test_failing_value_fails_requirement_and_sets_exit_1(proj):
    sim = FakeSimulator(std_mas=lambda kw, s: 40.0)
    res = run_verification(load_project(proj), executor=sim.executor())
    c = case(res, "VC-FGS-010-01")
    assert c["verdict"] == "fail" and c["margin"] == pytest.approx(-10.0)
    assert req(res, "GB-FGS-010")["status"] == "failed"
    assert req(res, "GB-FGS-020")["status"] == "verified"
    assert exit_code_for(res) == 1


def test_missing_simulation_api_is_not_run_with_reason(proj):
    res = run_verification(load_project(proj), executor=MissingSimulator().executor())
    for cid in ("VC-FGS-010-01", "VC-FGS-020-01"):
        c = case(res, cid)
        assert c["verdict"] == "not_run" and c["value"] is None
        assert "simulate_batch is not available" in c["reason"]
    assert req(res, "GB-FGS-010")["status"] == "not_verified"
    assert exit_code_for(res) == 1


def test_model_without_control_section_is_not_run(proj):
    # Every model file now carries every section (spec.model); the runner still guards a
    # model object without one (e.g. built in Python) and reports not_run, never a crash.
    import dataclasses

    project = load_project(proj)
    key = project.cases["VC-FGS-010-01"].model_path
    loaded = project.models[key]
    project.models[key] = dataclasses.replace(
        loaded, spec=loaded.spec.model_copy(update={"control": None}))
    sim = FakeSimulator()
    res = run_verification(project, executor=sim.executor())
    c = case(res, "VC-FGS-010-01")
    assert c["verdict"] == "not_run" and "has no 'control' section" in c["reason"]
    assert sim.calls == []          # nothing was simulated for that scenario


def test_crash_and_nan_are_errors_and_the_run_goes_on(proj):
    write(proj / "verification" / "VC-FGS-010-02.yaml",
          sim_case("VC-FGS-010-02", "[GB-FGS-010]", controller="pid"))
    write(proj / "verification" / "VC-FGS-010-03.yaml",
          sim_case("VC-FGS-010-03", "[GB-FGS-010]", controller="p"))
    sim = FakeSimulator(fail_for="pid", nan_for="p")
    res = run_verification(load_project(proj), executor=sim.executor())
    crashed, nan = case(res, "VC-FGS-010-02"), case(res, "VC-FGS-010-03")
    assert crashed["verdict"] == "error" and "kernel diverged" in crashed["reason"]
    assert nan["verdict"] == "error" and "non-finite" in nan["reason"]
    assert case(res, "VC-FGS-010-01")["verdict"] == "pass"
    assert req(res, "GB-FGS-010")["status"] == "partial"


def test_p95_over_too_few_runs_is_inconclusive(proj):
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]", runs=5, statistic="p95"))
    res = run_verification(load_project(proj), executor=FakeSimulator().executor())
    c = case(res, "VC-FGS-010-01")
    assert c["verdict"] == "inconclusive" and "needs >= 20" in c["reason"]
    assert c["value"] is not None


def test_uncertainty_makes_a_close_call_inconclusive(proj):
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]", extra="uncertainty: 0.002 arcsec\n"))
    sim = FakeSimulator(lambda kw, s: 29.0)
    res = run_verification(load_project(proj), executor=sim.executor())
    assert case(res, "VC-FGS-010-01")["verdict"] == "inconclusive"   # |margin| 1 mas <= 2 mas


def test_informative_case_does_not_decide_the_requirement(proj):
    write(proj / "verification" / "VC-FGS-010-02.yaml",
          sim_case("VC-FGS-010-02", "[GB-FGS-010]", sensors="ideal", extra="role: informative\n"))
    sim = FakeSimulator(std_mas=lambda kw, s: 50.0 if kw["sensors"] == "ideal" else 10.0)
    res = run_verification(load_project(proj), executor=sim.executor())
    assert case(res, "VC-FGS-010-02")["verdict"] == "fail"
    assert req(res, "GB-FGS-010")["status"] == "verified"


def test_elevation_sweep_runs_every_seed_at_every_elevation(proj):
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]", runs=2, elevation="[20.0, 60.0]"))
    sim = FakeSimulator(std_mas=lambda kw, s: (kw["elevation_deg"] or 0.0) / 10.0 + s)
    res = run_verification(load_project(proj), executor=sim.executor())
    c = case(res, "VC-FGS-010-01")
    assert sorted((r["seed"], r["elevation_deg"]) for r in c["runs"]) == [
        (1, 20.0), (1, 60.0), (2, 20.0), (2, 60.0)]
    assert c["value"] == pytest.approx(8.0)            # 60/10 + 2
    # VC-FGS-020-01 keeps the model's default elevation (None): its own scenario
    assert {call["elevation_deg"] for call in sim.calls} == {20.0, 60.0, None}


def test_max_runs_caps_the_seeds(proj):
    sim = FakeSimulator()
    res = run_verification(load_project(proj), executor=sim.executor(), max_runs=2)
    assert sim.simulations == 2
    assert res["provenance"]["options"]["max_runs"] == 2


def test_only_selects_requirements_and_cases(proj):
    sim = FakeSimulator()
    res = run_verification(load_project(proj), executor=sim.executor(), only=["GB-FGS-020"])
    assert [c["id"] for c in res["cases"]] == ["VC-FGS-020-01"]
    assert [r["id"] for r in res["requirements"]] == ["GB-FGS-020"]


def test_fake_registry_metric_unavailable_and_broken(proj):
    def unavailable(inp):
        raise MetricUnavailable("optics API not written yet")

    def broken(inp):
        raise ZeroDivisionError("division by zero")

    registry = default_registry().with_metric(
        Metric("field_of_view", "deg2", "fake", unavailable, NoConditions)).with_metric(
        Metric("wavelength_min", "nm", "fake", broken, NoConditions))
    write(proj / "requirements" / "GB-OTA-020.yaml", requirement(
        "GB-OTA-020", metric="field_of_view", op=">=", threshold="0.18 deg2", conditions="{}"))
    write(proj / "requirements" / "GB-OTA-030.yaml", requirement(
        "GB-OTA-030", metric="wavelength_min", op="<=", threshold="300 nm", conditions="{}"))
    for cid, rid, metric in (("VC-OTA-020-01", "GB-OTA-020", "field_of_view"),
                             ("VC-OTA-030-01", "GB-OTA-030", "wavelength_min")):
        write(proj / "verification" / f"{cid}.yaml", f"""
            id: {cid}
            title: optics
            verifies: [{rid}]
            scenario: {{model: superbit}}
            metric: {metric}
            """)
    project = load_project(proj, registry)
    assert project.errors == []
    res = run_verification(project, registry, executor=FakeSimulator().executor())
    assert case(res, "VC-OTA-020-01")["verdict"] == "not_run"
    assert case(res, "VC-OTA-020-01")["reason"] == "optics API not written yet"
    assert case(res, "VC-OTA-030-01")["verdict"] == "error"
    assert "ZeroDivisionError" in case(res, "VC-OTA-030-01")["reason"]
    assert case(res, "VC-FGS-010-01")["verdict"] == "pass"


def test_registry_is_immutable_and_rejects_duplicates():
    reg = default_registry()
    n = len(reg)
    new = reg.with_metric(Metric("my_metric", "s", "doc", lambda inp: 1.0))
    assert len(reg) == n and len(new) == n + 1 and "my_metric" not in reg
    assert default_registry().names() == reg.names()
    with pytest.raises(KeyError, match="did you mean 'psf_fwhm'"):
        reg["psf_fwhmm"]


def test_results_identical_apart_from_timestamp(proj):
    a = run_verification(load_project(proj), executor=FakeSimulator().executor())
    b = run_verification(load_project(proj), executor=FakeSimulator().executor())
    a.pop("generated_at"), b.pop("generated_at")
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)
    files = a["provenance"]["files"]
    assert set(files) == {"requirements/GB-FGS-010.yaml", "requirements/GB-FGS-020.yaml",
                          "requirements/_science_objectives.yaml", "models/superbit.yaml",
                          "verification/VC-FGS-010-01.yaml", "verification/VC-FGS-020-01.yaml"}
    assert all(s.startswith("sha256:") and len(s) == 7 + 64 for s in files.values())


def test_progress_bar_reports_simulations(proj, capsys):
    quiet = run_verification(load_project(proj), executor=FakeSimulator().executor())
    sim = FakeSimulator()
    shown = run_verification(load_project(proj), executor=sim.executor(), progress=True)
    err = capsys.readouterr().err
    assert "simulating" in err and "/4 " in err      # total = 4 simulations
    # the bar advances per simulation: one batch per seed with jobs=1 (was 1, then 3)
    assert [c["seeds"] for c in sim.calls] == [[1], [2], [3], [4]]
    for doc in (quiet, shown):
        doc.pop("generated_at")
    assert quiet == shown                            # batching never changes a result


def test_replayed_telemetry_must_exist_and_is_stamped(proj):
    from fgs_verify.campaign.fingerprint import file_digest

    write(proj / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]").replace(
              "  duration_s:", "  disturbance: ../flights/night1.csv\n  duration_s:"))
    (err,) = [i.format() for i in load_project(proj).errors]
    assert "VC-FGS-010-01.yaml:8:16: error: disturbance '../flights/night1.csv' is neither" in err
    tele = write(proj / "flights" / "night1.csv", "# fgs-verify telemetry v1\nt_s,x\n0,0\n")
    sim = FakeSimulator()
    res = run_verification(load_project(proj), executor=sim.executor())
    assert {c["disturbance"] for c in sim.calls} >= {str(proj / "flights" / "night1.csv")}
    assert res["provenance"]["files"]["flights/night1.csv"] == file_digest(tele)
