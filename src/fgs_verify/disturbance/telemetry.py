"""FGS flight telemetry: the ``fgs-verify telemetry v1`` format (CSV and NPZ) and its reader.

The sensors run at different rates (FSCs at 10-20 Hz with jittered frame times, the gyro at
300 Hz), so the file is in **long format**: one row per sample of one sensor, the ``sensor``
column says which. Each sensor's rows must have strictly increasing time stamps; sensors may
be interleaved or in blocks. CSV example::

    # fgs-verify telemetry v1
    # synthetic: true
    # pixel_scale_arcsec_per_px: 0.1703
    # sensor FSC1: kind=fsc, unit=px
    # sensor FSC2: kind=fsc, unit=px
    # sensor GYRO: kind=gyro, unit=arcsec/s
    # meta model: superbit
    sensor,t_s,x,y
    FSC1,0.1345,0.3,-1.2
    GYRO,0.0,0.0123,-0.0456

Header lines (``# key: value``, before the column row):

* ``fgs-verify telemetry v1`` (first line, required);
* ``synthetic: true|false`` (required; real flight data say ``false``);
* ``pixel_scale_arcsec_per_px`` (required when an FSC is given in px);
* ``sensor NAME: kind=fsc|gyro|fsm_command|fsm_angle, unit=U``, one per sensor. FSC units:
  ``px``, ``arcsec``, ``mas`` (centroid on the FSC, focal-plane axes x, y); gyro units:
  ``arcsec/s``, ``mas/s``, ``deg/s``, ``deg/h``, ``rad/s`` (body rate already projected to the
  FSC x, y axes); FSM bench kinds (the commanded and the measured tip/tilt angle, x = tip,
  y = tilt): ``rad``, ``mrad``, ``urad``;
* ``meta KEY: VALUE``: free provenance (model, seed, FGS on/off, ...).

Columns: ``sensor`` (a declared name), ``t_s`` (time, s, any origin), ``x``, ``y``. In memory
(:class:`Telemetry`) FSC values are in px, gyro rates in arcsec/s and FSM angles in rad.

NPZ: ``format`` (the magic string), ``header_json`` (JSON with ``synthetic``,
``pixel_scale_arcsec_per_px``, ``sensors`` [{name, kind, unit}], ``metadata``), and per sensor
``NAME.t_s`` (K,) and ``NAME.xy`` (K, 2).

Bad input raises :class:`~fgs_verify.errors.TelemetryError` naming file, line (CSV) or array
row (NPZ), and column (or NPZ array / ``header_json.FIELD``). Limits
(:mod:`.telemetry_model`, each stated in its error): at most 10 M samples and 512 MiB (CSV
file, or NPZ arrays uncompressed, checked from the zip directory before loading); one
sensor's record spans at most one day and |t_s| <= 1e10 s; |FSC| <= 1e6 px and
|gyro| <= 1000 deg/s, |FSM angle| <= 1 rad. NPZ arrays must hold real numbers (no pickled
objects, no complex).
One documented **repair**: a sample with NaN or an empty cell in x or y is dropped, and
every drop is listed in ``TelemetryLoad.repairs`` (the CLI prints it). Inf, non-numeric
cells, NaN time stamps, duplicate or decreasing time stamps are errors.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import TelemetryError
from ..spec.limits import size_text
from ..units import MAS_PER_ARCSEC
from .replay import replay_focal_plane_arcsec  # noqa: F401 (re-exported, it lived here)
from .telemetry_model import (COLUMNS, FSM_UNITS, GYRO_UNITS, KINDS, MAGIC, MAX_ABS_FSC_PX,
                              MAX_ABS_FSM_RAD, MAX_ABS_GYRO_ARCSEC_PER_S, MAX_ABS_TIME_S,
                              MAX_FILE_BYTES, MAX_SAMPLES, MAX_SPAN_S, SensorSeries, Telemetry,
                              TelemetryLoad, _frozen, kind_units, telemetry_error)


# ----------------------------------------------------------------------------- writing

def _header_dict(tel: Telemetry) -> dict:
    return {"synthetic": bool(tel.synthetic),
            "pixel_scale_arcsec_per_px": tel.pixel_scale_arcsec_per_px,
            "sensors": [{"name": s.name, "kind": s.kind, "unit": s.unit} for s in tel.sensors],
            "metadata": {str(k): str(v) for k, v in tel.metadata.items()}}


def write_telemetry(telemetry: Telemetry, path: str | Path) -> None:
    """Write ``telemetry`` as CSV (``.csv``) or NPZ (``.npz``); values round-trip exactly."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix == ".npz":
        arrays = {"format": np.array(MAGIC), "header_json": np.array(
            json.dumps(_header_dict(telemetry)))}
        for s in telemetry.sensors:
            arrays[f"{s.name}.t_s"] = np.asarray(s.t_s)
            arrays[f"{s.name}.xy"] = np.asarray(s.xy)
        with p.open("wb") as fh:
            np.savez_compressed(fh, **arrays)
        return
    if suffix != ".csv":
        raise TelemetryError(f"{p}: unknown telemetry file type {p.suffix!r}; use .csv or .npz")
    lines = [f"# {MAGIC}", f"# synthetic: {'true' if telemetry.synthetic else 'false'}"]
    if telemetry.pixel_scale_arcsec_per_px is not None:
        lines.append(f"# pixel_scale_arcsec_per_px: {telemetry.pixel_scale_arcsec_per_px!r}")
    for s in telemetry.sensors:
        lines.append(f"# sensor {s.name}: kind={s.kind}, unit={s.unit}")
    for k, v in telemetry.metadata.items():
        lines.append(f"# meta {k}: {v}")
    lines.append(",".join(COLUMNS))
    for s in telemetry.sensors:
        name = s.name
        lines.extend(f"{name},{t!r},{x!r},{y!r}"
                     for t, (x, y) in zip(s.t_s.tolist(), s.xy.tolist(), strict=True))
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")


