"""Bounded, typed reading of the NPZ telemetry container (format: ``telemetry`` module).

:func:`read_npz_arrays` never lets a file decide how much memory is taken: the sizes in the
zip directory and in each ``.npy`` header are checked against
:data:`~fgs_verify.disturbance.telemetry_model.MAX_FILE_BYTES` and against each other before
an array is read, and only plain numeric (and, for ``format`` / ``header_json``, text)
arrays are accepted: no pickled objects, no complex numbers (their imaginary part would be
lost). :func:`npz_header` checks the JSON header's shape and types field by field. Every
problem is a :class:`~fgs_verify.errors.TelemetryError` naming the array or header field.
"""

from __future__ import annotations

import json
import math
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.lib import format as npy_format

from ..spec.limits import size_text
from .telemetry_model import KINDS, MAX_FILE_BYTES, MAX_SAMPLES, kind_units, telemetry_error

#: Most arrays in one NPZ file (two per sensor plus the header).
MAX_MEMBERS = 1000
#: Arrays that hold text; every other array holds numbers.
TEXT_ARRAYS = ("format", "header_json")
_READ_ERRORS = (zipfile.BadZipFile, zlib.error, EOFError, ValueError, OSError,
                NotImplementedError, RuntimeError)


def _open_zip(path: Path) -> zipfile.ZipFile:
    try:
        return zipfile.ZipFile(path)
    except FileNotFoundError:
        raise telemetry_error(path, None, None, "file not found") from None
    except IsADirectoryError:
        raise telemetry_error(path, None, None, "is a directory, not a telemetry file") from None
    except zipfile.BadZipFile as exc:
        with path.open("rb") as fh:
            head = fh.read(4)
        if head.startswith(b"PK"):
            raise telemetry_error(path, None, None, f"truncated or damaged NPZ (zip) file: "
                                                    f"{exc}") from None
        raise telemetry_error(path, None, None, "not an NPZ file (not a zip archive written "
                                                "by numpy.savez); write .npz with fgs-verify "
                                                "flight synth or numpy.savez, or use "
                                                ".csv") from None
    except OSError as exc:
        raise telemetry_error(path, None, None, f"cannot read file: "
                                                f"{exc.strerror or exc}") from None


def _check_header(path: Path, name: str, fh, member_bytes: int) -> tuple[int, ...]:
    """Read the ``.npy`` header of member ``name`` and refuse what must not be loaded."""
    version = npy_format.read_magic(fh)
    if version == (1, 0):
        shape, _, dtype = npy_format.read_array_header_1_0(fh)
    elif version == (2, 0):
        shape, _, dtype = npy_format.read_array_header_2_0(fh)
    else:
        raise telemetry_error(path, None, name, f".npy format version {version} is not "
                                                "supported (numpy.savez writes 1.0 or 2.0)")
    if dtype.hasobject:
        raise telemetry_error(path, None, name, "holds Python objects (pickled data is never "
                                                "loaded); store plain numbers")
    if dtype.kind == "c":
        raise telemetry_error(path, None, name, f"holds complex numbers ({dtype}); telemetry "
                                                "values are real (the imaginary part would be "
                                                "lost)")
    wanted = "U" if name in TEXT_ARRAYS else "fiu"
    if dtype.kind not in wanted:
        what = "text" if name in TEXT_ARRAYS else "real numbers"
        raise telemetry_error(path, None, name, f"has dtype {dtype}; expected {what}")
    nbytes = math.prod(shape) * dtype.itemsize
    if nbytes > member_bytes:
        raise telemetry_error(path, None, name, f"header announces {size_text(nbytes)} of data "
                                                f"but the member holds {size_text(member_bytes)}"
                                                " (damaged file)")
    return tuple(shape)


