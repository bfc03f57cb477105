"""Validation against FGS-on (closed-loop) telemetry.

The example record (``identify --example-data``: ``flight_on.npz``, synthetic, SuperBIT's
flight configuration: P control on FSC + gyro) comes from the built-in SuperBIT model at a
seed no validation run uses. The model it came from must validate; a model with the
jitter doubled must fail on the amplitude metrics (RMS, RPE, the lines' band) and not on the
line frequencies, which it did not change. Bad FGS-on records exit 2 located and write
nothing.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from fgs_verify.cli import main
from fgs_verify.disturbance.telemetry import read_telemetry, write_telemetry
from fgs_verify.validation.fgs_on import EXAMPLE_CONTROLLER, EXAMPLE_SENSORS


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    d = tmp_path_factory.mktemp("fgs_on")
    assert main(["identify", "--base", "superbit", "--example-data", str(d / "data"),
                 "--gyro-duration", "60"]) == 0
    return d / "data"


def _validate(capsys, data, *extra):
    code = main(["model", "validate", "superbit", "--data", str(data), "--runs", "6",
                 "--no-cache", "--json", *extra])
    out = capsys.readouterr().out
    return code, json.loads(out)


def test_the_example_record_is_synthetic_and_fgs_on(example):
    tel = read_telemetry(example / "flight_on.npz").telemetry
    assert tel.synthetic
    m = tel.metadata
    assert (m["fgs"], m["controller"], m["sensors"]) == ("on", EXAMPLE_CONTROLLER,
                                                          EXAMPLE_SENSORS)
    assert m["use"] == "validation"
    assert {s.kind for s in tel.sensors} == {"fsc", "gyro"}


@pytest.fixture(scope="module")
def verdicts(example):
    """(true model, jitter x2) validation JSON against the example FGS-on record."""
    import contextlib
    import io

    out = []
    for extra in ([], ["--set", "disturbance.target_rms_arcsec.x=0.4",
                       "--set", "disturbance.target_rms_arcsec.y=0.8"]):
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            code = main(["model", "validate", "superbit", "--data",
                         str(example / "flight_on.npz"), "--runs", "6", "--no-cache",
                         "--json", *extra])
        out.append((code, json.loads(buf.getvalue())))
    return out


def test_the_model_the_record_came_from_validates(verdicts):
    code, doc = verdicts[0]
    assert doc["configuration"]["fgs"] == "on"
    assert doc["configuration"]["controller"] == EXAMPLE_CONTROLLER
    assert doc["verdict"] == "pass" and code == 0
    names = {m["metric"] for m in doc["metrics"]}
    assert {"rms_x_arcsec", "rms_y_arcsec", "rpe_x_arcsec", "rpe_y_arcsec", "peak_x_hz",
            "band_0.2_0.8_hz_x_arcsec", "lag_s"} <= names
    for m in doc["metrics"]:
        assert m["error"] == pytest.approx(m["simulated"] - m["measured"])
        assert m["uncertainty"] > 0
        # the scatter over runs is real: the record is not one of the simulated seeds
        assert m["error"] != 0.0


def test_doubled_jitter_fails_on_the_amplitude_metrics_not_the_frequencies(verdicts):
    code, doc = verdicts[1]
    by = {m["metric"]: m for m in doc["metrics"]}
    assert doc["verdict"] == "fail" and code == 1
    for name in ("rms_x_arcsec", "rms_y_arcsec", "rpe_x_arcsec", "band_0.2_0.8_hz_y_arcsec"):
        assert by[name]["verdict"] == "fail", name
        assert by[name]["error"] > 0.5 * by[name]["measured"]      # about twice D
    assert by["peak_x_hz"]["verdict"] == "pass" and by["peak_y_hz"]["verdict"] == "pass"


def test_under_the_lqr_the_line_peaks_and_the_lag_are_not_compared(example, tmp_path, capsys):
    """Under the (noise-dominated) LQR loop the residual has no line and does not follow the
    FGS-off motion: those metrics are listed as not compared, with the reason."""
    from fgs_verify.spec import load_model
    from fgs_verify.validation.fgs_on import synthetic_fgs_on_record

    tel = synthetic_fgs_on_record(load_model("superbit").spec, duration_s=240.0, seed=2000,
                                  controller="lqr", sensors="fsc+gyro")
    p = tmp_path / "lqr_on.npz"
    write_telemetry(tel, p)
    code, doc = _validate(capsys, p, "--window", "60")
    skipped = doc["configuration"]["not_compared"]
    assert {"peak_x_hz", "peak_y_hz", "lag_s"} <= set(skipped)
    assert "median amplitude" in skipped["peak_x_hz"] and "correlation" in skipped["lag_s"]
    assert not {"peak_x_hz", "lag_s"} & {m["metric"] for m in doc["metrics"]}
    assert code in (0, 1)


def test_a_validation_case_with_an_fgs_on_record_runs_through_the_cache(example, tmp_path):
    from fgs_verify.campaign.cache import ResultCache
    from fgs_verify.validation.cases import load_validation_cases, run_validation_case

    proj = tmp_path / "proj"
    (proj / "validation").mkdir(parents=True)
    data = proj / "validation" / "flight_on.npz"
    data.write_bytes((example / "flight_on.npz").read_bytes())
    (proj / "validation" / "VAL-ON-001.yaml").write_text(
        "id: VAL-ON-001\ntitle: FGS-on record\nmethod: validation\nmodel: superbit\n"
        "data: flight_on.npz\nconfiguration: {window_s: 60.0}\nmonte_carlo: {runs: 3}\n")
    case = load_validation_cases(proj)[0]
    cache = ResultCache(tmp_path / "cache")
    entry = run_validation_case(case, proj, cache=cache)
    assert entry["configuration"]["fgs"] == "on"
    assert entry["configuration"]["controller"] == EXAMPLE_CONTROLLER   # from the metadata
    assert cache.info().entries == 3
    again = run_validation_case(case, proj, cache=cache)     # served by the run cache
    assert again["metrics"] == entry["metrics"]


def _on_record(tmp_path, name, meta, fsc=True):
    from fgs_verify.disturbance.telemetry_model import SensorSeries, Telemetry

    t = np.arange(3000) / 10.0
    xy = np.column_stack([np.sin(t), np.cos(t)])
    sensors = [SensorSeries("FSC", "fsc", t, xy)] if fsc else []
    sensors.append(SensorSeries("GYRO", "gyro", t, xy))
    p = tmp_path / name
    write_telemetry(Telemetry(sensors=tuple(sensors), pixel_scale_arcsec_per_px=0.17,
                              synthetic=True, metadata=meta), p)
    return p


@pytest.mark.parametrize("meta, field", [
    ({"fgs": "on"}, "meta controller"),
    ({"fgs": "on", "controller": "bang-bang"}, "meta controller"),
    ({"fgs": "on", "controller": "p", "sensors": "ideal"}, "meta sensors"),
    ({"fgs": "maybe"}, "meta fgs"),
    ({"fgs": "on", "controller": "p", "elevation_deg": "high"}, "meta elevation_deg"),
    ({"fgs": "on", "controller": "p", "elevation_deg": "95"}, "meta elevation_deg"),
])
def test_bad_fgs_on_records_exit_2_located_writing_nothing(tmp_path, monkeypatch, capsys,
                                                           meta, field):
    p = _on_record(tmp_path, "bad.npz", meta)
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    code = main(["model", "validate", "superbit", "--data", str(p), "--json"])
    cap = capsys.readouterr()
    assert code == 2
    assert str(p) in cap.err and field in cap.err
    assert "Traceback" not in cap.err and cap.out == ""
    assert list(work.iterdir()) == []


def test_the_flags_state_the_configuration_of_a_record_without_metadata(tmp_path, capsys):
    p = _on_record(tmp_path, "bare.npz", {})
    code = main(["model", "validate", "superbit", "--data", str(p), "--fgs", "on", "--json"])
    err = capsys.readouterr().err
    assert code == 2 and "--controller" in err and str(p) in err


_WORDS = ["", "on", "off", "p", "pid", "lqr", "fsc", "fsc+gyro", "ideal", "ON ", "P", "x",
          "nan", "1", "\u00e9", "fsc + gyro"]


def test_any_record_metadata_gives_a_configuration_or_a_located_error():
    """Fuzz of the FGS-on metadata (hypothesis): whatever meta controller / sensors say, and
    whatever the flags, the result is a valid (controller, sensors) pair or a BuildError
    naming the file and the field; never another exception."""
    from hypothesis import given, settings
    from hypothesis import strategies as st

    from fgs_verify.disturbance.telemetry_model import SensorSeries, Telemetry
    from fgs_verify.errors import BuildError
    from fgs_verify.validation.fgs_on import CONTROLLERS, SENSORS, record_configuration

    t = np.arange(10) / 10.0
    fsc = SensorSeries("FSC", "fsc", t, np.zeros((10, 2)))
    words = st.one_of(st.sampled_from(_WORDS), st.text(max_size=8))

    @settings(max_examples=200, deadline=None, derandomize=True, database=None)
    @given(ctl=words, sen=words, flag_c=st.one_of(st.none(), st.sampled_from(CONTROLLERS)),
           flag_s=st.one_of(st.none(), st.sampled_from(SENSORS)), with_fsc=st.booleans())
    def check(ctl, sen, flag_c, flag_s, with_fsc):
        tel = Telemetry(sensors=(fsc,) if with_fsc else (), pixel_scale_arcsec_per_px=0.17,
                        synthetic=True, metadata={"controller": ctl, "sensors": sen})
        try:
            c, s = record_configuration(tel, "rec.npz", controller=flag_c,
                                        sensors=flag_s, default_sensors="fsc+gyro")
        except BuildError as exc:
            assert "rec.npz" in str(exc)
            assert "controller" in str(exc) or "sensors" in str(exc) or "FSC" in str(exc)
        else:
            assert c in CONTROLLERS and s in SENSORS and with_fsc

    check()
