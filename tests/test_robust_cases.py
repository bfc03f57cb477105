"""Robust verification cases through the real runner and campaign engine (issue 22).

The simulator is a ``MockExecutor`` handler whose exposure RPE is a known function of the
model's parameters (what the robust machinery must find), so planning, model changes, run
keys, the cache and the statistics run for real. Oracles: a zero-width uncertainty gives the
nominal verdict bit for bit; a one-parameter probability of compliance agrees with a
brute-force sweep within its Clopper–Pearson interval; the Sobol indices through the engine
equal SALib's on the same function; the worst case found is at the analytic worst point;
the budget and the freshness states; bad blocks are located input errors (exit 2).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from fgs_verify.api import load_project, run_robust, run_verification, verify_and_report
from fgs_verify.campaign.cache import ResultCache
from fgs_verify.campaign.mock import MockExecutor
from fgs_verify.robust.store import result_path, robust_entries

from test_verify_statistical import _Result, pointing_requirement
from verify_builders import empty_project, write

LAT_LO, LAT_HI = 0.04, 0.085   # the shipped uniform range of sensors.fsc.latency_s
THRESHOLD_MAS = 30.0


def rpe_mas(model, seed: int, noise: float = 0.0) -> float:
    """The handler's exposure RPE: rises linearly with the FSC latency (10 -> 50 mas over
    its range), a little with the FSM frequency, plus an optional seed term."""
    lat = model.spec.sensors.fsc.latency_s
    wn = model.spec.fsm.natural_frequency_rad_s.x
    return (10.0 + 40.0 * (lat - LAT_LO) / (LAT_HI - LAT_LO) + 1e-3 * (wn - 700.0)
            + noise * ((seed * 7919) % 11 - 5))


class Sim:
    """The mock simulator; ``calls`` counts the runs it made."""

    def __init__(self, noise: float = 0.0):
        self.noise = noise
        self.calls = 0

    def executor(self) -> MockExecutor:
        return MockExecutor(self, name=f"robust-{self.noise}")

    def __call__(self, model, scenario, seed, store_signals):
        self.calls += 1
        v = rpe_mas(model, seed, self.noise)
        m = {"residual_std_mas_x": v, "residual_std_mas_y": 0.5 * v,
             "residual_mean_mas_x": 0.0, "residual_mean_mas_y": 0.0,
             "exposure_window_s": scenario.duration_s - scenario.settle_s}
        return _Result(m, settle_s=scenario.settle_s)


ROBUST_ID = "VC-FGS-010-09"
NOMINAL = """\
id: VC-FGS-010-01
title: nominal
verifies: [GB-FGS-010]
scenario:
  model: gigabit
  controller: lqr
  sensors: fsc+gyro
  duration_s: 20.0
  monte_carlo: {runs: 12, seed: 100}
window: {settle_s: 2.0}
metric: pointing_index
"""


def robust_case(block: str, cid: str = ROBUST_ID) -> str:
    body = "\n".join("  " + line for line in block.strip().splitlines())
    return f"""\
id: {cid}
title: robust
verifies: [GB-FGS-010]
scenario: {{model: gigabit, controller: lqr, sensors: fsc+gyro, duration_s: 20.0}}
window: {{settle_s: 2.0}}
metric: pointing_index
role: informative
uncertainty:
{body}
"""


def make_project(tmp: Path, block: str, *, uncertainty: str | None = None,
                 nominal: bool = False) -> Path:
    p = empty_project(tmp / "proj", "gigabit")
    if uncertainty is not None:   # replace the model's uncertainty: section
        model = p / "models" / "gigabit.yaml"
        text = model.read_text(encoding="utf-8")
        model.write_text(text[:text.index("\nuncertainty:")] + "\n" + uncertainty,
                         encoding="utf-8")
    write(p / "requirements" / "GB-FGS-010.yaml", pointing_requirement("GB-FGS-010"))
    write(p / "verification" / f"{ROBUST_ID}.yaml", robust_case(block))
    if nominal:
        write(p / "verification" / "VC-FGS-010-01.yaml", NOMINAL)
    return p


def loaded(p: Path):
    project = load_project(p)
    assert not project.errors, [i.format() for i in project.errors]
    return project


ZERO_WIDTH = """\
uncertainty:
  parameters:
    - path: sensors.fsc.latency_s
      normal: {sd: 0.0}
      source: zero width
    - path: fsm.natural_frequency_rad_s.x
      uniform: {relative: 0.0}
      source: zero width
