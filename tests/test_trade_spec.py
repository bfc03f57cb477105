"""Trade specs: values, designs, linked factors, located errors for bad specs (exit 2, nothing
written), the ``new trade`` template and ``trade list``. No simulation here."""

from __future__ import annotations

import json

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fgs_verify.cli import main
from fgs_verify.errors import SpecError
from fgs_verify.trade.expressions import evaluate
from fgs_verify.trade.factors import shrink_grid
from fgs_verify.trade.plan import load_trade
from fgs_verify.trade.spec import MAX_POINTS, Range

from trade_project import trade_project, write_trade

LOC = re.compile(r"^(?P<path>[^\n:]+\.yaml):(?P<line>\d+):(?P<col>\d+): error: (?P<msg>.+)$",
                 re.MULTILINE)


@pytest.fixture
def proj(tmp_path):
    return trade_project(tmp_path / "proj")


@settings(max_examples=40, deadline=None)
@given(lo=st.floats(1e-6, 1.0), ratio=st.floats(1.5, 1e4), count=st.integers(2, 40))
def test_log_range_has_a_constant_ratio_and_exact_ends(lo, ratio, count):
    r = Range(min=lo, max=lo * ratio, count=count, spacing="log")
    v = np.array(r.values())
    assert v[0] == lo and v[-1] == lo * ratio and len(v) == count
    steps = v[1:] / v[:-1]
    assert np.allclose(steps, ratio ** (1.0 / (count - 1)), rtol=1e-9)


def test_linear_range_has_equal_steps():
    assert Range(min=0.02, max=0.1, count=5).values() == pytest.approx(
        [0.02, 0.04, 0.06, 0.08, 0.1], abs=1e-15)


@pytest.mark.parametrize("expr, x, want", [
    ("x", "lqr", "lqr"), ("0.6 / x", 12.0, 0.05), ("min(0.05, 0.6 / x)", 5.0, 0.05),
    ("sqrt(x) * 2 ** 3", 4.0, 16.0), ("-x + log10(100)", 1.0, 1.0), (0.25, 3.0, 0.25),
])
def test_expressions(expr, x, want):
    assert evaluate(expr, x) == pytest.approx(want) if isinstance(want, float) else \
        evaluate(expr, x) == want


@pytest.mark.parametrize("expr", ["__import__('os')", "x.real", "open('f')", "1 / (x - x)",
                                  "(-8) ** 0.5", "x" + " + x" * 300])
def test_bad_expressions_are_value_errors(expr):
    with pytest.raises(ValueError):
        evaluate(expr, 2.0)


@pytest.mark.parametrize("expr", ["9 ** 9 ** 9", "99 ** 99 ** 99", "2 ** 2 ** 2 ** 2 ** 2 ** 2",
                                  "exp(exp(exp(x)))", "(" * 10 + "x" + " ** x)" * 10])
def test_an_expression_is_evaluated_in_bounded_time(expr):
    """An integer power tower used to compute a multi-gigabyte integer (minutes): the
    evaluation now ends at once with an error (a thread so that a regression fails here
    instead of hanging the suite)."""
    import threading

    outcome = []

    def go():
        try:
            outcome.append(evaluate(expr, 3.0))
        except ValueError as exc:
            outcome.append(exc)

    t = threading.Thread(target=go, daemon=True)
    t.start()
    t.join(timeout=5.0)
    assert outcome, f"{expr!r} did not finish in 5 s"
    assert isinstance(outcome[0], ValueError) and "overflows" in str(outcome[0])


def test_nested_parentheses_alone_are_fine():
    assert evaluate("(" * 100 + "x" + ")" * 100, 2.5) == 2.5


def test_shrink_grid_keeps_the_ends():
    vals = [list(range(8)), list(range(8))]
    out = shrink_grid(vals, 9)
    assert out == [[0, 4, 7], [0, 4, 7]]
    assert shrink_grid(vals, 1) == [[0], [0]]


def test_shipped_trades_validate_against_the_shipped_project(repo_root):
    from fgs_verify.trade.plan import trade_names

    names = trade_names(repo_root)
    assert {"gyro-vs-latency", "fsm-bandwidth-vs-controller", "fsc-rate"} <= set(names)
    for name in names:
        plan = load_trade(name, repo_root)
        assert plan.points and plan.case.links
        assert len(plan.seeds) == plan.runs_needed == 45   # runs: auto at 95 %/90 %


