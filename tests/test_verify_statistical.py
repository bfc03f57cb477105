"""ECSS pointing criteria through the verification runner: per-window indices in the runs,
Clopper-Pearson verdicts per interpretation, runs: auto, --max-runs caps, results.json
statistics, JUnit messages, and the located validation errors."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np
import pytest

from fgs_verify.pointing import index_values
from fgs_verify.pointing.windows import WindowSpec
from fgs_verify.report.junit import render_junit
from fgs_verify.api import load_project, run_verification

from verify_builders import empty_project, write

RATE = 1000


def pointing_requirement(rid: str, *, threshold: str = "30 mas", window: float = 18.0,
                         interpretation: str = "mixed", probability: float = 0.95,
                         confidence: float = 0.90, index: str = "RPE",
                         extra: str = "") -> str:
    return f"""\
id: {rid}
title: Requirement {rid}
statement: "The FGS shall hold still."
parents: [SCI-A-01]
method: analysis
criteria:
  - id: main
    metric: pointing_index
    index: {index}
    window_s: {window}
    axis: both-max
    interpretation: {interpretation}
    probability: {probability}
    confidence: {confidence}
    operator: "<"
    threshold: {threshold}
{extra}"""


def pointing_case(cid: str, verifies: str, *, runs="10", sensors: str = "fsc+gyro",
                  duration: float = 20.0, settle: float = 2.0) -> str:
    return f"""\
id: {cid}
title: Case {cid}
verifies: {verifies}
scenario:
  model: superbit
  controller: lqr
  sensors: {sensors}
  duration_s: {duration}
  monte_carlo: {{runs: {runs}, seed: 1}}
window: {{settle_s: {settle}}}
metric: pointing_index
"""


@dataclass(frozen=True)
class _Result:
    metrics: dict
    base_rate_hz: int = RATE
    settle_s: float = 2.0
    time_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    signals: dict = field(default_factory=dict)


class ExposureSimulator:
    """Per-seed exposure RPE (the kernel's std metrics) from ``std_mas(seed)``."""

    def __init__(self, std_mas):
        self.std_mas = std_mas
        self.seeds: list[int] = []

    def executor(self):
        from fgs_verify.campaign.mock import MockExecutor

        return MockExecutor(self, name="exposure")

    def __call__(self, model, scenario, seed, store_signals):
        self.seeds.append(seed)
        v = float(self.std_mas(seed))
        m = {"residual_std_mas_x": v, "residual_std_mas_y": 0.5 * v,
             "residual_mean_mas_x": 0.0, "residual_mean_mas_y": 0.0,
             "exposure_window_s": scenario.duration_s - scenario.settle_s}
        return _Result(m, settle_s=scenario.settle_s)


@pytest.fixture
def proj(tmp_path):
    return empty_project(tmp_path / "proj")


def _run(proj, sim, **kw):
    project = load_project(proj)
    assert not project.errors, [i.format() for i in project.errors]
    return run_verification(project, executor=sim.executor(), **kw)


def test_all_of_ten_runs_meeting_is_inconclusive_and_names_35_more_runs(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml", pointing_requirement("GB-FGS-010"))
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          pointing_case("VC-FGS-010-01", "[GB-FGS-010]"))
    res = _run(proj, ExposureSimulator(lambda s: 10.0 + s))
    (case,) = res["cases"]
    assert case["verdict"] == "inconclusive"
    stats = case["statistics"]
    assert {"runs", "units_meeting", "fraction", "fraction_lower", "fraction_upper",
            "probability", "confidence", "runs_needed", "interpretation"} <= set(stats)
    assert stats["runs"] == 10 and stats["units_meeting"] == 10 and stats["runs_needed"] == 35
    assert stats["fraction_lower"] == pytest.approx(0.1 ** 0.1)
    assert "35 more runs" in case["reason"]
    skipped = ET.fromstring(render_junit(res)).find("testsuite/testcase/skipped")
    assert "35 more runs" in skipped.get("message")
    # the value is the empirical P_C-quantile of the per-run RPE (larger axis): run 10
    assert case["value"] == pytest.approx(20.0) and case["statistic"] == "p95, mixed"


def test_a_clear_failure_is_decided_with_ten_runs(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml", pointing_requirement("GB-FGS-010"))
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          pointing_case("VC-FGS-010-01", "[GB-FGS-010]"))
    res = _run(proj, ExposureSimulator(lambda s: 40.0 + s))
    case = res["cases"][0]
    assert case["verdict"] == "fail" and case["statistics"]["units_meeting"] == 0
    assert case["statistics"]["fraction_upper"] < 0.95
    assert res["requirements"][0]["status"] == "failed"


def test_runs_auto_takes_the_zero_failure_count_and_passes(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml", pointing_requirement("GB-FGS-010"))
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          pointing_case("VC-FGS-010-01", "[GB-FGS-010]", runs="auto"))
    sim = ExposureSimulator(lambda s: 10.0)
    res = _run(proj, sim)
    from fgs_verify.verify.statistical import PSD_SEED_OFFSET

    # the 45 Monte Carlo seeds, plus the PSD cross-check's two fresh ones (issue 22)
    assert sorted(sim.seeds) == [*range(1, 46), 1 + PSD_SEED_OFFSET, 2 + PSD_SEED_OFFSET]
    assert res["cases"][0]["verdict"] == "pass"
    assert res["requirements"][0]["status"] == "verified"


def test_a_capped_run_never_passes_by_running_less(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml", pointing_requirement("GB-FGS-010"))
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          pointing_case("VC-FGS-010-01", "[GB-FGS-010]", runs="auto"))
    res = _run(proj, ExposureSimulator(lambda s: 10.0), max_runs=2)
    case = res["cases"][0]
    assert case["verdict"] == "inconclusive" and case["statistics"]["capped_at_runs"] == 2
    assert "capped at 2 of 45 runs" in case["reason"]


@pytest.mark.parametrize("interpretation", ["temporal", "ensemble", "mixed"])
def test_one_window_per_run_counts_the_same_in_every_interpretation(proj, interpretation):
    write(proj / "requirements" / "GB-FGS-010.yaml",
          pointing_requirement("GB-FGS-010", interpretation=interpretation))
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          pointing_case("VC-FGS-010-01", "[GB-FGS-010]", runs="20"))
    res = _run(proj, ExposureSimulator(lambda s: 25.0 if s % 10 else 35.0))
    stats = res["cases"][0]["statistics"]
    assert stats["units_meeting"] == 18 and stats["runs"] == 20
    assert stats["interpretation"] == interpretation