"""

ONE_PARAMETER = """\
uncertainty:
  parameters:
    - path: sensors.fsc.latency_s
      uniform: {min: 0.04, max: 0.085}
      source: test
"""


def test_zero_width_uncertainty_gives_the_nominal_verdict_bit_for_bit(tmp_path):
    p = make_project(tmp_path, """\
parameters: all
design: {kind: lhs, points: 4}
seeds_per_point: 3
seed: 100
sensitivity: {base_samples: 0}
worst_case: {budget: 0}
early_stop: false
max_runs: 12""", uncertainty=ZERO_WIDTH, nominal=True)
    project = loaded(p)
    sim = Sim(noise=1.5)
    cache = ResultCache(tmp_path / "cache")
    nominal = run_verification(project, executor=sim.executor(), cache=cache)
    (case,) = [c for c in nominal["cases"] if c["id"] == "VC-FGS-010-01"]
    assert [c["id"] for c in nominal["cases"]] == ["VC-FGS-010-01"]   # robust: not run
    stats = case["checks"][0]["statistics"]
    before = sim.calls
    (rec,) = run_robust(project, executor=sim.executor(), cache=cache)
    assert sim.calls == before          # the very scenarios and seeds: all from the cache
    comp = rec["compliance"]
    for key in ("verdict", "units_meeting", "n_units", "fraction", "fraction_lower",
                "fraction_upper", "probability", "confidence", "runs_needed"):
        assert comp[key] == stats[key], key
    assert comp["values"] == [r["value"] for r in case["runs"]]   # bit for bit
    assert rec["verdict"] == case["verdict"]


def test_one_parameter_compliance_agrees_with_a_brute_force_sweep(tmp_path):
    p = make_project(tmp_path, """\