# ----------------------------------------------------------------------------- reading

_err = telemetry_error


def _parse_sensor_decl(path, line_no: int, name: str, value: str) -> tuple[str, str]:
    fields = {}
    for part in value.split(","):
        if "=" not in part:
            raise _err(path, line_no, None, f"sensor {name}: expected 'kind={'|'.join(KINDS)}, "
                                            f"unit=U', got {value!r}")
        k, v = part.split("=", 1)
        fields[k.strip()] = v.strip()
    kind, unit = fields.get("kind"), fields.get("unit")
    if kind not in KINDS:
        raise _err(path, line_no, None, f"sensor {name}: kind must be one of "
                                        f"{', '.join(KINDS)}, got {kind!r}")
    valid = kind_units(kind)
    if unit not in valid:
        raise _err(path, line_no, None, f"sensor {name}: wrong unit {unit!r} for a {kind}; "
                                        f"valid: {', '.join(valid)}")
    return kind, unit


@dataclass
class _Header:
    synthetic: bool | None = None
    pixel_scale: float | None = None
    sensors: dict[str, tuple[str, str]] = field(default_factory=dict)
    metadata: dict[str, str] = field(default_factory=dict)


def _parse_header_line(path, line_no: int, text: str, hdr: _Header) -> None:
    body = text[1:].strip()
    if not body or ":" not in body:
        return  # a plain comment
    key, value = (s.strip() for s in body.split(":", 1))
    if key == "synthetic":
        if value.lower() not in ("true", "false"):
            raise _err(path, line_no, None, f"synthetic must be true or false, got {value!r}")
        hdr.synthetic = value.lower() == "true"
    elif key == "pixel_scale_arcsec_per_px":
        try:
            hdr.pixel_scale = float(value)
        except ValueError:
            hdr.pixel_scale = math.nan
        if not (math.isfinite(hdr.pixel_scale) and hdr.pixel_scale > 0):
            raise _err(path, line_no, None, f"pixel_scale_arcsec_per_px must be a positive "
                                            f"number (arcsec/px), got {value!r}")
    elif key.startswith("sensor "):
        name = key[len("sensor "):].strip()
        if not name or name in hdr.sensors:
            raise _err(path, line_no, None, f"sensor name {name!r} empty or declared twice")
        hdr.sensors[name] = _parse_sensor_decl(path, line_no, name, value)
    elif key.startswith("meta "):
        hdr.metadata[key[len("meta "):].strip()] = value


def _to_float(path, cells: list[str], lines: list[int], column: str) -> np.ndarray:
    arr = np.array(cells, dtype=object)
    arr[arr == ""] = "nan"
    try:
        out = arr.astype(float)
    except ValueError:
        for c, ln in zip(cells, lines, strict=True):
            try:
                float(c or "nan")
            except ValueError:
                raise _err(path, ln, column, f"not a number: {c!r}") from None
        raise
    return out


