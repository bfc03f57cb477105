"""Issue 21: identification against independent oracles, bad records, new telemetry kinds."""

from __future__ import annotations

import json
import math

import control
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fgs_verify.cli import main
from fgs_verify.disturbance.telemetry import read_telemetry, write_telemetry
from fgs_verify.disturbance.telemetry_model import SensorSeries, Telemetry
from fgs_verify.identify.fsm import fit_fsm, fsm_parameters, simulate
from fgs_verify.identify.gyro import allan_points, avar_model, fit_allan
from fgs_verify.plant.fsm import state_space_matrices
from fgs_verify.spec import load_model

TRUTH = dict(wx=1000.0, wy=900.0, zx=0.6, zy=0.75, ax=-0.03, ay=0.02)


def _control_record(seed: int, rate_hz=5000.0, duration_s=1.0, delay_samples=1,
                    noise_rad=2e-6):
    """Bench data made by python-control (c2d ZOH, forced_response), independent of
    fgs_verify's discretisation; the delay is whole samples of command."""
    rng = np.random.default_rng(seed)
    n = int(duration_s * rate_hz) + 1
    t = np.arange(n) / rate_hz
    u = np.zeros((n, 2))
    for ax in range(2):
        k = int(rng.integers(20, 100))
        while k < n:
            d = int(rng.integers(100, 300))
            u[k:k + d, ax] = rng.uniform(-5e-4, 5e-4)
            k += d
    a, b, _ = state_space_matrices((TRUTH["zx"], TRUTH["zy"]), (TRUTH["wx"], TRUTH["wy"]),
                                   (TRUTH["ax"], TRUTH["ay"]), (1.0, 1.0))
    c = np.array([[1.0, 0, 0, 0], [0, 0, 1.0, 0]])
    sysd = control.c2d(control.ss(a, b, c, np.zeros((2, 2))), 1.0 / rate_hz, method="zoh")
    ud = np.vstack([np.zeros((delay_samples, 2)), u[:n - delay_samples]])
    y = control.forced_response(sysd, T=t, U=ud.T).outputs.T
    return t, u, y + noise_rad * rng.standard_normal(y.shape), delay_samples / rate_hz


@pytest.fixture(scope="module")
def base():
    return load_model("superbit").spec


def test_fsm_fit_recovers_python_control_truth_and_reproduces_it(base):
    t, u, y, delay = _control_record(0)
    fit = fit_fsm("bench.csv", t, u, t, y, base.fsm)
    got = dict(zip(("wx", "wy", "zx", "zy", "ax", "ay", "d"), fit.p, strict=True))
    params = {p.path: p for p in fsm_parameters(fit)}
    for key, path in (("wx", "fsm.natural_frequency_rad_s.x"), ("zy", "fsm.damping_ratio.y"),
                      ("ax", "fsm.cross_coupling.x")):
        lo, hi = params[path].interval
        assert lo - 1e-9 <= TRUTH[key] <= hi, (path, TRUTH[key], lo, hi)
    assert abs(got["d"] - delay) < 0.1 / 5000.0
    assert min(fit.fit_percent) > 95.0
    # the identified model, simulated by python-control, reproduces fgs_verify's prediction
    a, b, _ = state_space_matrices((got["zx"], got["zy"]), (got["wx"], got["wy"]),
                                   (got["ax"], got["ay"]), (1.0, 1.0))
    c = np.array([[1.0, 0, 0, 0], [0, 0, 1.0, 0]])
    sysd = control.c2d(control.ss(a, b, c, np.zeros((2, 2))), 1.0 / 5000.0, method="zoh")
    p_int = np.array([*fit.p[:6], 1.0 / 5000.0])        # whole-sample delay for the oracle
    ud = np.vstack([np.zeros((1, 2)), u[:-1]])
    ref = control.forced_response(sysd, T=t, U=ud.T).outputs.T
    assert np.max(np.abs(simulate(p_int, u, 1.0 / 5000.0) - ref)) < 1e-9


