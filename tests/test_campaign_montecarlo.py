"""``fgs-verify simulate --runs N``: each run equals the single-run command with that seed,
on every executor, and the summary is the statistics of those runs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fgs_verify.cli import main

from verify_builders import REPO as REPO_ROOT

ARGS = ["--project", str(REPO_ROOT), "simulate", "--model", "superbit", "--controller", "pid",
        "--sensors", "fsc", "--duration", "3", "--settle", "1", "--json"]


def simulate(capsys, *extra: str) -> dict:
    capsys.readouterr()
    assert main([*ARGS, *extra]) == 0
    return json.loads(capsys.readouterr().out)


def test_monte_carlo_runs_equal_single_runs_and_summarise_them(capsys):
    mc = simulate(capsys, "--seed", "5", "--runs", "3")
    assert [r["seed"] for r in mc["runs"]] == [5, 6, 7] and mc["seeds"] == [5, 6, 7]
    for r in mc["runs"]:
        single = simulate(capsys, "--seed", str(r["seed"]))
        assert r["metrics"] == single["metrics"]                 # bit for bit
    v = np.array([r["metrics"]["residual_std_mas_y"] for r in mc["runs"]])
    s = mc["summary"]["residual_std_mas_y"]
    assert s["mean"] == pytest.approx(v.mean()) and s["std"] == pytest.approx(v.std(ddof=1))
    assert s["min"] == v.min() and s["max"] == v.max()
    assert s["min"] <= s["p95"] <= s["max"]


def test_monte_carlo_is_the_same_on_two_processes(capsys):
    serial = simulate(capsys, "--runs", "6")
    pooled = simulate(capsys, "--runs", "6", "--jobs", "2")
    assert pooled.pop("executor") == "processes" and serial.pop("executor") == "serial"
    assert pooled == serial


def test_monte_carlo_text_table_and_bad_options(capsys):
    capsys.readouterr()
    assert main([a for a in ARGS if a != "--json"] + ["--runs", "3"]) == 0
    out = capsys.readouterr().out
    assert "Monte Carlo: 3 runs, seeds 1..3" in out and "over 3 runs" in out
    assert len([ln for ln in out.splitlines() if ln.split()[:1] in (["1"], ["2"], ["3"])]) == 3
    assert main([*ARGS, "--runs", "0"]) == 2
    assert main([*ARGS, "--runs", "2", "--plot", "figs"]) == 2
    assert "--plot and --save show one run" in capsys.readouterr().err
