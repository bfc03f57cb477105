"""Trades end to end on short simulations: a point reproduces ``simulate --set`` bit for bit,
the residual follows the physics of the gyro-propagated estimate, the boundary is honest and
moves the right way, the outputs are written as a set, stale results are told apart."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fgs_verify.cli import main
from fgs_verify.trade.plan import load_trade
from fgs_verify.trade.report import load_trade_results
from fgs_verify.trade.run import run_trade

from trade_project import set_threshold, trade_project, write_trade
import itertools

DURATION_S, SETTLE_S = 40.0, 10.0
MAS_PER_SQRT_S_PER_DEG_PER_SQRT_H = 3600.0 / 60.0 * 1000.0   # deg/sqrt(h) -> mas/sqrt(s)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """The shipped gyro-vs-latency trade, thinned to 3 x 3 points of 4 runs, on a 40 s case."""
    proj = trade_project(tmp_path_factory.mktemp("small") / "proj", duration_s=DURATION_S,
                         settle_s=SETTLE_S)
    out = proj / "reports" / "trades" / "gyro-vs-latency"
    code = main(["--project", str(proj), "trade", "run", "gyro-vs-latency", "--points", "9",
                 "--runs", "4", "--no-cache"])
    return proj, out, code


def test_outputs_are_written_as_a_set(small):
    _proj, out, code = small
    assert code == 0
    assert sorted(p.name for p in out.iterdir()) == ["map.png", "trade.csv", "trade.json"]
    doc = json.loads((out / "trade.json").read_text())
    assert len(doc["points"]) == 9 and doc["figures"] == ["map.png"]
    assert (out / "map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = (out / "trade.csv").read_text().splitlines()
    assert len(rows) == 10 and rows[0].startswith("index,arw,latency,value_mas")
    for p in doc["points"]:
        assert p["runs"] == 4 and p["seeds"] == [1000, 1001, 1002, 1003]
        assert p["unit"] == "mas" and p["verdict"] in ("fail", "inconclusive")  # 4 < 45 runs
        assert 0.0 <= p["fraction_lower"] <= p["fraction"] <= p["fraction_upper"] <= 1.0
    assert doc["provenance"]["options"]["runs"] == 4
    assert set(doc["provenance"]["digests"]) == {"trade", "case", "model", "requirements"}


def test_points_inconclusive_for_want_of_runs_are_undecided_not_unmet(small):
    _proj, out, _ = small
    doc = json.loads((out / "trade.json").read_text())
    verdicts = [p["verdict"] for p in doc["points"]]
    open_points = verdicts.count("inconclusive")
    assert open_points >= 1 and doc["verdict_rule"]["runs_needed"] == 45
    answer = doc["answer"]
    assert "not met at any" not in answer
    assert f"undecided at {open_points} of the 9 points: 4 runs < 45 needed" in answer
    assert "--runs 45" in answer
    assert f"{verdicts.count('fail')} of the 9 points fail" in answer


def test_a_point_reproduces_simulate_with_set_bit_for_bit(small, capsys):
    proj, out, _ = small
    doc = json.loads((out / "trade.json").read_text())
    p = doc["points"][4]
    for k, seed in ((0, 1000), (3, 1003)):
        argv = ["--project", str(proj), "simulate", "--model", "gigabit", "--controller", "lqr",
                "--sensors", "fsc+gyro", "--duration", str(DURATION_S), "--settle",
                str(SETTLE_S), "--seed", str(seed), "--json",
                "--set", f"sensors.gyro.arw_deg_per_sqrt_h={p['factors']['arw']!r}",
                "--set", f"sensors.fsc.latency_s={p['factors']['latency']!r}"]
        assert main(argv) == 0
        sim = json.loads(capsys.readouterr().out)
        assert p["run_values"][k] == max(sim["residual_std_mas"].values())


def test_residual_grows_with_arw_and_latency(small):
    _, out, _ = small
    doc = json.loads((out / "trade.json").read_text())
    mean = {(p["factors"]["arw"], p["factors"]["latency"]): np.mean(p["run_values"])
            for p in doc["points"]}
    arws = sorted({a for a, _ in mean})
    lats = sorted({t for _, t in mean})
    for t in lats:
        assert all(mean[(a, t)] < mean[(b, t)] for a, b in itertools.pairwise(arws))
    for a in arws:
        assert all(mean[(a, t)] < mean[(a, u)] for t, u in itertools.pairwise(lats))


def test_stale_results_are_labelled_by_content(small, tmp_path):
    import shutil

    proj = tmp_path / "copy"
    shutil.copytree(small[0], proj)
    model = proj / "models" / "gigabit.yaml"
    [res] = load_trade_results(proj)
    assert not res["stale"] and res["quick_look"] and res["figures"][0]["png"][:4] == b"\x89PNG"
    model.write_text("# a comment changes no content\n" + model.read_text())
    assert not load_trade_results(proj)[0]["stale"]
    model.write_text(model.read_text().replace("rate_hz: 300.0", "rate_hz: 250.0"))
    [res] = load_trade_results(proj)
    assert res["stale"] and res["stale_reasons"] == ["the model changed since it ran"]
    model.write_text(model.read_text().replace("rate_hz: 250.0", "rate_hz: 300.0"))
    assert not load_trade_results(proj)[0]["stale"]
    set_threshold(proj, "25 mas")
    assert load_trade_results(proj)[0]["stale_reasons"] == [
        "requirement GB-FGS-010 changed since it ran"]


def test_residual_follows_the_gyro_random_walk_over_the_delay(tmp_path):
    """Where the gyro-propagated estimate dominates, the added variance is the angle random
    walk over the measurement's age: r^2 - r0^2 = N^2 (latency + exposure/2 + T/2), T the
    mean frame period (r0: the same seeds with a perfect gyro). Stated tolerance 20 %."""
    proj = trade_project(tmp_path / "proj", duration_s=DURATION_S, settle_s=SETTLE_S)
    write_trade(proj, "scaling", """
        title: ARW x latency scaling
        base: {case: VC-FGS-010-01}
        monte_carlo: {runs: 4}
        factors:
          - {path: sensors.gyro.arw_deg_per_sqrt_h, name: arw, values: [0.0, 2.0e-3, 3.0e-3]}
          - {path: sensors.fsc.latency_s, name: latency, values: [0.02, 0.1]}
        """)
    plan = load_trade("scaling", proj)
    fsc = plan.model.spec.sensors.fsc
    doc, _ = run_trade(plan, early=False)
    runs = {(p["factors"]["arw"], p["factors"]["latency"]): np.array(p["run_values"])
            for p in doc["points"]}
    for lat in (0.02, 0.1):
        tau = lat + fsc.exposure_s / 2 + 0.5 / fsc.mean_rate_hz
        for arw in (2e-3, 3e-3):
            n = arw * MAS_PER_SQRT_S_PER_DEG_PER_SQRT_H
            excess = np.mean(runs[(arw, lat)] ** 2 - runs[(0.0, lat)] ** 2)
            assert excess / (n * n * tau) == pytest.approx(1.0, rel=0.2), (arw, lat)
    # hence residual ~ ARW * sqrt(delay) there: the 3e-3 / 2e-3 ratio of the added parts
    r = {k: math.sqrt(np.mean(v ** 2 - runs[(0.0, k[1])] ** 2)) for k, v in runs.items()
         if k[0] > 0}
    assert r[(3e-3, 0.02)] / r[(2e-3, 0.02)] == pytest.approx(1.5, rel=0.1)


def test_boundary_is_honest_and_moves_with_the_threshold(tmp_path, capsys):
    """Every point on the feasible side passes; a tighter threshold moves the limit to lower
    ARW and keeps a subset of the feasible points; the second run re-simulates nothing."""
    proj = trade_project(tmp_path / "proj", duration_s=30.0, settle_s=10.0)
    write_trade(proj, "boundary", """
        title: boundary
        base: {case: VC-FGS-010-01}
        probability: 0.8
        confidence: 0.8
        factors:
          - path: sensors.gyro.arw_deg_per_sqrt_h
            name: arw
            range: {min: 3.0e-4, max: 3.0e-3, count: 5, spacing: log}
          - {path: sensors.fsc.latency_s, name: latency, values: [0.02, 0.1]}
        """)
    docs = {}
    for thr in ("30 mas", "20 mas"):
        set_threshold(proj, thr)
        assert main(["--project", str(proj), "trade", "run", "boundary"]) == 0
        docs[thr] = json.loads((proj / "reports/trades/boundary/trade.json").read_text())
        err = capsys.readouterr().err
    assert "0 to simulate" in err          # same runs, another threshold: all from the cache
    assert docs["30 mas"]["verdict_rule"]["runs_per_point"] == 8   # ln(0.2)/ln(0.8) -> 8
    limits = {}
    for thr, doc in docs.items():
        [arw_rows] = [b["rows"] for b in doc["boundary"] if b["factor"] == "arw"]
        for row in arw_rows:
            lat = row["at"]["latency"]
            assert row["kind"] == "upper", row
            limits[(thr, lat)] = row["limit"]
            for p in doc["points"]:
                if p["factors"]["latency"] == lat and p["factors"]["arw"] <= row["limit"]:
                    assert p["verdict"] == "pass"
                if p["factors"]["latency"] == lat and p["factors"]["arw"] > (
                        row["limit_optimistic"] or row["limit"]):
                    assert p["verdict"] != "pass"
    for lat in (0.02, 0.1):
        assert limits[("20 mas", lat)] < limits[("30 mas", lat)]
    assert set(docs["20 mas"]["feasible"]) < set(docs["30 mas"]["feasible"])
    assert limits[("30 mas", 0.1)] < limits[("30 mas", 0.02)]   # more latency, better gyro


def test_results_do_not_depend_on_the_executor(small, tmp_path):
    proj, out, _ = small
    other = tmp_path / "processes"
    assert main(["--project", str(proj), "trade", "run", "gyro-vs-latency", "--points", "9",
                 "--runs", "4", "--no-cache", "--executor", "processes", "--jobs", "2",
                 "--out", str(other)]) == 0
    serial = json.loads((out / "trade.json").read_text())
    pooled = json.loads((other / "trade.json").read_text())
    assert [p["run_values"] for p in pooled["points"]] == \
        [p["run_values"] for p in serial["points"]]
    assert pooled["boundary"] == serial["boundary"] and pooled["answer"] == serial["answer"]
