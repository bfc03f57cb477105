"""Every bad input found by trying it (issue 15, item 4): exit 2, one located message, no
traceback, nothing written, bounded time and memory.

Each row of the tables is one input written into a temporary copy of the project (the
repository is never written) and run through the real CLI (``fgs_verify.cli.main``):
``validate``, ``run``, ``model show``, ``flight analyze`` or ``simulate``. The expected
message is a regular expression that includes the location: ``FILE:LINE:COL: error:`` for a
problem inside a spec file, ``FILE: error:`` for a whole-file problem, ``FILE:ROW: column
'C':`` or ``FILE: column 'ARRAY':`` for telemetry. Inputs that would explode without their
limit are small (9 levels of "billion laughs", a forged zip directory), so each row runs in
well under a second.
"""

from __future__ import annotations

import io
import json
import re
import shutil
import struct
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from fgs_verify.cli import main
from fgs_verify.disturbance.synthetic import synthesize_flight
from fgs_verify.disturbance.telemetry import write_telemetry
from fgs_verify.spec import load_model

REPO = Path(__file__).resolve().parents[1]
REQ = "requirements/GB-OTA-020.yaml"
CASE = "verification/VC-FGS-010-01.yaml"
MODEL = "models/superbit.yaml"


@pytest.fixture()
def proj(tmp_path: Path) -> Path:
    """A copy of the project's inputs (requirements, cases, models) in ``tmp_path``."""
    root = tmp_path / "proj"
    for sub in ("requirements", "verification", "models"):
        shutil.copytree(REPO / sub, root / sub)
    return root


def _edit(root: Path, rel: str, old: str, new: str) -> Path:
    p = root / rel
    text = p.read_text(encoding="utf-8")
    assert old in text, f"{old!r} not in {rel}"
    p.write_text(text.replace(old, new, 1), encoding="utf-8")
    return p


def _append(root: Path, rel: str, text: str) -> Path:
    p = root / rel
    p.write_text(p.read_text(encoding="utf-8") + text, encoding="utf-8")
    return p


def _replace_file(root: Path, rel: str, data: bytes | str) -> Path:
    p = root / rel
    if isinstance(data, str):
        p.write_text(data, encoding="utf-8")
    else:
        p.write_bytes(data)
    return p


def _laughs(levels: int) -> str:
    """A "billion laughs" document: ``levels`` lists of 9 aliases to the previous one (9**9
    = 387 M values once expanded, from 1 kB of text)."""
    lines = ["a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for i in range(1, levels + 1):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]")
    return "\n".join(lines) + "\n"


def _sparse(root: Path, rel: str, size: int) -> Path:
    """A ``size``-byte file without writing its bytes (sparse): only its size matters."""
    p = root / rel
    with p.open("wb") as fh:
        fh.truncate(size)
    return p


# (id, make(root) -> file, command (proj, file) -> argv, expected message (regex on stderr)).
# In the messages "{f}" stands for the escaped path of the file the row writes.
Row = tuple[str, Callable[[Path], Path], str, str]

