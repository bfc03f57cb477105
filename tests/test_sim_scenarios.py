"""Whole scenarios on the shipped models: the paper's MIL finding, saturation, determinism."""

from __future__ import annotations

import numpy as np
import pytest

from fgs_verify.errors import BuildError
from fgs_verify.api import simulate_batch
from fgs_verify.campaign.executors import ExecutorSpec
from fgs_verify.sim import Scenario, simulate_scenario
from fgs_verify.spec import load_model

PAPER_KEYS = {"residual_std_mas_x", "residual_std_mas_y", "residual_rms_mas_x",
              "residual_rms_mas_y", "residual_p2v_mas_x", "residual_p2v_mas_y",
              "input_std_mas_x", "input_std_mas_y", "max_command_mrad_x", "max_command_mrad_y",
              "saturated_fraction", "exposure_window_s", "field_rotation_std_arcsec"}


@pytest.fixture(scope="module")
def superbit():
    return load_model("superbit")


@pytest.fixture(scope="module")
def ideal_runs(superbit):
    return {c: simulate_scenario(superbit, controller=c, sensors="ideal", duration_s=310.0,
                                 seed=1, settle_s=10.0) for c in ("p", "pid", "lqr")}


def test_paper_ranking_with_ideal_sensors(ideal_runs):
    """SuperBIT, 300 s window, ideal sensors: LQR < PID < P per axis, LQR >= 95 % reduction,
    commands inside +-2 mrad (paper: 200/400 mas -> LQR 4/8, PID 20/29 mas)."""
    m = {c: r.metrics for c, r in ideal_runs.items()}
    for ax in "xy":
        key = f"residual_std_mas_{ax}"
        assert m["lqr"][key] < m["pid"][key] < m["p"][key]
        assert m["lqr"][key] <= 0.05 * m["lqr"][f"input_std_mas_{ax}"]
        for c in m:
            assert m[c][f"max_command_mrad_{ax}"] <= 2.0
            assert m[c]["saturated_fraction"] == 0.0
    assert m["lqr"]["exposure_window_s"] == pytest.approx(300.0, abs=1e-3)


def test_metrics_contract_and_signals(ideal_runs):
    r = ideal_runs["lqr"]
    assert PAPER_KEYS <= set(r.metrics)
    assert all(isinstance(v, float) for v in r.metrics.values())
    n = r.time_s.shape[0]
    assert n == 310_001 and r.time_s[-1] == pytest.approx(310.0)
    for name in ("residual_arcsec", "input_arcsec", "command_mrad", "estimate_arcsec"):
        assert r.signals[name].values.shape == (n, 2)
    res = r.signals["residual_arcsec"].values[10_000:]
    np.testing.assert_allclose(res.std(axis=0) * 1e3,
                               [r.metrics["residual_std_mas_x"], r.metrics["residual_std_mas_y"]],
                               rtol=1e-9)
    np.testing.assert_allclose(np.sqrt(np.mean(res**2, axis=0)) * 1e3,
                               [r.metrics["residual_rms_mas_x"], r.metrics["residual_rms_mas_y"]],
                               rtol=1e-9)
    np.testing.assert_allclose(np.ptp(res, axis=0) * 1e3,
                               [r.metrics["residual_p2v_mas_x"], r.metrics["residual_p2v_mas_y"]],
                               rtol=1e-12)
    u = np.abs(r.signals["command_mrad"].values).max(axis=0)
    np.testing.assert_allclose(u, [r.metrics["max_command_mrad_x"],
                                   r.metrics["max_command_mrad_y"]], rtol=1e-12)
    assert any("sign typo" in w for w in r.warnings)


@pytest.mark.parametrize("sensors", ["fsc", "fsc+gyro"])
def test_realistic_sensors_run_and_are_worse_than_ideal(superbit, ideal_runs, sensors):
    r = simulate_scenario(superbit, controller="lqr", sensors=sensors, duration_s=60.0, seed=1)
    assert r.metrics["fsc_frames_used"] > 500
    assert 0 < r.metrics["residual_std_mas_y"] < r.metrics["input_std_mas_y"]
    assert r.metrics["residual_std_mas_y"] > ideal_runs["lqr"].metrics["residual_std_mas_y"]


def test_saturation_is_enforced_and_counted(superbit):
    spec = superbit.spec
    tight = spec.model_copy(update={"fsm": spec.fsm.model_copy(update={"range_mrad": 0.02})})
    r = simulate_scenario(tight, controller="pid", sensors="ideal", duration_s=60.0, seed=3)
    assert 0.0 < r.metrics["saturated_fraction"] <= 1.0
    assert np.max(np.abs(r.signals["command_mrad"].values)) <= 0.02 + 1e-15
    assert r.metrics["max_command_mrad_y"] == pytest.approx(0.02)