parameters: [sensors.fsc.latency_s]
design: {kind: sobol, points: 64}
seeds_per_point: 1
seed: 7
sensitivity: {base_samples: 0}
worst_case: {budget: 0}
early_stop: false
max_runs: 64""", uncertainty=ONE_PARAMETER)
    project = loaded(p)
    (rec,) = run_robust(project, executor=Sim().executor())
    comp = rec["compliance"]
    assert comp["n_units"] == 64 and not comp["stopped_early"]
    # brute force: the handler on a fine sweep of the uniform latency
    model = project.models[project.cases[ROBUST_ID].model_path]
    lat = np.linspace(LAT_LO, LAT_HI, 100_001)
    v = 10.0 + 40.0 * (lat - LAT_LO) / (LAT_HI - LAT_LO)
    truth = float(np.mean(v < THRESHOLD_MAS))
    assert model.spec.fsm.natural_frequency_rad_s.x == 700.0
    assert comp["fraction_lower"] <= truth <= comp["fraction_upper"]
    assert abs(comp["fraction"] - truth) < 0.05
    assert comp["verdict"] == "fail"    # ~50 % against P_C 95 %: the verdict can fail


SENSITIVITY_BLOCK = """\
parameters: [sensors.fsc.latency_s, fsm.natural_frequency_rad_s.]
design: {kind: sobol, points: 16}
seeds_per_point: 1
seed: 11
sensitivity: {base_samples: 16}
worst_case: {budget: 24, population: 8}
early_stop: false
max_runs: 400"""


@pytest.fixture(scope="module")
def sensitivity_run(tmp_path_factory):
    p = make_project(tmp_path_factory.mktemp("sens"), SENSITIVITY_BLOCK)
    project = loaded(p)
    sim = Sim()
    cache = ResultCache(p / "cache")
    (rec,) = run_robust(project, executor=sim.executor(), cache=cache)
    return project, rec, sim, cache


def test_sobol_indices_through_the_engine_equal_salibs_on_the_same_function(sensitivity_run):
    from fgs_verify.robust.plan import plan_robust
    from fgs_verify.robust.sensitivity import saltelli_design, sobol_indices

    project, rec, _, _ = sensitivity_run
    plan = plan_robust(project, project.cases[ROBUST_ID])
    assert plan.assumptions == ["fsm.natural_frequency_rad_s", "sensors.fsc.latency_s"]
    u = saltelli_design(plan.dimension, 16, 11, groups=list(plan.groups))
    vals = plan.values(u)
    names = plan.names
    lat = vals[:, names.index("sensors.fsc.latency_s")]
    wn = vals[:, names.index("fsm.natural_frequency_rad_s.x")]
    y = 10.0 + 40.0 * (lat - LAT_LO) / (LAT_HI - LAT_LO) + 1e-3 * (wn - 700.0)
    ref = sobol_indices(y, names, seed=11, groups=list(plan.groups)).to_json()
    got = rec["sensitivity"]["metric"]
    assert got["names"] == ref["names"]
    np.testing.assert_allclose(got["total"], ref["total"], rtol=1e-12)
    np.testing.assert_allclose(got["first"], ref["first"], rtol=1e-12)
    assert got["ranking"][0] == "sensors.fsc.latency_s"
    # the failure indicator is decided by the latency alone: the line names it
    assert rec["deciding"]["of"] == "failure"
    assert rec["deciding"]["assumptions"] == ["sensors.fsc.latency_s"]
    assert "FSC latency" in rec["deciding"]["line"]


def test_worst_case_search_finds_the_analytic_worst_point(sensitivity_run):
    _, rec, _, _ = sensitivity_run
    w = rec["worst_case"]
    # the RPE rises with the latency (to its upper end); the analytic worst value is 50 mas
    assert w["parameters"]["sensors.fsc.latency_s"] > LAT_HI - 0.1 * (LAT_HI - LAT_LO)
    assert w["value"] == pytest.approx(THRESHOLD_MAS - w["margin"])
    assert w["value"] > 46.0 and w["verdict"] == "fail"
    assert w["evaluations"] == 24


def test_budget_is_stated_and_a_rerun_is_served_by_the_cache(sensitivity_run):
    project, rec, sim, cache = sensitivity_run
    b = rec["budget"]
    assert b["planned"] == {"compliance": 16, "sensitivity": 16 * (2 + 2),
                            "worst_case": 24, "total": 16 + 64 + 24}
    # first-order and total indices only: the rows A, AB_1, AB_2, B are distinct points
    assert b["runs"] == b["simulated"] == b["planned"]["total"] <= b["max_runs"]
    before = sim.calls
    (again,) = run_robust(project, executor=sim.executor(), cache=cache)
    assert sim.calls == before and again["budget"]["simulated"] == 0
    assert again["budget"]["reused"] == b["runs"]
    for key in ("compliance", "sensitivity", "worst_case", "deciding"):
        assert again[key] == rec[key]


def test_a_clear_failure_stops_the_design_after_the_first_look(tmp_path):
    p = make_project(tmp_path, """\
parameters: [sensors.fsc.latency_s]
design: {kind: sobol, points: 32}
seeds_per_point: 2
sensitivity: {base_samples: 0}
worst_case: {budget: 0}
max_runs: 64""", uncertainty="""\
uncertainty:
  parameters:
    - path: sensors.fsc.latency_s
      uniform: {min: 0.07, max: 0.085}
      source: test (every run above 30 mas)
""")
    (rec,) = run_robust(loaded(p), executor=Sim().executor())
    comp = rec["compliance"]
    assert comp["stopped_early"] and comp["n_units"] == 10 and comp["verdict"] == "fail"
    assert rec["budget"]["runs"] == 10


def test_freshness_never_run_fresh_stale(tmp_path):
    p = make_project(tmp_path, """\