SPEC_ROWS: list[Row] = [
    # --- tags whose value does not construct
    ("int-tag-empty", lambda r: _edit(r, REQ, "notes: The", "notes: !!int\nx_: The"),
     "validate", r"{f}:10:8: error: '' read as !!int is not an integer"),
    ("float-tag", lambda r: _edit(r, REQ, "notes: The", "notes: !!float x\nx_: The"),
     "validate", r"{f}:10:8: error: 'x' read as !!float is not a number"),
    ("bool-tag-empty", lambda r: _edit(r, REQ, "notes: The", "notes: !!bool\nx_: The"),
     "validate", r"{f}:10:8: error: '' read as !!bool is not a boolean"),
    ("timestamp-tag-empty", lambda r: _edit(r, REQ, "notes: The", "notes: !!timestamp\nx_: The"),
     "validate", r"{f}:10:8: error: '' read as !!timestamp is not a date"),
    ("bad-date", lambda r: _edit(r, REQ, "notes: The", "notes: 2024-13-45\nx_: The"),
     "validate", r"{f}:10:8: error: '2024-13-45' read as !!timestamp .*month must be in"),
    ("5000-digit-int", lambda r: _edit(r, REQ, "notes: The", "notes: " + "7" * 5000 + "\nx_: The"),
     "validate", r"{f}:10:8: error: integer too large: 5000 digits"),
    ("5000-digit-int-model-show", lambda r: _edit(r, MODEL, "range_mrad: 2.0",
                                                  "range_mrad: " + "7" * 5000),
     "model show", r"{f}:\d+:\d+: error: integer too large: 5000 digits"),
    # --- recursive and bomb-shaped YAML
    ("recursive-alias", lambda r: _append(r, REQ, "extra: &x [*x]\n"),
     "validate", r"{f}:16:12: error: alias \*x refers to a node that contains it"),
    ("1000-nested-lists", lambda r: _append(r, REQ, "extra: " + "[" * 1000 + "]" * 1000 + "\n"),
     "validate", r"{f}:16:\d+: error: nesting deeper than 64 levels"),
    ("mapping-2000-deep", lambda r: _append(r, REQ, "extra: " + "{a: " * 2000 + "1"
                                            + "}" * 2000 + "\n"),
     "validate", r"{f}:16:\d+: error: nesting deeper than 64 levels"),
    ("billion-laughs-9", lambda r: _replace_file(r, REQ, _laughs(9)),
     "validate", r"{f}:\d+:\d+: error: document too large: more than 100000 values once "
                 r"aliases are expanded"),
    ("billion-laughs-run", lambda r: _replace_file(r, CASE, _laughs(9)),
     "run", r"{f}:\d+:\d+: error: document too large"),
    # --- far beyond any real spec
    ("54-MB-requirement", lambda r: _sparse(r, REQ, 54 * 1024 * 1024),
     "validate", r"{f}: error: file is 54 MiB, larger than the 1 MiB \(1048576 bytes\) limit"),
    ("54-MB-model", lambda r: _sparse(r, MODEL, 54 * 1024 * 1024),
     "model show", r"{f}: error: file is 54 MiB, larger than the 1 MiB"),
    ("huge-statement-run", lambda r: _edit(r, REQ, 'statement: "Science',
                                           'statement: "' + "x" * 70_000 + ' Science'),
     "run", r"{f}:3:12: error: value of 70\d{3} characters is longer than the limit of 65536"),
    # --- values that validated but broke run or model show
    ("duration-3601", lambda r: _edit(r, CASE, "duration_s: 320.0", "duration_s: 3601"),
     "validate", r"{f}:\d+:15: error: field 'scenario.duration_s': must be within \(0, 3600\] s"),
    ("duration-3601-run", lambda r: _edit(r, CASE, "duration_s: 320.0", "duration_s: 3601"),
     "run", r"{f}:\d+:15: error: field 'scenario.duration_s': must be within \(0, 3600\] s"),
    ("elevation-sweep-out-of-range",
     lambda r: _edit(r, CASE, "duration_s: 320.0", "duration_s: 320.0\n  elevation_deg: [10, 100]"),
     "validate", r"{f}:\d+:23: error: field 'scenario.elevation_deg\[1\]': must be within "
                 r"\[0, 90\] deg \(got 100\)$"),
    ("elevation-not-a-number", lambda r: _edit(r, CASE, "duration_s: 320.0",
                                               "duration_s: 320.0\n  elevation_deg: x"),
     "validate", r"{f}:\d+:18: error: field 'scenario.elevation_deg': expected a valid number "
                 r"or a valid list \(got 'x'\)$"),
    ("natural-frequency-1e300", lambda r: _edit(r, MODEL, "natural_frequency_rad_s: {x: 700.0",
                                                "natural_frequency_rad_s: {x: 1.0e+300"),
     "model show", r"{f}:\d+:\d+: error: field 'fsm.natural_frequency_rad_s.x': must be within "
                   r"\[10, 100000\] rad/s \(got 1e\+300\)"),
    ("damping-1e-300", lambda r: _edit(r, MODEL, "damping_ratio: {x: 0.7",
                                       "damping_ratio: {x: 1.0e-300"),
     "model show", r"{f}:\d+:\d+: error: field 'fsm.damping_ratio.x': must be within "
                   r"\[0.001, 10\] \(dimensionless\)"),
    ("detector-format-9.568e27", lambda r: _edit(r, "models/gigabit.yaml", "format_px: {x: 9568",
                                                 "format_px: {x: 9568000000000000000000000000"),
     "validate", r"{f}:\d+:\d+: error: field 'telescope.science_camera.format_px.x': must be "
                 r"within \[1, 1e6\] px"),
    ("gyro-faster-than-ticks", lambda r: _edit(r, MODEL, "rate_hz: 300.0", "rate_hz: 5000.0"),
     "model show", r"{f}:\d+:\d+: error: field 'control': .*gyro.rate_hz \(5000 Hz\) is above "
                   r"control.base_rate_hz"),
    # --- whole-file problems: no line:col
    ("binary-garbage", lambda r: _replace_file(r, REQ, bytes(range(256)) * 4),
     "validate", r"{f}: error: binary file \(it contains NUL bytes"),
    ("utf-16", lambda r: _replace_file(r, REQ, (REPO / REQ).read_text().encode("utf-16")),
     "validate", r"{f}: error: file is UTF-16 or UTF-32 text"),
    ("latin-1", lambda r: _replace_file(r, REQ, "notes: caf\xe9\n".encode("latin-1")),
     "validate", r"{f}: error: not UTF-8 text: byte 0xe9 on line 1"),
    ("directory", lambda r: (r / "requirements" / "GB-DIR-001.yaml").mkdir() or
     r / "requirements" / "GB-DIR-001.yaml",
     "validate", r"{f}: error: is a directory, not a YAML file"),
    ("model-is-a-directory", lambda r: (r / "models" / "dir.yaml").mkdir() or
     r / "models" / "dir.yaml", "model show", r"dir\.ya.*: error: model file not found"),
    # --- a control character: one located line
    ("control-character", lambda r: _edit(r, REQ, "notes: The", "notes: Th\x07e"),
     "validate", r"{f}:10:10: error: control character U\+0007 is not allowed"),
]