@pytest.mark.slow
def test_fsm_intervals_cover_the_truth_at_their_stated_level(base):
    hits, total = 0, 0
    for seed in range(12):
        t, u, y, delay = _control_record(100 + seed, duration_s=0.6)
        fit = fit_fsm("bench.csv", t, u, t, y, base.fsm)
        truth = [TRUTH[k] for k in ("wx", "wy", "zx", "zy", "ax", "ay")] + [delay]
        for p, v in zip(fsm_parameters(fit), truth, strict=True):
            hits += p.interval[0] <= v <= p.interval[1]
            total += 1
    # 95 % nominal over 84 intervals: >= 85 % is well inside the binomial scatter
    assert hits / total >= 0.85, hits / total


@pytest.mark.slow
def test_allan_closed_form_matches_allantools_on_white_plus_gauss_markov():
    rng = np.random.default_rng(3)
    rate, n = 100.0, 400_000
    arw, sb, tc = 0.1, 0.05, 20.0
    phi = math.exp(-1.0 / (rate * tc))
    e = rng.standard_normal((n, 2))
    g = np.empty((n, 2))
    g[0] = sb * rng.standard_normal(2)
    drive = sb * math.sqrt(1 - phi * phi) * rng.standard_normal((n, 2))
    for k in range(1, n):
        g[k] = phi * g[k - 1] + drive[k]
    y = arw * math.sqrt(rate) * e + g
    t = np.arange(n) / rate
    pts = allan_points(t, y)
    tau, avar, edf = pts.tau_s, pts.avar, pts.edf
    model = avar_model(tau, arw, sb, tc, 0.0)
    rel = np.abs(avar / model - 1.0)
    tol = 4.0 * np.sqrt(2.0 / edf) + 0.02     # 4 sigma of each point + sampling detail
    assert np.all(rel[tau < 200] < tol[tau < 200])
    # the block-mean Allan points are allantools.oadev of the full-rate record at those taus
    import allantools

    m0 = round(pts.h_s * rate)
    k = n // m0 * m0
    for i in range(2):
        ref = allantools.oadev(y[:k, i], rate=rate, data_type="freq", taus=tau[:3])[1] ** 2
        y_avar = allantools.oadev(y[:k, i].reshape(-1, m0).mean(1),
                                  rate=rate / m0, data_type="freq", taus=tau[:3])[1] ** 2
        # stride m0 instead of 1: the same expectation, within the points' scatter
        assert np.all(np.abs(y_avar / ref - 1) < 3 * np.sqrt(2 / edf[:3]))
    fit = fit_allan(t, y)
    _n_fit, sb_fit, tc_fit, _ = fit.values
    for v, (lo, hi) in zip((arw, sb, tc), fit.intervals, strict=False):
        assert lo <= v <= hi
    assert abs(sb_fit / sb - 1) < 0.3 and abs(tc_fit / tc - 1) < 0.5


@pytest.mark.slow
def test_bootstrap_records_have_the_closed_form_allan_variance_and_allantools_points():
    """The bootstrap's exact block-mean simulation of white + OU + random walk averages to
    the closed-form AVAR, and its vectorised overlapping AVAR is allantools.oadev's."""
    import allantools

    from fgs_verify.identify.gyro import cluster_sizes
    from fgs_verify.identify.gyro_boot import oavar_of_block_means, simulate_block_means

    rng = np.random.default_rng(11)
    vals, h, nb = (0.12, 0.01, 30.0, 0.002), 0.1, 20000
    ms = cluster_sizes(nb)
    y = simulate_block_means(vals, h, nb, rng, 200)
    av = oavar_of_block_means(y, h, ms)
    ref = np.mean([allantools.oadev(y[3, :, i], rate=1 / h, data_type="freq",
                                    taus=ms * h)[1] ** 2 for i in range(2)], axis=0)
    np.testing.assert_allclose(av[3], ref, rtol=1e-10)
    mean = av.mean(axis=0)
    model = avar_model(ms * h, *vals)
    edf = 2.0 * np.maximum(nb / ms - 1.0, 1.0) * 200
    assert np.all(np.abs(mean / model - 1) < 4 * np.sqrt(2 / edf) + 0.005)