parameters: [sensors.fsc.latency_s]
design: {kind: lhs, points: 4}
sensitivity: {base_samples: 0}
worst_case: {budget: 0}
max_runs: 8""", uncertainty=ONE_PARAMETER)
    (e,) = robust_entries(loaded(p))
    assert e["never_run"] and e["rerun"] == f"fgs-verify run --robust --only {ROBUST_ID}"
    run_robust(loaded(p), executor=Sim().executor())
    assert result_path(p, ROBUST_ID).is_file()
    (e,) = robust_entries(loaded(p))
    assert not e["stale"] and e["record"]["case"] == ROBUST_ID
    model = p / "models" / "gigabit.yaml"
    model.write_text(model.read_text().replace("max: 0.085", "max: 0.09"))
    (e,) = robust_entries(loaded(p))
    assert e["stale"] and e["stale_reasons"] == ["the model changed since it ran"]
    result_path(p, ROBUST_ID).write_text("{not json")
    (e,) = robust_entries(loaded(p))
    assert e["stale"] and "cannot be read" in e["stale_reasons"][0]


def test_plain_run_shows_the_cached_robust_result_and_robust_only_runs_it(tmp_path, monkeypatch,
                                                                         capsys):
    from fgs_verify import cli
    from fgs_verify.commands import run as run_cmd

    p = make_project(tmp_path, """\
parameters: [sensors.fsc.latency_s]
design: {kind: lhs, points: 4}
sensitivity: {base_samples: 2}
worst_case: {budget: 0}
max_runs: 16""", uncertainty=ONE_PARAMETER, nominal=True)
    sim = Sim()
    monkeypatch.setattr(run_cmd, "executor_from_args", lambda args, **kw: sim.executor())
    monkeypatch.setenv("FGS_VERIFY_RENDER_WORKER", "0")
    argv = ["run", "--project", str(p), "--format", "json", "--no-progress"]
    cli.main(argv)
    out = capsys.readouterr().out
    assert sim.calls == 12 + 2                   # the nominal case and its 2 PSD runs
    assert re.search(rf"robust\s+{ROBUST_ID}\s+never run: fgs-verify run --robust", out)
    cli.main([*argv, "--robust", "--only", ROBUST_ID])
    out = capsys.readouterr().out
    # design 4 + Saltelli 2 x (1 + 2) rows, of which AB_1 = B: 4 distinct runs
    assert sim.calls == 14 + 4 + 4               # and no nominal run
    assert re.search(rf"robust\s+{ROBUST_ID}\s+\[fresh\] fail: P\(compliance\)", out)
    assert "FSC latency (sensors.fsc.latency_s; total Sobol index" in out
    cli.main(argv)                               # plain again: shown, not run
    out = capsys.readouterr().out
    assert sim.calls == 22 and "[fresh]" in out   # the nominal runs: from the cache


def test_run_robust_report_draws_the_sobol_chart(tmp_path, monkeypatch):
    monkeypatch.setenv("FGS_VERIFY_RENDER_WORKER", "0")
    p = make_project(tmp_path, """\
parameters: [sensors.fsc.latency_s, fsm.natural_frequency_rad_s.]
design: {kind: lhs, points: 4}
sensitivity: {base_samples: 4}
worst_case: {budget: 8}
max_runs: 64""")
    entries: list = []
    _, _written, rendered = verify_and_report(p, p / "reports", ["html"], robust=True,
                                             executor=Sim().executor(), robust_out=entries)
    assert not rendered.missing
    html = (p / "reports" / "report.html").read_text()
    assert 'id="robust-VC-FGS-010-09"' in html and "What decides it:" in html
    assert "Sobol first-order and total indices" in html     # the chart's caption
    assert entries[0]["record"]["deciding"]["assumptions"][0] == "sensors.fsc.latency_s"


BAD = [
    ("parameters: [sensors.fsc.latncy_s]\nmax_runs: 100", "parameters",
     "not uncertain: 'sensors.fsc.latncy_s'"),
    ("parameters: [nothing.]\nmax_runs: 100", "parameters", "no uncertain path starts with"),
    ("parameters: all\nmax_runs: 10", "max_runs", "above max_runs 10"),
    ("parameters: all\ndesign: {kind: grid}\nmax_runs: 500", "kind",
     "Input should be 'sobol' or 'lhs'"),
    ("parameters: all\nsensitivity: {base_samples: 3}\nmax_runs: 500", "sensitivity",
     "power of 2"),
    ("parameters: all\nmax_runs: 500\nconditions: {elevation_deg: {min: 10, max: 95}}",
     "elevation_deg", "outside [0, 90] deg"),
]


@pytest.mark.parametrize("block, key, message", BAD)
def test_bad_uncertainty_block_is_a_located_input_error(tmp_path, capsys, block, key, message):
    from fgs_verify import cli

    p = make_project(tmp_path, block)
    assert cli.main(["validate", "--project", str(p)]) == 2
    err = capsys.readouterr().err
    case_file = p / "verification" / f"{ROBUST_ID}.yaml"
    lines = case_file.read_text().splitlines()
    hit = [ln for ln in err.splitlines() if message in ln]
    assert hit, err
    m = re.match(rf"{re.escape(str(case_file))}:(\d+):\d+: error: ", hit[0])
    assert m, hit[0]
    assert key in lines[int(m.group(1)) - 1]     # the line of the offending entry
    assert "Traceback" not in err


def test_a_design_point_outside_a_fields_range_is_an_error_verdict_not_a_crash(tmp_path):
    p = make_project(tmp_path, """\