def test_same_seed_bit_identical_whatever_the_workers(superbit):
    kw = dict(controller="lqr", sensors="fsc+gyro", duration_s=20.0)
    one = simulate_batch(superbit, Scenario(**kw), [4, 5, 6])
    two = simulate_batch(superbit, Scenario(**kw), [4, 5, 6],
                         executor=ExecutorSpec("processes", 2))
    again = simulate_scenario(superbit, seed=5, store_signals=False, **kw)
    assert [r.metrics for r in one] == [r.metrics for r in two]
    assert one[1].metrics == again.metrics
    assert one[0].metrics != one[1].metrics


def test_gigabit_model_runs(tmp_path):
    r = simulate_scenario(load_model("gigabit"), controller="lqr", sensors="ideal",
                          duration_s=30.0, seed=1, settle_s=5.0)
    assert r.metrics["residual_std_mas_x"] < r.metrics["input_std_mas_x"]


def test_bad_scenarios_are_build_errors(superbit):
    with pytest.raises(BuildError, match="unknown controller"):
        simulate_scenario(superbit, controller="lqg", sensors="ideal", duration_s=1.0, seed=1)
    with pytest.raises(BuildError, match="sensor mode"):
        simulate_scenario(superbit, controller="p", sensors="gyro", duration_s=1.0, seed=1)
    with pytest.raises(BuildError, match="settle_s"):
        simulate_scenario(superbit, controller="p", sensors="ideal", duration_s=5.0, seed=1,
                          settle_s=6.0)


def test_replayed_telemetry_drives_the_loop(superbit, tmp_path):
    from fgs_verify.disturbance.synthetic import synthesize_flight
    from fgs_verify.disturbance.telemetry import (
        read_telemetry,
        replay_focal_plane_arcsec,
        write_telemetry,
    )

    path = tmp_path / "flight.csv"
    write_telemetry(synthesize_flight(superbit.spec, duration_s=25.0, seed=2), path)
    r = simulate_scenario(superbit, controller="lqr", sensors="fsc+gyro", duration_s=20.0,
                          seed=1, disturbance=str(path), settle_s=5.0)
    expected = replay_focal_plane_arcsec(read_telemetry(path).telemetry, r.time_s)
    np.testing.assert_array_equal(r.signals["input_arcsec"].values, expected)
    assert np.isnan(r.metrics["field_rotation_std_arcsec"])
    assert r.metrics["residual_std_mas_y"] < r.metrics["input_std_mas_y"]


def test_elevation_changes_the_projected_jitter(superbit):
    kw = dict(controller="lqr", sensors="ideal", duration_s=30.0, seed=2, settle_s=5.0,
              store_signals=False)
    low = simulate_scenario(superbit, elevation_deg=20.0, **kw)
    high = simulate_scenario(superbit, elevation_deg=60.0, **kw)
    assert low.elevation_deg == 20.0 and high.elevation_deg == 60.0
    assert low.metrics["input_std_mas_y"] != high.metrics["input_std_mas_y"]
    # field rotation grows with elevation (yaw couples sin E into it, domain-notes §7.3)
    assert high.metrics["field_rotation_std_arcsec"] > low.metrics["field_rotation_std_arcsec"]


def test_fused_run_online_metrics_match_its_stored_signals(superbit):
    """fsc+gyro (segmented kernel): the online window statistics equal those of the stored
    residual, and storing the signals changes nothing."""
    kw = dict(controller="pid", sensors="fsc+gyro", duration_s=12.0, seed=8, settle_s=2.3)
    r = simulate_scenario(superbit, **kw)
    bare = simulate_scenario(superbit, store_signals=False, **kw)
    assert r.metrics == bare.metrics
    res = r.signals["residual_arcsec"].values[2300:]
    np.testing.assert_allclose(res.std(axis=0) * 1e3, [r.metrics["residual_std_mas_x"],
                               r.metrics["residual_std_mas_y"]], rtol=1e-9)
    np.testing.assert_allclose(np.ptp(res, axis=0) * 1e3, [r.metrics["residual_p2v_mas_x"],
                               r.metrics["residual_p2v_mas_y"]], rtol=1e-12)
    d = r.signals["input_arcsec"].values[2300:]
    np.testing.assert_allclose(d.std(axis=0) * 1e3, [r.metrics["input_std_mas_x"],
                               r.metrics["input_std_mas_y"]], rtol=1e-9)


@pytest.mark.parametrize("kwargs, match", [
    (dict(elevation_deg=95.0), "elevation_deg"),
    (dict(elevation_deg=float("nan")), "elevation_deg"),
    (dict(duration_s=1e9), "limit"),
])
def test_out_of_range_scenarios_are_build_errors(superbit, kwargs, match):
    base = dict(controller="p", sensors="ideal", duration_s=20.0, seed=1)
    with pytest.raises(BuildError, match=match):
        simulate_scenario(superbit, **{**base, **kwargs})
