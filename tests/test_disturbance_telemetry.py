"""Telemetry I/O: lossless round trips, every bad-input case, documented NaN repair, replay."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fgs_verify.disturbance.synthetic import synthesize_flight
from fgs_verify.disturbance.telemetry_model import MAX_ABS_FSC_PX
from fgs_verify.disturbance.telemetry import (
    SensorSeries,
    Telemetry,
    read_telemetry,
    replay_focal_plane_arcsec,
    write_telemetry,
)
from fgs_verify.errors import TelemetryError
from fgs_verify.spec import load_model

ROOT = Path(__file__).resolve().parents[1]

HEADER = """# fgs-verify telemetry v1
# synthetic: false
# pixel_scale_arcsec_per_px: 0.1703
# sensor FSC1: kind=fsc, unit=px
# sensor GYRO: kind=gyro, unit=arcsec/s
sensor,t_s,x,y
"""
ROWS = ["FSC1,0.10,1.0,2.0", "FSC1,0.20,1.1,2.1", "FSC1,0.30,1.2,2.2",
        "GYRO,0.00,0.5,0.6", "GYRO,0.01,0.5,0.7", "GYRO,0.02,0.4,0.7"]
FIRST_ROW_LINE = HEADER.count("\n") + 1  # file line of ROWS[0]


@pytest.fixture(scope="module")
def synth():
    model = load_model(ROOT / "models" / "superbit.yaml").spec
    return synthesize_flight(model, duration_s=30.0, seed=4)


def _write(tmp_path, rows=ROWS, header=HEADER, name="t.csv") -> Path:
    p = tmp_path / name
    p.write_text(header + "\n".join(rows) + "\n")
    return p


def _same(a: Telemetry, b: Telemetry) -> None:
    assert a.names == b.names and a.synthetic == b.synthetic
    assert a.pixel_scale_arcsec_per_px == b.pixel_scale_arcsec_per_px
    assert a.metadata == b.metadata
    for s, r in zip(a.sensors, b.sensors, strict=True):
        assert s.kind == r.kind
        assert np.array_equal(s.t_s, r.t_s) and np.array_equal(s.xy, r.xy)


@pytest.mark.parametrize("suffix", [".csv", ".npz"])
def test_round_trip_is_lossless(tmp_path, synth, suffix):
    p = tmp_path / f"flight{suffix}"
    write_telemetry(synth, p)
    load = read_telemetry(p)
    assert load.repairs == []
    _same(synth, load.telemetry)
    # and once more through the other format
    other = tmp_path / ("again.npz" if suffix == ".csv" else "again.csv")
    write_telemetry(load.telemetry, other)
    _same(synth, read_telemetry(other).telemetry)


def test_synthetic_file_is_labelled_and_documented(tmp_path, synth):
    p = tmp_path / "s.csv"
    write_telemetry(synth, p)
    head = p.read_text().splitlines()[:12]
    assert head[0] == "# fgs-verify telemetry v1" and head[1] == "# synthetic: true"
    assert "# sensor FSC1: kind=fsc, unit=px" in head
    assert "# sensor GYRO: kind=gyro, unit=arcsec/s" in head
    assert synth.metadata["fgs"] == "off"
    px = synth.sensor("FSC1").xy
    assert np.all(np.abs(px * 10 - np.rint(px * 10)) < 1e-9)  # 1/10-px grid survives the file


def test_hand_written_file_reads_with_units(tmp_path):
    text = HEADER.replace("unit=arcsec/s", "unit=deg/h").replace("kind=fsc, unit=px",
                                                                 "kind=fsc, unit=arcsec")
    tel = read_telemetry(_write(tmp_path, header=text)).telemetry
    assert np.allclose(tel.sensor("GYRO").xy[0], [0.5, 0.6])  # 1 deg/h = 1 arcsec/s
    assert np.allclose(tel.sensor("FSC1").xy[0], [1.0 / 0.1703, 2.0 / 0.1703])
    assert np.allclose(tel.fsc_arcsec("FSC1")[0], [1.0, 2.0])
    assert tel.synthetic is False


def _error(tmp_path, **kw) -> str:
    with pytest.raises(TelemetryError) as exc:
        read_telemetry(_write(tmp_path, **kw))
    return str(exc.value)


def test_empty_files(tmp_path):
    p = tmp_path / "empty.csv"
    p.write_text("")
    with pytest.raises(TelemetryError, match=r"empty.csv:1:.*empty telemetry file"):
        read_telemetry(p)
    msg = _error(tmp_path, rows=[])
    assert "no data rows" in msg and f"t.csv:{FIRST_ROW_LINE - 1}:" in msg


def test_not_a_telemetry_file(tmp_path):
    msg = _error(tmp_path, header="time,x,y\n")
    assert "t.csv:1:" in msg and "fgs-verify telemetry v1" in msg


def test_missing_column(tmp_path):
    rows = [r.rsplit(",", 1)[0] for r in ROWS]
    msg = _error(tmp_path, header=HEADER.replace("sensor,t_s,x,y", "sensor,t_s,x"), rows=rows)
    assert f"t.csv:{FIRST_ROW_LINE - 1}: column 'y':" in msg and "missing column" in msg


def test_time_column_in_wrong_unit(tmp_path):
    msg = _error(tmp_path, header=HEADER.replace("sensor,t_s,x,y", "sensor,t_ms,x,y"))
    assert "column 't_s'" in msg and "seconds" in msg


def test_wrong_units(tmp_path):
    msg = _error(tmp_path, header=HEADER.replace("unit=arcsec/s", "unit=furlong/s"))
    assert "t.csv:5:" in msg and "wrong unit 'furlong/s'" in msg and "deg/h" in msg
    msg = _error(tmp_path, header=HEADER.replace("kind=fsc, unit=px", "kind=fsc, unit=arcsec/s"))
    assert "t.csv:4:" in msg and "valid: px, arcsec, mas" in msg


def test_non_monotonic_and_duplicate_time_stamps(tmp_path):
    rows = ROWS.copy()
    rows[1], rows[2] = rows[2], rows[1]
    msg = _error(tmp_path, rows=rows)
    assert f"t.csv:{FIRST_ROW_LINE + 2}: column 't_s':" in msg and "backwards" in msg
    rows = ROWS.copy()
    rows[4] = "GYRO,0.00,0.5,0.7"
    msg = _error(tmp_path, rows=rows)
    assert f"t.csv:{FIRST_ROW_LINE + 4}: column 't_s':" in msg and "duplicate" in msg
    # plain numbers in the message, not numpy reprs
    assert "t_s = 0.0 after 0.0 at line" in msg and "np.float64" not in msg


def test_nan_rows_are_dropped_and_reported(tmp_path):
    rows = ROWS.copy()
    rows[1] = "FSC1,0.20,nan,2.1"
    rows[4] = "GYRO,0.01,,0.7"
    load = read_telemetry(_write(tmp_path, rows=rows))
    assert len(load.repairs) == 2
    assert f"line {FIRST_ROW_LINE + 1}" in load.repairs[0] and "FSC1" in load.repairs[0]
    assert f"line {FIRST_ROW_LINE + 4}" in load.repairs[1] and "GYRO" in load.repairs[1]
    assert np.array_equal(load.telemetry.sensor("FSC1").t_s, [0.1, 0.3])
    assert np.array_equal(load.telemetry.sensor("GYRO").t_s, [0.0, 0.02])


@pytest.mark.parametrize("bad,needle,col", [
    ("FSC1,0.20,abc,2.1", "not a number: 'abc'", "x"),
    ("FSC1,0.20,inf,2.1", "infinite", "x"),
    ("FSC1,nan,1.0,2.1", "not finite", "t_s"),
    ("FSC3,0.20,1.0,2.1", "unknown sensor 'FSC3'", "sensor"),
])
def test_bad_cells_name_line_and_column(tmp_path, bad, needle, col):
    rows = ROWS.copy()
    rows[1] = bad
    msg = _error(tmp_path, rows=rows)
    assert f"t.csv:{FIRST_ROW_LINE + 1}: column '{col}':" in msg and needle in msg


def test_ragged_row_and_missing_header_items(tmp_path):
    rows = ROWS.copy()
    rows[2] = "FSC1,0.3,1.0"
    assert f"t.csv:{FIRST_ROW_LINE + 2}:" in _error(tmp_path, rows=rows)
    assert "synthetic" in _error(tmp_path, header=HEADER.replace("# synthetic: false\n", ""))
    assert "pixel_scale" in _error(
        tmp_path, header=HEADER.replace("# pixel_scale_arcsec_per_px: 0.1703\n", ""))
    one = [r for r in ROWS if not r.startswith("FSC1,0.2") and not r.startswith("FSC1,0.3")]
    assert "at least 2" in _error(tmp_path, rows=one)


def test_npz_errors_and_repair(tmp_path, synth):
    p = tmp_path / "s.npz"
    write_telemetry(synth, p)
    with np.load(p) as z:
        arrays = {k: z[k] for k in z.files}
    broken = dict(arrays)
    del broken["FSC2.xy"]
    np.savez(tmp_path / "missing.npz", **broken)
    with pytest.raises(TelemetryError, match=r"missing.npz: column 'FSC2.xy'"):
        read_telemetry(tmp_path / "missing.npz")
    nan = dict(arrays)
    xy = nan["FSC1.xy"].copy()
    xy[7, 1] = np.nan
    nan["FSC1.xy"] = xy
    np.savez(tmp_path / "nan.npz", **nan)
    load = read_telemetry(tmp_path / "nan.npz")
    assert load.repairs and "array row 7" in load.repairs[0]
    assert load.telemetry.sensor("FSC1").samples == synth.sensor("FSC1").samples - 1
    hdr = json.loads(str(arrays["header_json"]))
    hdr["sensors"][2]["unit"] = "parsec"
    bad = dict(arrays, header_json=np.array(json.dumps(hdr)))
    np.savez(tmp_path / "unit.npz", **bad)
    with pytest.raises(TelemetryError, match="wrong unit 'parsec'"):
        read_telemetry(tmp_path / "unit.npz")
    (tmp_path / "garbage.npz").write_text("sensor,t_s,x,y\n")
    with pytest.raises(TelemetryError) as exc:
        read_telemetry(tmp_path / "garbage.npz")
    assert "garbage.npz: not an NPZ file" in str(exc.value) and "pickle" not in str(exc.value)
    (tmp_path / "x.txt").write_text("")
    with pytest.raises(TelemetryError, match="unknown telemetry file type"):
        read_telemetry(tmp_path / "x.txt")


def test_replay_interpolates_the_fsc_mean():
    t = np.array([0.0, 1.0, 2.0, 3.0])
    a = SensorSeries("A", "fsc", t + 5.0, np.stack([t, -t], axis=1) / 0.2)
    b = SensorSeries("B", "fsc", t + 5.0, np.stack([t + 2.0, -t], axis=1) / 0.2)
    tel = Telemetry((a, b), 0.2, synthetic=False)
    out = replay_focal_plane_arcsec(tel, np.array([0.0, 0.5, 2.25]))
    # mean of cameras, mean over the record removed: x = t - 1.5, y = -(t - 1.5)
    assert np.allclose(out, [[-1.5, 1.5], [-1.0, 1.0], [0.75, -0.75]])
    shifted = replay_focal_plane_arcsec(tel, np.array([0.0]), start_s=0.5)
    assert np.allclose(shifted, [[-1.0, 1.0]])
    with pytest.raises(TelemetryError, match=r"covers 3\.000 s"):
        replay_focal_plane_arcsec(tel, np.array([0.0, 3.5]))
    with pytest.raises(TelemetryError, match=r"covers 2\.500 s"):
        replay_focal_plane_arcsec(tel, np.array([2.9]), start_s=0.5)


def test_replay_of_synthetic_flight_tracks_the_injected_jitter():
    from fgs_verify.disturbance.jitter import generate_jitter
    from fgs_verify.seeds import random_streams

    model = load_model(ROOT / "models" / "superbit.yaml").spec
    tel = synthesize_flight(model, duration_s=120.0, seed=2)
    truth = generate_jitter(model.disturbance, duration_s=120.0, rate_hz=300.0,
                            elevation_deg=None, rng=random_streams(2)["jitter"])
    t0 = max(c.t_s[0] for c in tel.fsc)
    delay = model.sensors.fsc.effective_delay_s
    tick = np.arange(0.0, 100.0, 0.01)
    rep = replay_focal_plane_arcsec(tel, tick)

    def err_std(shift_s):
        true_xy = np.stack([np.interp(t0 - shift_s + tick, truth.t_s,
                                      truth.focal_plane_arcsec[:, i]) for i in range(2)], axis=1)
        return np.std((rep - rep.mean(0)) - (true_xy - true_xy.mean(0)), axis=0)

    # the record is the truth delayed by exposure/2 + latency, plus ~0.012" of camera noise
    assert np.all(err_std(delay) < 0.03)
    assert err_std(0.0)[1] > 2 * err_std(delay)[1]


@settings(max_examples=30, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.floats(min_value=-MAX_ABS_FSC_PX, max_value=MAX_ABS_FSC_PX,
                          allow_nan=False, allow_infinity=False, width=64), min_size=4,
                max_size=40), st.booleans())
def test_round_trip_any_finite_values(tmp_path, values, synthetic):
    """Any value within the format's limits (|FSC| <= 1e6 px) round-trips exactly."""
    k = len(values) // 2
    t = 1234.5678 + 0.0123 * np.arange(k)  # values arbitrary, time stamps valid
    xy = np.stack([values[:k], values[k:2 * k]], axis=1)
    tel = Telemetry((SensorSeries("CAM_A", "fsc", t, xy), SensorSeries("G", "gyro", t, -xy)),
                    0.25, synthetic=synthetic, metadata={"note": "a: b, c"})
    for suffix in (".csv", ".npz"):
        p = tmp_path / f"rt{suffix}"
        write_telemetry(tel, p)
        _same(tel, read_telemetry(p).telemetry)