parameters: [sensors.fsc.latency_s]
design: {kind: sobol, points: 8}
sensitivity: {base_samples: 0}
worst_case: {budget: 0}
max_runs: 8""", uncertainty="""\
uncertainty:
  parameters:
    - path: sensors.fsc.latency_s
      normal: {sd: 1.0}
      source: test (half the draws are negative latencies)
""")
    (rec,) = run_robust(loaded(p), executor=Sim().executor())
    assert rec["verdict"] == "error" and "is not a valid model" in rec["reason"]
    assert "sensors.fsc.latency_s" in rec["reason"] or "latency" in rec["reason"]
    assert rec["compliance"] is None and rec["worst_case"] is None


def test_a_prefix_picks_up_uncertain_entries_added_later_and_conditions_vary(tmp_path):
    """``disturbance.`` selects whatever disturbance entries the model declares (here one
    beyond the shipped ones, as the disturbance scenario set adds); an elevation range is a
    design dimension of its own that reaches the scenarios."""
    from fgs_verify.robust.plan import plan_robust

    p = make_project(tmp_path, """\
parameters: [disturbance.]
conditions: {elevation_deg: {min: 20, max: 60}}
design: {kind: lhs, points: 8}
sensitivity: {base_samples: 0}
worst_case: {budget: 0}
max_runs: 8""", uncertainty="""\
uncertainty:
  parameters:
    - path: disturbance.lines.0.frequency_hz
      uniform: {min: 0.35, max: 0.45}
      source: test
    - path: disturbance.lines.1.quality_factor
      uniform: {min: 10.0, max: 30.0}
      source: test (an entry the shipped model does not declare)
    - path: sensors.fsc.latency_s
      uniform: {min: 0.04, max: 0.085}
      source: test (not selected)
""")
    project = loaded(p)
    plan = plan_robust(project, project.cases[ROBUST_ID])
    assert plan.names == ["disturbance.lines.0.frequency_hz",
                          "disturbance.lines.1.quality_factor", "elevation_deg"]
    seen = []

    class Recording(Sim):
        def __call__(self, model, scenario, seed, store_signals):
            seen.append((scenario.elevation_deg, model.spec.disturbance.lines[1].quality_factor))
            return super().__call__(model, scenario, seed, store_signals)

    (rec,) = run_robust(project, executor=Recording().executor())
    elevations = sorted(e for e, _ in seen)
    assert len(set(elevations)) == 8 and 20.0 <= elevations[0] and elevations[-1] <= 60.0
    # LHS: one point in each eighth of the range
    assert sorted(int((e - 20.0) // 5.0) for e in elevations) == list(range(8))
    assert all(10.0 <= q <= 30.0 for _, q in seen) and len({q for _, q in seen}) == 8
    assert [q["path"] for q in rec["parameters"]][-1] == "elevation_deg"


def test_a_robust_case_with_role_verdict_is_warned_that_it_is_not_rolled_up(tmp_path):
    p = make_project(tmp_path, "parameters: all\nmax_runs: 500")
    case = p / "verification" / f"{ROBUST_ID}.yaml"
    case.write_text(case.read_text().replace("role: informative\n", ""))
    project = load_project(p)
    assert not project.errors
    (w,) = [i for i in project.warnings if "rolled up" in i.message]
    assert w.path == str(case)
