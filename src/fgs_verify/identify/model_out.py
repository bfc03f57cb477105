"""The identified model: the base model's document with the identified values in place and
a ``pedigree`` record for each (source file relative to the written model, sha256, method,
95 % interval, fit quality, date), written atomically as YAML.

The FSM natural frequency identified is the *effective* one (what the plant runs at), so
the written ``fsm.natural_frequency_scale`` is ``{factor: 1, direction: multiply}``: a base
model that scales its reference frequency (gigabit.yaml's x1.5) does not scale the
identified value a second time.
"""

from __future__ import annotations

import datetime as _dt
import os
import re
import tempfile
from pathlib import Path

import yaml

from ..spec.loader import LoadedModel
from ..spec.model import ModelSpec
from ..spec.overrides import Override, override_data, parse_path
from ..spec.validation import validate_document
from ..spec.yaml_source import YamlDocument
from .result import Identified, IdentificationError


def _relative(source_path: Path, out: Path) -> str:
    try:
        return os.path.relpath(source_path.resolve(), out.resolve().parent)
    except ValueError:       # another drive (Windows)
        return str(source_path.resolve())


def identified_data(base: LoadedModel, params: list[Identified], out: Path,
                    source_paths: dict[str, Path], *, date: str | None = None) -> dict:
    """The new model document's data (see module); ``source_paths``: file name -> path."""
    data = override_data(base.document.data, ())
    written = [p for p in params if p.written]
    ovs = [Override(parse_path(p.path), _plain(p.value)) for p in written]
    if any(p.path.startswith("fsm.natural_frequency_rad_s.") for p in written):
        eff = base.spec.fsm.effective_natural_frequency_rad_s
        ovs[:0] = [Override(("fsm", "natural_frequency_rad_s", "x"), eff[0]),
                   Override(("fsm", "natural_frequency_rad_s", "y"), eff[1]),
                   Override(("fsm", "natural_frequency_scale"),
                            {"factor": 1.0, "direction": "multiply"})]
    data = override_data(data, ovs)
    stem = re.sub(r"[^A-Za-z0-9_.-]", "-", out.stem) or "identified"
    data["name"] = stem
    data["description"] = (f"{base.spec.name} with parameters identified from measured data "
                           f"by fgs-verify identify ({', '.join(sorted(source_paths))}). "
                           + str(base.spec.description or ""))
    date = date or _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    ped = dict(data.get("pedigree") or {})
    entries = dict(ped.get("parameters") or {})
    if any(p.path.startswith("fsm.natural_frequency_rad_s.") for p in written):
        fsm_src = next(p.source for p in written
                       if p.path.startswith("fsm.natural_frequency_rad_s."))
        entries["fsm.natural_frequency_scale"] = {
            "pedigree": "identified", "method": "set to 1: the identified natural frequency "
                                                "is the effective one", "date": date,
            "source": _relative(source_paths[fsm_src.file], out), "sha256": fsm_src.sha256,
            "synthetic": fsm_src.synthetic}
    for p in params:
        src = p.source
        rec = {"pedigree": "identified", "method": p.method,
               "interval_95": [_plain(p.interval[0]), _plain(p.interval[1])], "unit": p.unit,
               "quality": {k: _plain(v) for k, v in p.quality.items()}, "date": date}
        if src is not None:
            rec.update(source=_relative(source_paths[src.file], out), sha256=src.sha256,
                       synthetic=src.synthetic)
        if not p.written:
            rec["quality"]["written_to_model"] = "no"
            if p.note:
                rec["quality"]["note"] = p.note
            rec["quality"]["value"] = _plain(p.value)
        entries[p.path] = rec
    ped["parameters"] = entries
    ped.setdefault("default", "assumption")
    data["pedigree"] = ped
    return data


def _plain(v):
    """numpy scalars -> Python floats / ints (YAML-safe); others unchanged."""
    if hasattr(v, "item"):
        return v.item()
    return v


def check_model(data: dict, out: Path) -> ModelSpec:
    """Validate the new model before it is written (a located SpecError otherwise)."""
    try:
        return validate_document(YamlDocument(path=str(out), data=data), ModelSpec)
    except Exception as exc:     # SpecError from the schema: an identified value out of range
        raise IdentificationError(f"{out}: the identified model does not validate: "
                                  f"{exc}") from None


def write_model(data: dict, out: Path, header: str) -> None:
    """Write ``data`` as YAML to ``out`` atomically (temporary file, then rename)."""
    text = header + yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100)
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", dir=out.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


__all__ = ["check_model", "identified_data", "write_model"]