def test_windowed_indices_from_real_runs_equal_the_pointing_library(proj):
    """Sliding 4 s windows (not the exposure: the runs keep their series) on real short
    SuperBIT runs equal index_values on the same run's residual."""
    from fgs_verify.sim import simulate_scenario
    from fgs_verify.spec import load_model

    write(proj / "requirements" / "GB-FGS-010.yaml", pointing_requirement(
        "GB-FGS-010", window=4.0, interpretation="temporal", threshold="1 arcsec",
        extra="    placement: sliding\n    step_s: 2.0\n"))
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          pointing_case("VC-FGS-010-01", "[GB-FGS-010]", runs="2", sensors="ideal",
                        duration=12.0, settle=2.0))
    project = load_project(proj)
    assert not project.errors, [i.format() for i in project.errors]
    res = run_verification(project)
    case = res["cases"][0]
    assert case["verdict"] == "inconclusive" and case["statistics"]["units_meeting"] == 2
    model = load_model(proj / "models" / "superbit.yaml")
    pooled = []
    for seed in (1, 2):
        r = simulate_scenario(model, controller="lqr", sensors="ideal", duration_s=12.0,
                              seed=seed, settle_s=2.0)
        k0 = round(2.0 * r.base_rate_hz)
        iv = index_values("RPE", r.signals["residual_arcsec"].values[k0:], r.base_rate_hz,
                          WindowSpec(4.0, "sliding", 2.0))
        pooled.extend(iv["both-max"] * 1000.0)
    assert len(pooled) == 2 * 4
    assert np.allclose(sorted(case["window_values"]), sorted(pooled), rtol=1e-6)


@pytest.mark.parametrize("req_extra, case_edit, message", [
    ("", lambda t: t.replace("metric: pointing_index", "metric: pointing_index\nstatistic: p95"),
     "statistic 'p95' does not apply"),
    ("", lambda t: t.replace("runs: 10", "runs: auto").replace(
        "metric: pointing_index", "metric: los_residual_std"),
     "case metric 'los_residual_std' differs"),
])
def test_case_level_errors_are_located(proj, req_extra, case_edit, message):
    write(proj / "requirements" / "GB-FGS-010.yaml", pointing_requirement("GB-FGS-010"))
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          case_edit(pointing_case("VC-FGS-010-01", "[GB-FGS-010]")))
    errors = [i.format() for i in load_project(proj).errors]
    assert any(message in e and "VC-FGS-010-01.yaml:" in e for e in errors), errors


@pytest.mark.parametrize("edit, message", [
    (lambda t: t.replace("    interpretation: mixed\n", ""), "needs its interpretation"),
    (lambda t: t.replace("    confidence: 0.9\n", ""), "probability and confidence go together"),
    (lambda t: t.replace("    index: RPE\n", ""), "belongs to a pointing index criterion"),
    (lambda t: t.replace("    index: RPE\n", "").replace("    window_s: 18.0\n", "").replace(
        "    axis: both-max\n", ""), "give index"),
    (lambda t: t.replace("metric: pointing_index", "metric: los_residual_std"),
     "needs metric: pointing_index"),
    (lambda t: t.replace("    window_s: 18.0\n", ""), "needs window_s"),
    (lambda t: t.replace("axis: both-max", "axis: both-max\n    placement: sliding"),
     "needs step_s"),
    (lambda t: t.replace("probability: 0.95", "probability: 1.5"), "less than 1"),
])
def test_criterion_errors_are_located(proj, edit, message):
    write(proj / "requirements" / "GB-FGS-010.yaml", edit(pointing_requirement("GB-FGS-010")))
    errors = [i.format() for i in load_project(proj).errors]
    assert any(message in e and "GB-FGS-010.yaml:" in e for e in errors), errors


def test_runs_auto_needs_a_statistical_criterion(proj):
    from verify_builders import requirement, sim_case

    write(proj / "requirements" / "GB-FGS-010.yaml", requirement("GB-FGS-010"))
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]").replace("runs: 3", "runs: auto"))
    errors = [i.format() for i in load_project(proj).errors]
    assert any("runs: auto needs a linked criterion with probability" in e for e in errors)


def test_a_broken_requirement_gives_one_error_not_its_knock_on_effects(tmp_path):
    """A requirement file that does not parse is reported once: no 'unknown parent' for its
    children, no 'runs: auto needs a statistical criterion' for the cases linking to it."""
    from verify_builders import copy_shipped_project

    proj = copy_shipped_project(tmp_path / "proj")
    (proj / "requirements" / "GB-FGS-010.yaml").write_text("id: GB-FGS-010\nstatement: [x\n")
    errors = [i.format() for i in load_project(proj).errors]
    assert len(errors) == 1 and "GB-FGS-010.yaml:3:1: error: YAML syntax error" in errors[0]
