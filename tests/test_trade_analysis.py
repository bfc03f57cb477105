"""Trade analysis without simulation: point verdicts against scipy's exact binomial bounds,
the interpolated boundary against closed forms, sensitivities of known functions."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import binomtest

from fgs_verify.pointing.statistics import zero_failure_runs
from fgs_verify.trade.analysis import (boundaries, cheapest, grid_sensitivity, limit_along,
                                       sampled_sensitivity)
from fgs_verify.trade.evaluate import PointResult
from fgs_verify.trade.plan import load_trade
from fgs_verify.trade.verdict import judge, meets

from trade_project import trade_project, write_trade

LEVELS = [(0.95, 0.90), (0.90, 0.80), (0.80, 0.80)]


@settings(max_examples=60, deadline=None)
@given(k=st.integers(0, 60), extra=st.integers(0, 40), level=st.sampled_from(LEVELS))
def test_fraction_bounds_are_scipys_one_sided_exact_bounds(k, extra, level):
    n = k + extra
    if n == 0:
        return
    p, c = level
    values = [0.0] * k + [2.0] * extra          # k runs meet "< 1"
    v = judge(values, "<", 1.0, p, c)
    ci = binomtest(k, n).proportion_ci(confidence_level=2 * c - 1, method="exact")
    assert v.units_meeting == k and v.runs == n
    assert v.fraction_lower == pytest.approx(ci.low, abs=1e-9)
    assert v.fraction_upper == pytest.approx(ci.high, abs=1e-9)
    want = "pass" if ci.low >= p else "fail" if ci.high < p else "inconclusive"
    assert v.verdict == want


@settings(max_examples=60, deadline=None)
@given(data=st.data(), level=st.sampled_from(LEVELS), op=st.sampled_from(["<", "<=", ">", ">="]))
def test_deciding_values_say_the_verdict(data, level, op):
    """pass <=> bound_value meets the criterion (with the runs the rule needs); not fail <=>
    optimistic_value meets it: the boundary can be interpolated on them."""
    p, c = level
    n = data.draw(st.integers(zero_failure_runs(p, c), 80))
    values = np.array(data.draw(st.lists(st.floats(0.0, 10.0), min_size=n, max_size=n)))
    thr = data.draw(st.floats(0.0, 10.0))
    v = judge(values, op, thr, p, c)
    assert (v.verdict == "pass") == bool(meets(np.array([v.bound_value]), op, thr)[0])
    assert (v.verdict != "fail") == bool(meets(np.array([v.optimistic_value]), op, thr)[0])


def test_limit_crossing_closed_forms():
    lin = limit_along([0.0, 1.0, 2.0, 3.0], [True, True, False, False], [3.0, 1.0, -1.0, -3.0],
                      log=False)
    assert lin["kind"] == "upper" and lin["limit"] == pytest.approx(1.5)
    assert lin["bracket"] == [1.0, 2.0]
    lg = limit_along([1.0, 10.0, 100.0], [True, False, False], [1.0, -1.0, -3.0], log=True)
    assert lg["limit"] == pytest.approx(math.sqrt(10.0))      # midway on the log axis
    low = limit_along([1.0, 2.0, 3.0], [False, True, True], [-3.0, 1.0, 2.0], log=False)
    assert low["kind"] == "lower" and low["limit"] == pytest.approx(1.75)
    assert limit_along([1.0, 2.0], [False, False], [-1.0, -1.0], False)["kind"] == "none"
    assert limit_along([1.0, 2.0], [True, True], [1.0, 1.0], False)["kind"] == "all"
    several = limit_along([1, 2, 3, 4, 5], [True, False, True, False, True],
                          [1, -1, 1, -1, 1], False)
    assert several["kind"] == "several" and len(several["intervals"]) == 3
    # a non-passing neighbour whose margin is not negative (too few runs): the limit stays at
    # the last passing value, never beyond it
    undecided = limit_along([1.0, 2.0], [True, False], [1.0, 0.5], False)
    assert undecided["limit"] == 1.0


@settings(max_examples=100, deadline=None)
@given(data=st.data())
def test_every_grid_value_inside_the_feasible_intervals_meets(data):
    n = data.draw(st.integers(2, 12))
    b = sorted(data.draw(st.lists(st.floats(1e-3, 1e3), min_size=n, max_size=n, unique=True)))
    ok = data.draw(st.lists(st.booleans(), min_size=n, max_size=n))
    margins = [data.draw(st.floats(1e-6, 10.0)) if g else -data.draw(st.floats(0.0, 10.0))
               for g in ok]
    out = limit_along(b, ok, margins, log=data.draw(st.booleans()))
    for x, good in zip(b, ok, strict=True):
        inside = any(lo <= x <= hi for lo, hi in out["intervals"])
        assert inside == good


@pytest.fixture(scope="module")
def plan(tmp_path_factory):
    proj = trade_project(tmp_path_factory.mktemp("analysis") / "proj")
    return load_trade("gyro-vs-latency", proj, max_points=16)


def _results(plan, f) -> list[PointResult]:
    out = []
    for p in plan.points:
        fac = plan.factors_of(p)
        v = f(fac)
        out.append(PointResult(index=p.index, factors=fac, value=v, unit="mas",
                               verdict="pass" if v < 30.0 else "fail", bound_value=v,
                               optimistic_value=v))
    return out


def test_grid_sensitivity_of_additive_and_interaction_functions(plan):
    arws = sorted({p.values[0] for p in plan.points})
    lats = sorted({p.values[1] for p in plan.points})
    a = {x: float(i) for i, x in enumerate(arws)}
    b = {x: 2.0 * (i % 2) for i, x in enumerate(lats)}
    res = grid_sensitivity(plan, _results(plan, lambda f: a[f["arw"]] + b[f["latency"]]))
    va, vb = np.var(list(a.values())), np.var(list(b.values()))
    s = res["indices"]
    assert s["arw"]["S1"] == pytest.approx(va / (va + vb))
    assert s["latency"]["S1"] == pytest.approx(vb / (va + vb))
    assert s["arw"]["ST"] == pytest.approx(s["arw"]["S1"])      # no interaction
    ma, mb = np.mean(list(a.values())), np.mean(list(b.values()))
    res = grid_sensitivity(plan, _results(plan, lambda f: (a[f["arw"]] - ma)
                                          * (b[f["latency"]] - mb)))
    assert res["indices"]["arw"]["S1"] == pytest.approx(0.0, abs=1e-12)
    assert res["indices"]["arw"]["ST"] == pytest.approx(1.0)


def test_boundary_and_cheapest_on_a_known_surface(plan):
    # value = 1.2e4 arw sqrt(latency / 0.02) mas: met for arw < 2.5e-3 sqrt(0.02 / latency)
    def surface(f):
        return 1.2e4 * f["arw"] * math.sqrt(f["latency"] / 0.02)

    results = _results(plan, surface)
    link = plan.case.links[0]
    by = {b["factor"]: b for b in boundaries(plan, results, link)}
    for row in by["arw"]["rows"]:
        lat = row["at"]["latency"]
        members = sorted((r for r in results if r.factors["latency"] == lat),
                         key=lambda r: r.factors["arw"])
        assert row["kind"] == "upper"
        lo, hi = row["bracket"]
        assert lo < row["limit"] <= hi
        assert all(r.verdict == "pass" for r in members if r.factors["arw"] <= row["limit"])
        assert all(r.verdict != "pass" for r in members if r.factors["arw"] > row["limit"])
    best = cheapest(plan, results)
    costs = {r.index: 0.002 / r.factors["arw"] + 0.06 / r.factors["latency"] for r in results
             if r.verdict == "pass"}
    assert best["index"] == min(costs, key=costs.get)
    assert best["cost"] == pytest.approx(min(costs.values()))


def test_sampled_sensitivity_with_salib(tmp_path):
    proj = trade_project(tmp_path / "proj")
    write_trade(proj, "lhs", """
        title: lhs
        base: {case: VC-FGS-010-01}
        design: lhs
        samples: 200
        factors:
          - path: sensors.gyro.arw_deg_per_sqrt_h
            name: arw
            distribution: {kind: log-uniform, min: 1.0e-4, max: 1.0e-2}
          - path: sensors.fsc.latency_s
            name: latency
            distribution: {kind: uniform, min: 0.02, max: 0.1}
        """)
    plan = load_trade("lhs", proj)
    res = sampled_sensitivity(plan, _results(plan, lambda f: math.log10(f["arw"])))
    assert res["method"] == "rbd-fast"
    assert res["indices"]["arw"]["S1"] > 0.85
    assert abs(res["indices"]["latency"]["S1"]) < 0.15


@pytest.mark.parametrize("name, points, figure", [
    ("gyro-vs-latency", 16, "map.png"), ("fsc-rate", 12, "curve.png"),
    ("fsm-bandwidth-vs-controller", 12, "curve.png")])
def test_results_document_and_figure_kind(tmp_path, name, points, figure):
    from fgs_verify.trade.figures import trade_figures
    from fgs_verify.trade.results import build_trade_results, trade_csv

    proj = trade_project(tmp_path / "proj")
    plan = load_trade(name, proj, max_points=points)
    fake = [dataclasses.replace(r, run_values=(r.value, 1.1 * r.value, 0.9 * r.value))
            for r in _results(plan, lambda f: 10.0 + 100.0 * sum(
                v for v in f.values() if isinstance(v, float)))]
    doc = build_trade_results(plan, fake, options={})
    assert [p["factors"] for p in doc["points"]] == [r.factors for r in fake]
    assert doc["feasible"] == [r.index for r in fake if r.verdict == "pass"]
    assert len(trade_csv(doc).splitlines()) == len(fake) + 1
    figs = trade_figures(doc)
    assert list(figs) == [figure] and figs[figure][:4] == b"\x89PNG"