def read_npz_arrays(path: Path) -> dict[str, np.ndarray]:
    """Every ``NAME.npy`` member of the NPZ file ``path`` as an array, keyed by ``NAME``."""
    with _open_zip(path) as zf:
        infos = [i for i in zf.infolist() if not i.is_dir()]
        if len(infos) > MAX_MEMBERS:
            raise telemetry_error(path, None, None, f"{len(infos)} arrays, more than the limit "
                                                    f"of {MAX_MEMBERS}")
        total = sum(i.file_size for i in infos)
        if total > MAX_FILE_BYTES:
            raise telemetry_error(path, None, None, f"the arrays expand to {size_text(total)} "
                                                    f"(zip directory), more than the limit of "
                                                    f"{size_text(MAX_FILE_BYTES)} for a "
                                                    "telemetry file; split the record")
        names = [i.filename[:-4] if i.filename.endswith(".npy") else i.filename for i in infos]
        samples = 0
        for info, name in zip(infos, names, strict=True):
            try:
                with zf.open(info) as fh:
                    shape = _check_header(path, name, fh, info.file_size)
            except _READ_ERRORS as exc:
                raise _damaged(path, name, exc) from None
            if name.endswith(".t_s"):
                samples += shape[0] if shape else 1
        if samples > MAX_SAMPLES:   # refused before any array is read
            raise telemetry_error(path, None, None, f"{samples} samples, more than the limit "
                                                    f"of {MAX_SAMPLES} per telemetry file; "
                                                    "split the record")
        arrays: dict[str, np.ndarray] = {}
        for info, name in zip(infos, names, strict=True):
            try:
                with zf.open(info) as fh:
                    arrays[name] = npy_format.read_array(fh, allow_pickle=False)
            except _READ_ERRORS as exc:
                raise _damaged(path, name, exc) from None
    return arrays


def _damaged(path, name: str, exc: Exception):
    return telemetry_error(path, None, name, f"cannot read the array (truncated or damaged "
                                             f"file?): {exc}")


@dataclass
class NpzHeader:
    """The checked fields of ``header_json``; ``sensors``: (name, kind, unit)."""

    synthetic: bool
    pixel_scale: float | None
    sensors: list[tuple[str, str, str]] = field(default_factory=list)
    metadata: dict[str, str] = field(default_factory=dict)


def _field_error(path, key: str, msg: str):
    return telemetry_error(path, None, f"header_json.{key}", msg)


def _sensor(path, i: int, decl) -> tuple[str, str, str]:
    key = f"sensors[{i}]"
    if not isinstance(decl, dict):
        raise _field_error(path, key, f"must be an object {{name, kind, unit}}, got "
                                      f"{type(decl).__name__}")
    name, kind, unit = (decl.get(k) for k in ("name", "kind", "unit"))
    if not isinstance(name, str) or not name.strip():
        raise _field_error(path, f"{key}.name", f"must be a non-empty string, got {name!r}")
    if kind not in KINDS:
        raise _field_error(path, f"{key}.kind", f"sensor {name}: kind must be one of "
                                                f"{', '.join(KINDS)}, got {kind!r}")
    valid = kind_units(kind)
    if unit not in valid:
        raise _field_error(path, f"{key}.unit", f"sensor {name}: wrong unit {unit!r} for a "
                                                f"{kind}; valid: {', '.join(valid)}")
    return name, kind, unit


def npz_header(path, text: str) -> NpzHeader:
    """Parse and type-check ``header_json`` (see the format in the ``telemetry`` module)."""
    try:
        h = json.loads(text)
    except (json.JSONDecodeError, RecursionError) as exc:
        raise telemetry_error(path, None, "header_json",
                              f"missing or invalid header: {str(exc)[:200]}") from None
    if not isinstance(h, dict):
        raise telemetry_error(path, None, "header_json", f"must be a JSON object with "
                                                         f"synthetic, sensors, ...; got "
                                                         f"{type(h).__name__}")
    synthetic = h.get("synthetic")
    if not isinstance(synthetic, bool):
        raise _field_error(path, "synthetic", f"must be true or false (a JSON boolean), got "
                                              f"{synthetic!r}")
    scale = h.get("pixel_scale_arcsec_per_px")
    if scale is not None and (isinstance(scale, bool) or not isinstance(scale, (int, float))
                              or not math.isfinite(scale) or scale <= 0):
        raise _field_error(path, "pixel_scale_arcsec_per_px", f"must be a positive number "
                                                              f"(arcsec/px), got {scale!r}")
    sensors = h.get("sensors", [])
    if not isinstance(sensors, list):
        raise _field_error(path, "sensors", f"must be a list of {{name, kind, unit}}, got "
                                            f"{type(sensors).__name__}")
    decls = [_sensor(path, i, d) for i, d in enumerate(sensors)]
    names = [d[0] for d in decls]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise _field_error(path, "sensors", f"sensor name(s) declared twice: {', '.join(dup)}")
    meta = h.get("metadata", {})
    if not isinstance(meta, dict):
        raise _field_error(path, "metadata", f"must be an object of text values, got "
                                             f"{type(meta).__name__}")
    return NpzHeader(synthetic=synthetic, pixel_scale=None if scale is None else float(scale),
                     sensors=decls, metadata={str(k): str(v) for k, v in meta.items()})


__all__ = ["MAX_MEMBERS", "NpzHeader", "npz_header", "read_npz_arrays"]