def _raw_value_limit(kind: str, unit: str, pixel_scale: float | None) -> float | None:
    """Largest |x|, |y| in the file's ``unit`` (None: unknown without the pixel scale)."""
    if kind == "gyro":
        return MAX_ABS_GYRO_ARCSEC_PER_S / GYRO_UNITS[unit]
    if unit in FSM_UNITS:
        return MAX_ABS_FSM_RAD / FSM_UNITS[unit]
    if unit == "px":
        return MAX_ABS_FSC_PX
    if pixel_scale is None:
        return None
    return MAX_ABS_FSC_PX * pixel_scale * (MAS_PER_ARCSEC if unit == "mas" else 1.0)


def _check_limits(path, name: str, kind: str, unit: str, t: np.ndarray, xy: np.ndarray,
                  rows: np.ndarray, pixel_scale: float | None) -> None:
    """Time stamps, span and values within the limits of ``telemetry_model`` (t increasing)."""
    far = np.flatnonzero(np.abs(t) > MAX_ABS_TIME_S)
    if far.size:
        i = int(far[0])
        raise _err(path, int(rows[i]), "t_s", f"sensor {name}: time stamp {float(t[i])!r} s is "
                                              f"beyond +-{MAX_ABS_TIME_S:g} s (any origin is "
                                              "fine, e.g. Unix time, but not further)")
    late = np.flatnonzero(t - t[0] > MAX_SPAN_S)
    if late.size:
        i = int(late[0])
        raise _err(path, int(rows[i]), "t_s", f"sensor {name}: t_s = {float(t[i])!r} is "
                                              f"{float(t[i] - t[0]):.6g} s after the first "
                                              f"sample; one record spans at most "
                                              f"{MAX_SPAN_S:g} s (one day): split the file")
    limit = _raw_value_limit(kind, unit, pixel_scale)
    big = np.nonzero(np.abs(xy) > limit) if limit is not None else ((),)
    if len(big[0]):
        i, j = int(big[0][0]), int(big[1][0])
        raise _err(path, int(rows[i]), "xy"[j], f"sensor {name}: |{'xy'[j]}| = "
                                                f"{float(xy[i, j])!r} {unit} exceeds the limit "
                                                f"of {limit:.6g} {unit} for a {kind}")


