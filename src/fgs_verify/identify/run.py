"""Which identifications a telemetry file's sensors allow, and the checks on every record.

* ``fsm_command`` + ``fsm_angle``: the FSM (:mod:`.fsm`);
* a ``gyro`` alone (static bench record, ``meta fgs: bench`` or no FSC): its noise
  (:mod:`.gyro`);
* FSCs (``meta fgs: off`` or absent): the FSC parameters (:mod:`.fsc`), and the
  disturbance spectrum (:mod:`.disturbance`); an FGS-on record (``meta fgs: on``) informs
  the FSC frame rate and noise only (the centroid is then the residual, not the jitter).

A file that informs nothing raises :class:`IdentificationError` naming it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..disturbance.telemetry import read_telemetry
from ..disturbance.telemetry_model import Telemetry
from ..spec.loader import LoadedModel
from .result import Identified, IdentificationError, Source


@dataclass
class FileReport:
    """What one file gave: parameters, the time taken (s), notes and repairs."""

    path: Path
    source: Source
    parameters: list[Identified] = field(default_factory=list)
    seconds: dict[str, float] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    repairs: list[str] = field(default_factory=list)
    held_out: bool = False


def _check_values(path, tel: Telemetry) -> None:
    for s in tel.sensors:
        if not np.all(np.isfinite(s.xy)):
            raise IdentificationError(f"{path}: sensor {s.name} has non-finite values")
        if s.samples > 1 and np.all(s.xy == s.xy[0]):
            raise IdentificationError(f"{path}: sensor {s.name} is constant over the record; "
                                      "it cannot inform any parameter")


def identify_file(path: str | Path, base: LoadedModel) -> FileReport:
    """Identify what ``path`` allows against ``base`` (module docstring)."""
    p = Path(path)
    load = read_telemetry(p)
    tel = load.telemetry
    rep = FileReport(p, Source.of(p, tel.synthetic), repairs=list(load.repairs))
    if tel.metadata.get("use", "").strip().lower() == "validation":
        rep.held_out = True
        rep.notes.append(f"{p}: 'meta use: validation': held out for validation (model "
                         "validate --data), not used for identification")
        return rep
    _check_values(p, tel)
    spec = base.spec
    cmd, ang = tel.of_kind("fsm_command"), tel.of_kind("fsm_angle")
    fgs = tel.metadata.get("fgs", "").strip().lower()
    done = False
    if cmd or ang:
        if not (cmd and ang):
            raise IdentificationError(f"{p}: an FSM record needs both an fsm_command and an "
                                      "fsm_angle sensor; found only "
                                      f"{'fsm_command' if cmd else 'fsm_angle'}")
        from .fsm import fit_fsm, fsm_parameters

        t0 = time.perf_counter()
        fit = fit_fsm(p, cmd[0].t_s, cmd[0].xy, ang[0].t_s, ang[0].xy, spec.fsm)
        rep.parameters += fsm_parameters(fit)
        rep.seconds["fsm"] = time.perf_counter() - t0
        done = True
    if tel.gyros and not tel.fsc:
        from .gyro import fit_allan, gyro_parameters

        t0 = time.perf_counter()
        g = tel.gyros[0]
        base_hz = spec.sensors.gyro.rate_hz
        rec_hz = (g.samples - 1) / float(g.t_s[-1] - g.t_s[0])
        if base_hz and abs(rec_hz - base_hz) > 0.01 * base_hz:
            rep.notes.append(f"{p}: the record's gyro rate differs from the base model's "
                             f"{spec.sensors.gyro.rate_hz:g} Hz; the noise densities are "
                             "rate-independent and are used as they are")
        fit = fit_allan(g.t_s, g.xy, p)
        rep.parameters += gyro_parameters(fit, float(g.t_s[-1] - g.t_s[0]))
        rep.seconds["gyro"] = time.perf_counter() - t0
        done = True
    if tel.fsc:
        from .fsc import centroid_noise_parameters, frame_rate_parameters, latency_parameters

        t0 = time.perf_counter()
        fsc = spec.sensors.fsc
        rep.parameters += frame_rate_parameters(p, tel, fsc)
        rep.parameters += centroid_noise_parameters(p, tel, fsc)
        if fgs != "on":
            rep.parameters += latency_parameters(p, tel, fsc)
        rep.seconds["fsc"] = time.perf_counter() - t0
        if fgs == "on":
            rep.notes.append(f"{p}: FGS-on record: the disturbance and the latency are not "
                             "identified from it (the centroid is the closed-loop residual)")
        else:
            from .disturbance import disturbance_parameters, fit_whittle

            t0 = time.perf_counter()
            elev = float(tel.metadata.get("elevation_deg", spec.disturbance.default_elevation_deg))
            if "elevation_deg" not in tel.metadata:
                rep.notes.append(f"{p}: no 'meta elevation_deg'; the base model's default "
                                 f"elevation {elev:g} deg is assumed for the record")
            fit = fit_whittle(p, tel, spec.disturbance, exposure_s=fsc.exposure_s)
            rep.parameters += disturbance_parameters(p, fit, spec, elev)
            rep.seconds["disturbance"] = time.perf_counter() - t0
        done = True
    if not done:
        kinds = ", ".join(sorted({s.kind for s in tel.sensors}))
        raise IdentificationError(f"{p}: sensors of kind {kinds} inform no parameter (need "
                                  "fsm_command + fsm_angle, a static gyro, or FSC centroids)")
    rep.parameters = [q.with_source(rep.source) for q in rep.parameters]
    return rep


def identify_files(paths, base: LoadedModel) -> list[FileReport]:
    """:func:`identify_file` for each path (held-out validation records included, with
    ``held_out`` set and no parameters); a parameter identified by two files is an error
    (which record should win is the user's choice)."""
    every = [identify_file(p, base) for p in paths]
    reports = [r for r in every if not r.held_out]
    if not reports:
        raise IdentificationError(f"{every[0].path}: every record given is held out for "
                                  "validation ('meta use: validation'); give a record to "
                                  "identify from")
    seen: dict[str, Path] = {}
    for r in reports:
        for q in r.parameters:
            if q.path in seen:
                raise IdentificationError(f"{r.path}: {q.path} is also identified from "
                                          f"{seen[q.path]}; identify from one record per "
                                          "parameter")
            seen[q.path] = r.path
    names = [r.source.file for r in reports]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise IdentificationError(f"two data files share the name {dup[0]}; rename one")
    return every


__all__ = ["FileReport", "identify_file", "identify_files"]