def test_grid_points_and_common_seeds(proj):
    plan = load_trade("gyro-vs-latency", proj)
    assert len(plan.points) == 64
    arws = sorted({p.values[0] for p in plan.points})
    assert arws[0] == 1e-4 and arws[-1] == 3e-3 and len(arws) == 8
    assert plan.seeds == tuple(range(1000, 1045))
    small = load_trade("gyro-vs-latency", proj, max_points=9, runs=5)
    assert len(small.points) == 9 and small.seeds == tuple(range(1000, 1005))


def test_linked_factor_sets_every_path(proj):
    plan = load_trade("fsc-rate", proj)
    for p in plan.points:
        rate = plan.factors_of(p)["frame_rate"]
        got = {o.path_text: o.value for o in p.setting.overrides}
        assert got["sensors.fsc.mean_rate_hz"] == got["sensors.fsc.max_rate_hz"] == rate
        assert got["sensors.fsc.exposure_s"] <= 1.0 / rate + 1e-12
    assert {p.setting.scenario["sensors"] for p in plan.points} == {"fsc", "fsc+gyro"}


@pytest.mark.parametrize("design", ["lhs", "sobol"])
def test_sampled_designs_cover_the_distribution(proj, design):
    write_trade(proj, "sampled", f"""
        title: sampled
        base: {{case: VC-FGS-010-01}}
        design: {design}
        samples: 16
        sampling_seed: 3
        factors:
          - path: sensors.gyro.arw_deg_per_sqrt_h
            distribution: {{kind: log-uniform, min: 1.0e-4, max: 1.0e-2}}
          - path: scenario.controller
            values: [pid, lqr]
        """)
    plan = load_trade("sampled", proj)
    u = np.log10([p.values[0] for p in plan.points]) + 4.0   # in [0, 2)
    assert len(plan.points) == 16 and np.all((u >= 0) & (u < 2))
    if design == "lhs":   # one sample in each of the 16 equal strata (in log)
        assert sorted(np.floor(u * 8).astype(int)) == list(range(16))
    assert {p.values[1] for p in plan.points} == {"pid", "lqr"}


BAD = {
    "unknown path": ("""
        factors:
          - path: sensors.gyro.arw_deg_per_sqr_h
            values: [0.001]
        """, "did you mean 'arw_deg_per_sqrt_h'", "arw_deg_per_sqr_h"),
    "empty range": ("""
        factors:
          - path: sensors.fsc.latency_s
            range: {min: 0.1, max: 0.02, count: 4}
        """, "empty range", "range:"),
    "zero count": ("""
        factors:
          - path: sensors.fsc.latency_s
            range: {min: 0.02, max: 0.1, count: 0}
        """, "empty range", "range:"),
    "log range through 0": ("""
        factors:
          - path: sensors.gyro.arw_deg_per_sqrt_h
            range: {min: 0.0, max: 0.003, count: 4, spacing: log}
        """, "through 0 or negative", "range:"),
    "too many points": ("""
        factors:
          - path: sensors.gyro.arw_deg_per_sqrt_h
            range: {min: 1.0e-4, max: 0.003, count: 101, spacing: log}
          - path: sensors.fsc.latency_s
            range: {min: 0.02, max: 0.1, count: 100}
        """, f"more than the limit of {MAX_POINTS}", "factors:"),
    "invalid value for the model": ("""
        factors:
          - path: sensors.gyro.arw_deg_per_sqrt_h
            values: [0.001, -0.001]
        """, "gives an invalid model", "-0.001"),
    "unknown scenario setting": ("""
        factors:
          - path: scenario.controler
            values: [p, lqr]
        """, "did you mean 'controller'", "scenario.controler"),
    "bad controller": ("""
        factors:
          - path: scenario.controller
            values: [p, lqg]
        """, "'p', 'pid' or 'lqr'", "lqg"),
    "bad link expression": ("""
        factors:
          - name: rate
            values: [10.0]
            set: {sensors.fsc.exposure_s: "open(x)"}
        """, "not allowed", "values:"),
}
# Costs are checked at load (issue 25 fault 2: each of these hung or exited 3 mid-run).
for _label, _cost, _needle in (
        ("cost power tower", "9 ** 9 ** 9", "overflows"),
        ("cost unparsable", "(x", "cannot parse"),
        ("cost a word", "cheap", "not a number"),
        ("cost overflow", "10.0 ** 400", "overflows"),
        ("cost exp overflow", "exp(x * 1.0e6)", "overflows"),
        ("cost nested too deep", "(" * 240 + "x + 1" + ")" * 240, "cannot parse"),
        ("cost long", "x + " * 200 + "1", "at most 500"),
        ("cost division by zero", "1 / (x - 0.001)", "division by zero")):
    BAD[_label] = (f"""
        factors:
          - path: sensors.gyro.arw_deg_per_sqrt_h
            values: [0.001, 0.002]
            cost: "{_cost}"
        """, _needle, "cost:")