def _argv(command: str, proj: Path, f: Path, out: Path) -> list[str]:
    if command == "validate":
        return ["--project", str(proj), "validate"]
    if command == "run":
        return ["--project", str(proj), "run", "--out", str(out), "--no-progress"]
    if command == "model show":
        return ["--project", str(proj), "model", "show", str(f)]
    raise AssertionError(command)


def _check(code: int, err: str, pattern: str, f: Path, out: Path) -> None:
    assert code == 2, err
    assert "Traceback" not in err and "internal error" not in err, err
    assert re.search(pattern.replace("{f}", re.escape(str(f))), err, re.MULTILINE), err
    for line in err.splitlines():  # one line per diagnostic: a file's or the tool's
        assert line.startswith(("fgs-verify:", "/")), line
    assert not out.exists(), "an output was written"


@pytest.mark.parametrize("make,command,pattern", [r[1:] for r in SPEC_ROWS],
                         ids=[r[0] for r in SPEC_ROWS])
def test_bad_spec_input(proj, tmp_path, capsys, make, command, pattern):
    f = make(proj)
    out = tmp_path / "out"
    code = main(_argv(command, proj, f, out))
    err = capsys.readouterr().err
    _check(code, err, pattern, f, out)
    # one error, not also its echoes (a case linking to the unreadable requirement ...)
    assert len(re.findall(r": error: ", err)) == 1, err


# ----------------------------------------------------------------------------- telemetry

@pytest.fixture(scope="module")
def flight():
    """A short synthetic FGS-off record (FSC1, FSC2, GYRO)."""
    model = load_model(REPO / "models" / "superbit.yaml").spec
    return synthesize_flight(model, duration_s=20.0, seed=3)


def _npz_arrays(tel, tmp: Path) -> dict[str, np.ndarray]:
    p = tmp / "ok.npz"
    write_telemetry(tel, p)
    with np.load(p) as z:
        return {k: z[k] for k in z.files}


def _header(arrays: dict) -> dict:
    return json.loads(str(arrays["header_json"]))