def _write(tmp_path, name, sensors, synthetic=True):
    tel = Telemetry(sensors=tuple(sensors), pixel_scale_arcsec_per_px=0.17, synthetic=synthetic,
                    metadata={})
    p = tmp_path / name
    write_telemetry(tel, p)
    return p


@pytest.mark.parametrize("case", ["empty", "nan_only", "one_sample", "wrong_kinds",
                                  "constant", "short_fsm"])
def test_bad_records_exit_2_located_and_write_nothing(tmp_path, capsys, case):
    t = np.arange(300) / 5000.0
    if case == "empty":
        p = tmp_path / "rec.csv"
        p.write_text("")
    elif case == "nan_only":
        p = tmp_path / "rec.csv"
        p.write_text("# fgs-verify telemetry v1\n# synthetic: true\n"
                     "# sensor CMD: kind=fsm_command, unit=urad\nsensor,t_s,x,y\n"
                     "CMD,0.0,nan,nan\nCMD,0.1,nan,nan\n")
    elif case == "one_sample":
        p = tmp_path / "rec.csv"
        p.write_text("# fgs-verify telemetry v1\n# synthetic: true\n"
                     "# sensor CMD: kind=fsm_command, unit=urad\nsensor,t_s,x,y\nCMD,0.0,1,2\n")
    elif case == "wrong_kinds":
        p = _write(tmp_path, "rec.npz", [SensorSeries("CMD", "fsm_command", t,
                                                      np.ones((300, 2)) * t[:, None])])
    elif case == "constant":
        p = _write(tmp_path, "rec.npz", [SensorSeries("G", "gyro", np.arange(5000) / 300.0,
                                                      np.zeros((5000, 2)))])
    else:
        p = _write(tmp_path, "rec.npz", [SensorSeries("CMD", "fsm_command", t[:50],
                                                      np.ones((50, 2)) * t[:50, None]),
                                         SensorSeries("ANG", "fsm_angle", t[:50],
                                                      np.ones((50, 2)) * t[:50, None])])
    out = tmp_path / "m.yaml"
    code = main(["identify", "--base", "superbit", "--out", str(out), str(p)])
    err = capsys.readouterr().err
    assert code == 2
    assert str(p) in err and "Traceback" not in err
    assert not out.exists()


@settings(max_examples=25, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(["fsm_command", "fsm_angle"]),
       unit=st.sampled_from(["rad", "mrad", "urad"]),
       values=st.lists(st.floats(min_value=-0.9, max_value=0.9, allow_nan=False), min_size=4,
                       max_size=40),
       suffix=st.sampled_from([".csv", ".npz"]))
def test_fsm_kinds_round_trip_in_any_unit(tmp_path, kind, unit, values, suffix):
    from fgs_verify.disturbance.telemetry_model import FSM_UNITS

    n = len(values) // 2 * 2
    xy = np.array(values[:n]).reshape(-1, 2)
    t = np.arange(xy.shape[0]) * 0.001
    raw = xy / FSM_UNITS[unit]
    p = tmp_path / f"f{suffix}"
    if suffix == ".csv":
        lines = ["# fgs-verify telemetry v1", "# synthetic: true",
                 f"# sensor S: kind={kind}, unit={unit}", "sensor,t_s,x,y"]
        lines += [f"S,{float(a)!r},{float(b)!r},{float(c)!r}"
                  for a, (b, c) in zip(t, raw, strict=True)]
        p.write_text("\n".join(lines) + "\n")
    else:
        np.savez(p, format=np.array("fgs-verify telemetry v1"), header_json=np.array(json.dumps(
            {"synthetic": True, "sensors": [{"name": "S", "kind": kind, "unit": unit}]})),
                 **{"S.t_s": t, "S.xy": raw})
    s = read_telemetry(p).telemetry.sensor("S")
    assert s.kind == kind and s.unit == "rad"
    np.testing.assert_allclose(s.xy, xy, rtol=1e-12, atol=1e-18)