def _finish(path, hdr: _Header, data: dict[str, tuple[np.ndarray, np.ndarray, list[int]]],
            row_word: str) -> TelemetryLoad:
    """Shared validation and repair. ``data[name] = (t, xy, row_numbers)``."""
    n_total = sum(len(v[0]) for v in data.values())
    if n_total > MAX_SAMPLES:
        raise _err(path, None, None, f"{n_total} samples, more than the limit of "
                                     f"{MAX_SAMPLES} per telemetry file; split the record")
    if hdr.synthetic is None:
        raise _err(path, 1, None, "missing header line '# synthetic: true|false'")
    if hdr.pixel_scale is not None and not (
            isinstance(hdr.pixel_scale, (int, float)) and math.isfinite(hdr.pixel_scale)
            and hdr.pixel_scale > 0):
        raise _err(path, 1, None, f"pixel_scale_arcsec_per_px must be a positive number "
                                  f"(arcsec/px), got {hdr.pixel_scale!r}")
    repairs: list[str] = []
    series = []
    for name, (kind, unit) in hdr.sensors.items():
        t, xy, rows = data.get(name, (np.zeros(0), np.zeros((0, 2)), []))
        rows = np.asarray(rows)
        if np.any(np.isinf(t)) or np.any(np.isnan(t)):
            i = int(np.flatnonzero(~np.isfinite(t))[0])
            raise _err(path, int(rows[i]), "t_s", f"sensor {name}: time stamp {float(t[i])} is not "
                                                  "finite (only NaN in x/y is repaired)")
        if np.any(np.isinf(xy)):
            i, j = (int(v[0]) for v in np.nonzero(np.isinf(xy)))
            raise _err(path, int(rows[i]), "xy"[j], f"sensor {name}: infinite value")
        bad = np.isnan(xy).any(axis=1)
        if bad.any():
            shown = ", ".join(str(int(r)) for r in rows[bad][:10])
            more = " ..." if bad.sum() > 10 else ""
            repairs.append(f"{path}: dropped {int(bad.sum())} {name} sample(s) with NaN or "
                           f"empty x/y at {row_word} {shown}{more}")
            t, xy, rows = t[~bad], xy[~bad], rows[~bad]
        if t.shape[0] < 2:
            raise _err(path, None, None, f"sensor {name} has {t.shape[0]} valid sample(s); "
                                         "at least 2 are needed")
        d = np.diff(t)
        if np.any(d <= 0):
            i = int(np.flatnonzero(d <= 0)[0]) + 1
            what = "duplicate time stamp" if d[i - 1] == 0 else "time stamp goes backwards"
            raise _err(path, int(rows[i]), "t_s",
                       f"sensor {name}: {what}: t_s = {float(t[i])!r} after "
                       f"{float(t[i - 1])!r} at "
                       f"{row_word} {int(rows[i - 1])} (each sensor's time stamps must "
                       "strictly increase)")
        _check_limits(path, name, kind, unit, t, xy, rows, hdr.pixel_scale)
        if kind == "fsc":
            if unit != "px":
                if hdr.pixel_scale is None:
                    raise _err(path, None, None, "pixel_scale_arcsec_per_px is required to "
                                                 f"convert {name} from {unit} to px")
                xy = xy / (MAS_PER_ARCSEC if unit == "mas" else 1.0) / hdr.pixel_scale
        elif kind == "gyro":
            xy = xy * GYRO_UNITS[unit]
        else:
            xy = xy * FSM_UNITS[unit]
        series.append(SensorSeries(name=name, kind=kind, t_s=_frozen(t), xy=_frozen(xy)))
    if any(s.kind == "fsc" for s in series) and hdr.pixel_scale is None:
        raise _err(path, 1, None, "missing header '# pixel_scale_arcsec_per_px: VALUE' "
                                  "(needed to convert FSC px to arcsec)")
    tel = Telemetry(sensors=tuple(series), pixel_scale_arcsec_per_px=hdr.pixel_scale,
                    synthetic=bool(hdr.synthetic), metadata=dict(hdr.metadata))
    return TelemetryLoad(telemetry=tel, repairs=repairs)