def _with_header(arrays: dict, change: Callable[[dict], object]) -> dict:
    h = _header(arrays)
    new = change(h)
    return dict(arrays, header_json=np.array(json.dumps(h if new is None else new)))


def _savez(path: Path, arrays: dict) -> Path:
    np.savez(path, **arrays)
    return path


def _csv_with(tel, tmp: Path, sensor: str, index: int, column: int, value: str) -> Path:
    """The CSV of ``tel`` with one cell of ``sensor``'s ``index``-th row replaced."""
    p = tmp / "t.csv"
    write_telemetry(tel, p)
    lines = p.read_text().splitlines()
    rows = [i for i, ln in enumerate(lines) if ln.startswith(sensor + ",")]
    cells = lines[rows[index]].split(",")
    cells[column] = value
    lines[rows[index]] = ",".join(cells)
    p.write_text("\n".join(lines) + "\n")
    return p


def _line_of(p: Path, sensor: str, index: int) -> int:
    lines = p.read_text().splitlines()
    return [i for i, ln in enumerate(lines) if ln.startswith(sensor + ",")][index] + 1


def _truncated(tel, tmp: Path) -> Path:
    p = tmp / "cut.npz"
    write_telemetry(tel, p)
    data = p.read_bytes()
    p.write_bytes(data[: len(data) // 2])
    return p


def _forged_size(tel, tmp: Path, size: int) -> Path:
    """An NPZ whose zip directory says one member expands to ``size`` bytes (a 'zip bomb' as
    the reader sees it: the sizes come from the directory)."""
    p = tmp / "bomb.npz"
    write_telemetry(tel, p)
    data = bytearray(p.read_bytes())
    central = data.find(b"PK\x01\x02")            # first central-directory record
    local = 0                                      # its local header is the first one
    struct.pack_into("<I", data, central + 24, size)
    struct.pack_into("<I", data, local + 22, size)
    p.write_bytes(bytes(data))
    return p


def _deflate_bomb(tmp: Path, n_bytes: int) -> Path:
    """An NPZ with one array of ``n_bytes`` zeros, stored deflated (a real, small bomb)."""
    p = tmp / "zeros.npz"
    with zipfile.ZipFile(p, "w", compression=zipfile.ZIP_DEFLATED) as z:
        with z.open("FSC1.xy.npy", "w", force_zip64=True) as fh:
            hdr = io.BytesIO()
            np.lib.format.write_array_header_1_0(
                hdr, {"descr": "<f8", "fortran_order": False, "shape": (n_bytes // 16, 2)})
            fh.write(hdr.getvalue())
            chunk = bytes(1 << 20)
            for _ in range(n_bytes >> 20):
                fh.write(chunk)
    return p


def _complex(arrays: dict) -> dict:
    xy = arrays["FSC1.xy"].astype(complex)
    xy[3, 0] += 2j
    return dict(arrays, **{"FSC1.xy": xy})


def _objects(arrays: dict) -> dict:
    return dict(arrays, **{"FSC1.t_s": arrays["FSC1.t_s"].astype(object)})


def _huge_shape(tel, tmp: Path) -> Path:
    """An NPZ whose FSC1.t_s header announces 10^12 samples the member does not hold."""
    arrays = _npz_arrays(tel, tmp)
    p = tmp / "shape.npz"
    with zipfile.ZipFile(p, "w") as z:
        for name, a in arrays.items():
            buf = io.BytesIO()
            if name == "FSC1.t_s":
                np.lib.format.write_array_header_1_0(
                    buf, {"descr": "<f8", "fortran_order": False, "shape": (10**12,)})
                buf.write(a.tobytes())
            else:
                np.lib.format.write_array(buf, a)
            z.writestr(name + ".npy", buf.getvalue())
    return p


# (id, make(tel, tmp) -> (file, expected regex; "{f}" = the file, "{line}" filled by make))
TEL_ROWS: list[tuple[str, Callable]] = [
    ("header-is-a-list", lambda tel, tmp: (_savez(tmp / "h.npz", dict(
        _npz_arrays(tel, tmp), header_json=np.array("[1, 2]"))),
        r"{f}: column 'header_json': must be a JSON object")),
    ("header-is-a-number", lambda tel, tmp: (_savez(tmp / "h.npz", dict(
        _npz_arrays(tel, tmp), header_json=np.array("3"))),
        r"{f}: column 'header_json': must be a JSON object")),
    ("sensors-not-a-list", lambda tel, tmp: (_savez(tmp / "h.npz", _with_header(
        _npz_arrays(tel, tmp), lambda h: h.update(sensors="FSC1"))),
        r"{f}: column 'header_json.sensors': must be a list")),
    ("sensor-not-an-object", lambda tel, tmp: (_savez(tmp / "h.npz", _with_header(
        _npz_arrays(tel, tmp), lambda h: h.update(sensors=[1, 2]))),
        r"{f}: column 'header_json.sensors\[0\]': must be an object")),
    ("sensor-name-null", lambda tel, tmp: (_savez(tmp / "h.npz", _with_header(
        _npz_arrays(tel, tmp), lambda h: h["sensors"][0].update(name=None))),
        r"{f}: column 'header_json.sensors\[0\].name': must be a non-empty string")),
    ("metadata-a-list", lambda tel, tmp: (_savez(tmp / "h.npz", _with_header(
        _npz_arrays(tel, tmp), lambda h: h.update(metadata=[1]))),
        r"{f}: column 'header_json.metadata': must be an object")),
    ("synthetic-as-string", lambda tel, tmp: (_savez(tmp / "h.npz", _with_header(
        _npz_arrays(tel, tmp), lambda h: h.update(synthetic="false"))),
        r"{f}: column 'header_json.synthetic': must be true or false \(a JSON boolean\), "
        r"got 'false'")),
    ("pixel-scale-as-string", lambda tel, tmp: (_savez(tmp / "h.npz", _with_header(
        _npz_arrays(tel, tmp), lambda h: h.update(pixel_scale_arcsec_per_px="0.17"))),
        r"{f}: column 'header_json.pixel_scale_arcsec_per_px': must be a positive number")),
    ("truncated-npz", lambda tel, tmp: (_truncated(tel, tmp),
                                        r"{f}: (error: )?truncated or damaged NPZ")),
    ("complex-values", lambda tel, tmp: (_savez(tmp / "c.npz", _complex(_npz_arrays(tel, tmp))),
                                         r"{f}: column 'FSC1.xy': holds complex numbers")),
    ("object-array", lambda tel, tmp: (_savez(tmp / "o.npz", _objects(_npz_arrays(tel, tmp))),
                                       r"{f}: column 'FSC1.t_s': holds Python objects")),
    ("header-announces-1e12-samples", lambda tel, tmp: (
        _huge_shape(tel, tmp), r"{f}: column 'FSC1.t_s': header announces 7.28 TiB of data "
                               r"but the member holds")),
    ("zip-directory-3-GiB", lambda tel, tmp: (_forged_size(tel, tmp, 3 * 1024 ** 3),
                                              r"{f}: the arrays expand to 3 GiB \(zip "
                                              r"directory\), more than the limit of 512 MiB")),
    ("value-1e308-csv", lambda tel, tmp: (
        p := _csv_with(tel, tmp, "FSC1", 5, 2, "1e308"),
        rf"{{f}}:{_line_of(p, 'FSC1', 5)}: column 'x': sensor FSC1: \|x\| = 1e\+308 px exceeds "
        r"the limit of 1e\+06 px")),
    ("value-1e308-gyro-deg-per-s", lambda tel, tmp: (
        p := _csv_with(tel, tmp, "GYRO", 9, 3, "1e308"),
        rf"{{f}}:{_line_of(p, 'GYRO', 9)}: column 'y': sensor GYRO: \|y\| = 1e\+308 arcsec/s "
        r"exceeds the limit")),
    ("time-stamp-1e7", lambda tel, tmp: (
        p := _csv_with(tel, tmp, "FSC2", -1, 1, "1e7"),
        rf"{{f}}:{_line_of(p, 'FSC2', -1)}: column 't_s': sensor FSC2: t_s = 10000000.0 is "
        r"[\d.e+]+ s after the first sample; one record spans at most 86400 s")),
    ("time-stamp-1e300", lambda tel, tmp: (
        p := _csv_with(tel, tmp, "FSC2", -1, 1, "1e300"),
        rf"{{f}}:{_line_of(p, 'FSC2', -1)}: column 't_s': sensor FSC2: time stamp 1e\+300 s is "
        r"beyond")),
]


@pytest.mark.parametrize("make", [r[1] for r in TEL_ROWS], ids=[r[0] for r in TEL_ROWS])
def test_bad_telemetry_flight_analyze(tmp_path, capsys, flight, make):
    f, pattern = make(flight, tmp_path)
    plots = tmp_path / "plots"
    code = main(["flight", "analyze", str(f), "--plot", str(plots)])
    _check(code, capsys.readouterr().err, pattern, f, plots)


@pytest.mark.parametrize("row", ["truncated-npz", "synthetic-as-string", "time-stamp-1e7",
                                 "zip-directory-3-GiB"])
def test_bad_telemetry_replayed_by_simulate(tmp_path, capsys, flight, row):
    f, pattern = dict(TEL_ROWS)[row](flight, tmp_path)
    plots = tmp_path / "plots"
    code = main(["--project", str(REPO), "simulate", "--model", "superbit", "--disturbance",
                 str(f), "--duration", "5", "--settle", "1", "--plot", str(plots)])
    _check(code, capsys.readouterr().err, pattern, f, plots)


def test_a_real_deflate_bomb_is_refused_before_it_is_expanded(tmp_path, capsys, monkeypatch):
    """Honest zip sizes (16 MiB of zeros in a 16 kB file) against a lowered limit: the
    directory is read, the array never is."""
    from fgs_verify.disturbance import telemetry_npz

    monkeypatch.setattr(telemetry_npz, "MAX_FILE_BYTES", 8 * 1024 * 1024)
    f = _deflate_bomb(tmp_path, 16 * 1024 * 1024)
    assert f.stat().st_size < 100_000
    code = main(["flight", "analyze", str(f)])
    _check(code, capsys.readouterr().err, r"{f}: the arrays expand to 16 MiB \(zip directory\)"
                                          r", more than the limit of 8 MiB", f, tmp_path / "x")


def test_limits_leave_the_shipped_inputs_valid(capsys):
    """The ranges are generous: the shipped project validates with no error."""
    assert main(["--project", str(REPO), "validate"]) == 0, capsys.readouterr().err


# ----------------------------------------------------------------------------- what validates runs

def _numeric_leaves(schema: dict, defs: dict, path: str = "", seen: frozenset = frozenset()):
    """(dotted path, JSON schema) of every number / integer a document can hold."""
    if "$ref" in schema:
        name = schema["$ref"].split("/")[-1]
        if name in seen:
            return
        yield from _numeric_leaves(defs[name], defs, path, seen | {name})
        return
    for key in ("anyOf", "allOf", "oneOf"):
        for sub in schema.get(key, []):
            yield from _numeric_leaves(sub, defs, path, seen)
    kind = schema.get("type")
    if kind in ("number", "integer") and "const" not in schema:  # not schema_version: 1
        yield path, schema
    for name, sub in schema.get("properties", {}).items():
        yield from _numeric_leaves(sub, defs, f"{path}.{name}" if path else name, seen)
    if isinstance(schema.get("items"), dict):
        yield from _numeric_leaves(schema["items"], defs, path + "[]", seen)
    if isinstance(schema.get("additionalProperties"), dict):
        yield from _numeric_leaves(schema["additionalProperties"], defs, path + ".*", seen)


@pytest.mark.parametrize("schema_name", ["ModelSpec", "Scenario"])
def test_every_numeric_field_states_its_range_and_unit(schema_name):
    """Each number a model or a scenario holds has both bounds and a description that
    states them (with the unit, or 'dimensionless')."""
    from fgs_verify.spec.model import ModelSpec
    from fgs_verify.verify.schema import Scenario

    schema = {"ModelSpec": ModelSpec, "Scenario": Scenario}[schema_name].model_json_schema()
    leaves = list(_numeric_leaves(schema, schema.get("$defs", {})))
    assert len(leaves) > (60 if schema_name == "ModelSpec" else 3)
    for path, s in leaves:
        assert {"minimum", "exclusiveMinimum"} & set(s), path
        assert {"maximum", "exclusiveMaximum"} & set(s), path
        assert "valid [" in s.get("description", "") or "valid (" in s.get("description", ""), path


def _fsm_variant(**fsm) -> object:
    from fgs_verify.plant.fsm import build_fsm

    spec = load_model(REPO / "models" / "superbit.yaml").spec.fsm
    return build_fsm(spec.model_copy(update=fsm), (13141.0, 8558.0))


@pytest.mark.parametrize("zeta,omega", [(5.0, 100.0), (10.0, 1.0e4), (0.05, 700.0)])
def test_step_figures_at_the_damping_extremes_match_python_control(zeta, omega):
    """The step record is long enough for a heavily or lightly damped FSM (it used to end
    before the response settled: IndexError in ``model show``)."""
    import control as ct

    from fgs_verify.plant.step_response import step_figures
    from fgs_verify.spec.plant import DampingRatio, NaturalFrequency

    fsm = _fsm_variant(damping_ratio=DampingRatio(x=zeta, y=zeta),
                       natural_frequency_rad_s=NaturalFrequency(x=omega, y=omega))
    figs = step_figures(fsm, 0)
    sys = ct.ss(fsm.a, fsm.b, np.array([[1.0, 0, 0, 0], [0, 0, 1.0, 0]]), 0)[0, 0]
    decay = float(np.min(-np.linalg.eigvals(fsm.a).real))
    t = np.linspace(0.0, 12.0 / decay, 200_001)
    info = ct.step_info(sys, T=t, SettlingTimeThreshold=0.02)
    dt = t[1] - t[0]
    assert figs.settling_time_2pct_s == pytest.approx(info["SettlingTime"], rel=2e-3, abs=3 * dt)
    assert figs.rise_time_s == pytest.approx(info["RiseTime"], rel=2e-3, abs=3 * dt)


@pytest.mark.parametrize("edit", [
    ("damping_ratio: {x: 0.7, y: 0.7}", "damping_ratio: {x: 0.001, y: 10.0}"),
    ("natural_frequency_rad_s: {x: 700.0, y: 700.0}",
     "natural_frequency_rad_s: {x: 10.0, y: 1.0e+5}"),
    ("rate_hz: 300.0", "rate_hz: 1000.0"),
    ("anti_windup_tracking_s: 0.01", "anti_windup_tracking_s: 0.001"),
], ids=["damping-ends", "frequency-ends", "gyro-at-tick-rate", "bleed-one-period"])
def test_model_at_the_ends_of_its_ranges_shows_and_simulates(proj, tmp_path, capsys, edit):
    f = _edit(proj, MODEL, *edit)
    assert main(["model", "show", str(f), "--json"]) == 0, capsys.readouterr().err
    json.loads(capsys.readouterr().out)
    code = main(["simulate", "--model", str(f), "--duration", "3", "--settle", "1", "--json"])
    assert code == 0, capsys.readouterr().err
    out = json.loads(capsys.readouterr().out)
    assert np.isfinite(out["residual_rms_mas"]["x"]) and np.isfinite(out["residual_rms_mas"]["y"])


def test_a_case_longer_than_the_tick_limit_at_its_base_rate_is_invalid(proj, capsys):
    """3600 s validates at 1 kHz; at 10 kHz the simulator's 3.6 M ticks allow 360 s."""
    _edit(proj, "models/gigabit.yaml", "base_rate_hz: 1000", "base_rate_hz: 10000")
    f = _edit(proj, CASE, "duration_s: 320.0", "duration_s: 400.0")
    code = main(["--project", str(proj), "validate"])
    err = capsys.readouterr().err
    assert code == 2
    assert re.search(re.escape(str(f)) + r":\d+:15: error: duration_s = 400 s at base_rate_hz = "
                     r"10000 Hz is 4e\+06 ticks, more than the simulator's limit of 3600000 "
                     r"\(at most 360 s at this rate\)", err), err