@pytest.mark.parametrize("name", list(BAD))
def test_bad_trade_exits_2_located_and_writes_nothing(proj, capsys, name):
    body, needle, where = BAD[name]
    path = write_trade(proj, "bad", "title: bad\nbase: {case: VC-FGS-010-01}\n"
                       + body.replace("\n        ", "\n").lstrip("\n"))
    code = main(["--project", str(proj), "trade", "run", "bad", "--runs", "1"])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    m = LOC.search(err)
    assert m is not None, err
    assert m["path"] == str(path) and needle in m["msg"], err
    line = path.read_text().splitlines()[int(m["line"]) - 1]
    assert where in line, (line, err)
    assert not (proj / "reports").exists()


def test_unknown_case_and_unknown_trade(proj, capsys):
    write_trade(proj, "bad", """
        title: bad
        base: {case: VC-FGS-010-1}
        factors:
          - path: scenario.controller
            values: [p]
        """)
    assert main(["--project", str(proj), "trade", "run", "bad"]) == 2
    assert "did you mean VC-FGS-010-01" in capsys.readouterr().err
    assert main(["--project", str(proj), "trade", "run", "gyro-vs-latenc"]) == 2
    assert "did you mean gyro-vs-latency" in capsys.readouterr().err


def test_name_must_match_the_file(proj):
    path = write_trade(proj, "other", "title: t\nbase: {case: VC-FGS-010-01}\nfactors:\n"
                       "  - {path: scenario.controller, values: [p]}\n")
    path.write_text(path.read_text().replace("name: other", "name: else"))
    with pytest.raises(SpecError, match="does not match the file name"):
        load_trade("other", proj)


def test_new_trade_template_validates_and_lists(proj, capsys):
    assert main(["--project", str(proj), "new", "trade", "my-trade"]) == 0
    plan = load_trade("my-trade", proj)
    assert len(plan.points) == 8 and plan.case.spec.id == "VC-FGS-010-01"
    assert main(["--project", str(proj), "new", "trade", "my-trade"]) == 2   # never overwritten
    assert main(["--project", str(proj), "new", "trade", "Bad_Name"]) == 2
    capsys.readouterr()
    assert main(["--project", str(proj), "trade", "list"]) == 0
    out = capsys.readouterr().out
    assert "my-trade" in out and "never run" in out and "gyro-vs-latency" in out


def test_trade_list_shows_a_trade_with_a_hanging_cost_as_invalid(proj, capsys):
    write_trade(proj, "tower", "title: t\nbase: {case: VC-FGS-010-01}\nfactors:\n"
                "  - path: sensors.gyro.arw_deg_per_sqrt_h\n    values: [0.001]\n"
                "    cost: '9 ** 9 ** 9'\n")
    main(["--project", str(proj), "trade", "list", "--json"])
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    assert rows["tower"]["valid"] is False and "overflows" in rows["tower"]["error"]


def test_base_scenario_with_criteria(proj):
    write_trade(proj, "scen", """
        title: from a scenario
        base:
          scenario: {model: gigabit, controller: pid, sensors: ideal, duration_s: 20.0}
          window: {settle_s: 5.0}
          metric: los_residual_std
          statistic: max
        criteria: [GB-FGS-010]
        monte_carlo: {runs: 3, seed: 7}
        factors:
          - path: fsm.natural_frequency_scale.factor
            values: [0.5, 2.0]
        """)
    plan = load_trade("scen", proj)
    assert plan.case.spec.id == "TRADE-SCEN" and plan.seeds == (7, 8, 9)
    assert plan.case.links[0].threshold == 30.0 and plan.case.conditions.axis == "both-max"
    assert math.isclose(plan.probability, 0.95) and math.isclose(plan.confidence, 0.90)


def test_base_scenario_bad_criterion_is_located_in_the_trade(proj):
    path = write_trade(proj, "scen", """
        title: from a scenario
        base:
          scenario: {model: gigabit, controller: pid, sensors: ideal, duration_s: 20.0}
          metric: los_residual_std
        criteria: [GB-FGS-01]
        factors:
          - path: scenario.controller
            values: [p]
        """)
    with pytest.raises(SpecError) as exc:
        load_trade("scen", proj)
    issue = exc.value.issues[0]
    assert issue.path == str(path) and "GB-FGS-01" in issue.message
    assert "criteria" in path.read_text().splitlines()[issue.line - 1]