def _read_csv(path: Path) -> TelemetryLoad:
    try:
        size = path.stat().st_size
        if path.is_dir():
            raise _err(path, None, None, "is a directory, not a telemetry file")
        if size > MAX_FILE_BYTES:
            raise _err(path, None, None, f"file is {size_text(size)}, more than the limit of "
                                         f"{size_text(MAX_FILE_BYTES)} for a telemetry file; "
                                         "split the record")
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise _err(path, None, None, "file not found") from None
    except UnicodeDecodeError as exc:
        raise _err(path, None, None, f"not UTF-8 text (byte offset {exc.start}); telemetry "
                                     "CSV files are UTF-8") from None
    except OSError as exc:
        raise _err(path, None, None, f"cannot read file: {exc.strerror or exc}") from None
    lines = text.splitlines()
    if not lines or not text.strip():
        raise _err(path, 1, None, "empty telemetry file (expected the header "
                                  f"'# {MAGIC}', the column row and data rows)")
    if lines[0].strip() != f"# {MAGIC}":
        raise _err(path, 1, None, f"not an fgs-verify telemetry file: the first line must be "
                                  f"'# {MAGIC}', got {lines[0][:60]!r}")
    hdr = _Header()
    i = 1
    while i < len(lines) and (lines[i].startswith("#") or not lines[i].strip()):
        if lines[i].startswith("#"):
            _parse_header_line(path, i + 1, lines[i], hdr)
        i += 1
    if i >= len(lines):
        raise _err(path, len(lines), None, "no column row 'sensor,t_s,x,y' and no data rows")
    header_line = i + 1
    cols = [c.strip() for c in next(csv.reader([lines[i]]))]
    missing = [c for c in COLUMNS if c not in cols]
    if missing:
        raise _err(path, header_line, missing[0], f"missing column(s) {', '.join(missing)}; "
                                                  f"the column row must be {','.join(COLUMNS)}"
                                                  f" (time in seconds), got {','.join(cols)}")
    extra = [c for c in cols if c not in COLUMNS]
    if extra:
        raise _err(path, header_line, extra[0], f"unknown column(s) {', '.join(extra)}; "
                                                f"expected exactly {','.join(COLUMNS)}")
    idx = {c: cols.index(c) for c in COLUMNS}
    if not hdr.sensors:
        raise _err(path, header_line, None, "no sensors declared; add header lines like "
                                            "'# sensor FSC1: kind=fsc, unit=px'")
    per: dict[str, tuple[list, list, list, list]] = {n: ([], [], [], []) for n in hdr.sensors}
    n_rows = 0
    for line_no, row in enumerate(csv.reader(lines[i + 1:]), start=header_line + 1):
        if not row or (len(row) == 1 and not row[0].strip()) or row[0].startswith("#"):
            continue
        if len(row) != len(cols):
            raise _err(path, line_no, None, f"expected {len(cols)} cells, got {len(row)}")
        name = row[idx["sensor"]].strip()
        bucket = per.get(name)
        if bucket is None:
            raise _err(path, line_no, "sensor", f"unknown sensor {name!r}; declared: "
                                                f"{', '.join(hdr.sensors)}")
        bucket[0].append(row[idx["t_s"]].strip())
        bucket[1].append(row[idx["x"]].strip())
        bucket[2].append(row[idx["y"]].strip())
        bucket[3].append(line_no)
        n_rows += 1
        if n_rows > MAX_SAMPLES:
            raise _err(path, line_no, None, f"more than {MAX_SAMPLES} samples, the limit per "
                                            "telemetry file; split the record")
    if n_rows == 0:
        raise _err(path, header_line, None, "empty telemetry file: no data rows after the "
                                            "column row")
    data = {}
    for name, (ts, xs, ys, ln) in per.items():
        if not ln:
            raise _err(path, header_line, "sensor", f"sensor {name} is declared but has no rows")
        t = _to_float(path, ts, ln, "t_s")
        xy = np.stack([_to_float(path, xs, ln, "x"), _to_float(path, ys, ln, "y")], axis=1)
        data[name] = (t, xy, ln)
    return _finish(path, hdr, data, "line")


def _text_array(arrays: dict, key: str) -> str | None:
    a = arrays.get(key)
    return str(a) if a is not None and a.ndim == 0 else None


def _read_npz(path: Path) -> TelemetryLoad:
    from .telemetry_npz import npz_header, read_npz_arrays

    arrays = read_npz_arrays(path)
    if not arrays:
        raise _err(path, None, None, "empty telemetry file (no arrays)")
    if _text_array(arrays, "format") != MAGIC:
        raise _err(path, None, "format", f"not an fgs-verify telemetry file (array 'format' "
                                         f"must be {MAGIC!r})")
    text = _text_array(arrays, "header_json")
    if text is None:
        raise _err(path, None, "header_json", "missing or invalid header: expected one JSON "
                                              "text")
    h = npz_header(path, text)
    hdr = _Header(synthetic=h.synthetic, pixel_scale=h.pixel_scale, metadata=h.metadata,
                  sensors={name: (kind, unit) for name, kind, unit in h.sensors})
    if not hdr.sensors:
        raise _err(path, None, "header_json", "no sensors declared")
    data = {}
    for name in hdr.sensors:
        for key in (f"{name}.t_s", f"{name}.xy"):
            if key not in arrays:
                raise _err(path, None, key, f"missing array {key!r} for sensor {name}")
        t = np.asarray(arrays[f"{name}.t_s"], dtype=float)
        xy = np.asarray(arrays[f"{name}.xy"], dtype=float)
        if t.ndim != 1 or xy.shape != (t.shape[0], 2):
            raise _err(path, None, f"{name}.xy", f"shape {xy.shape} does not match "
                                                 f"{name}.t_s {t.shape} (expected (K, 2))")
        data[name] = (t, xy, list(range(t.shape[0])))
    return _finish(path, hdr, data, "array row")


def read_telemetry(path: str | Path) -> TelemetryLoad:
    """Read a ``.csv`` or ``.npz`` telemetry file; see the module docstring for the format."""
    p = Path(path)
    if p.suffix.lower() == ".npz":
        return _read_npz(p)
    if p.suffix.lower() == ".csv":
        return _read_csv(p)
    raise _err(p, None, None, f"unknown telemetry file type {p.suffix!r}; use .csv or .npz")