def test_fsm_angle_beyond_one_rad_is_located(tmp_path):
    p = tmp_path / "f.csv"
    p.write_text("# fgs-verify telemetry v1\n# synthetic: true\n"
                 "# sensor S: kind=fsm_angle, unit=mrad\nsensor,t_s,x,y\nS,0,1,2\nS,1,2000,0\n")
    from fgs_verify.errors import TelemetryError

    with pytest.raises(TelemetryError, match=r"f.csv:6: column 'x'"):
        read_telemetry(p)


@pytest.fixture(scope="module")
def too_many_samples(tmp_path_factory):
    """An NPZ gyro record of MAX_SAMPLES + 1 samples (int8 zeros, compressed: ~60 kB on
    disk, 30 MB expanded; the sample limit is checked before anything else)."""
    from fgs_verify.disturbance.telemetry_model import MAX_SAMPLES

    n = MAX_SAMPLES + 1
    p = tmp_path_factory.mktemp("big") / "huge.npz"
    np.savez_compressed(p, format=np.array("fgs-verify telemetry v1"), header_json=np.array(
        json.dumps({"synthetic": True, "sensors": [{"name": "G", "kind": "gyro",
                                                    "unit": "arcsec/s"}]})),
        **{"G.t_s": np.zeros(n, dtype=np.int8), "G.xy": np.zeros((n, 2), dtype=np.int8)})
    return p, n


@pytest.mark.parametrize("command", ["identify", "model validate"])
def test_a_record_above_the_sample_limit_exits_2_located_writing_nothing(
        too_many_samples, tmp_path, monkeypatch, capsys, command):
    p, n = too_many_samples
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "m.yaml"
    argv = (["identify", "--base", "superbit", "--out", str(out), str(p)]
            if command == "identify" else ["model", "validate", "superbit", "--data", str(p)])
    code = main(argv)
    cap = capsys.readouterr()
    assert code == 2
    assert str(p) in cap.err and f"{n} samples" in cap.err and "limit" in cap.err
    assert "Traceback" not in cap.err and cap.out == ""
    assert list(tmp_path.iterdir()) == []


def test_a_record_marked_for_validation_is_held_out_of_identification(tmp_path, capsys):
    t = np.arange(300) / 5000.0
    cmd = SensorSeries("CMD", "fsm_command", t, np.ones((300, 2)) * t[:, None])
    tel = Telemetry(sensors=(cmd,),
                    pixel_scale_arcsec_per_px=None, synthetic=True, metadata={"use": "validation"})
    p = tmp_path / "val.npz"
    write_telemetry(tel, p)
    out = tmp_path / "m.yaml"
    code = main(["identify", "--base", "superbit", "--out", str(out), str(p)])
    err = capsys.readouterr().err
    assert code == 2 and "held out for validation" in err and str(p) in err
    assert not out.exists()


def test_without_the_identify_extra_identify_names_the_install_command(tmp_path, monkeypatch,
                                                                       capsys):
    """allantools / statsmodels are the optional ``identify`` extra: missing, the command
    exits 2 with the one-line install hint and writes nothing."""
    import sys

    from fgs_verify.identify.result import INSTALL_HINT

    data = tmp_path / "data"
    assert main(["identify", "--base", "superbit", "--example-data", str(data)]) == 0
    monkeypatch.setitem(sys.modules, "allantools", None)   # import allantools -> ImportError
    out = tmp_path / "m.yaml"
    capsys.readouterr()
    code = main(["identify", "--base", "superbit", "--out", str(out),
                 str(data / "gyro_static.npz")])
    err = capsys.readouterr().err
    assert code == 2 and INSTALL_HINT in err and "allantools" in err
    assert "Traceback" not in err and not out.exists()
