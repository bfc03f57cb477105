"""``fgs-verify identify``: calibrate a model from measured telemetry (issue 21)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .common import print_json


def register(sub) -> None:
    p = sub.add_parser(
        "identify", help="identify model parameters from telemetry and write the model",
        description="Read telemetry files (fgs-verify telemetry v1, .csv or .npz) and identify "
                    "what each file's sensors allow: the FSM (fsm_command + fsm_angle bench "
                    "record: natural frequency, damping, cross-coupling, delay), the gyro "
                    "noise (static gyro record: Allan variance), the FSC (frame rate, centroid "
                    "noise from FSC1-FSC2, latency from the lag to the gyro) and the "
                    "disturbance spectrum (FGS-off FSC record: Whittle fit). Writes the base "
                    "model with the identified values and their pedigree (source file, sha256, "
                    "method, 95 % interval, fit quality, date) to --out. A record that cannot "
                    "inform its parameters: exit 2, nothing written.")
    p.add_argument("data", nargs="*", metavar="DATA", help="telemetry files (.csv or .npz)")
    p.add_argument("--base", default="superbit", metavar="MODEL",
                   help="base model name or YAML path (default: superbit)")
    p.add_argument("--out", metavar="FILE.yaml", help="the identified model file to write")
    p.add_argument("--json", action="store_true",
                   help="print every identified parameter (dotted --set path, value, unit, "
                        "95 %% interval, method, fit quality, source) as JSON")
    p.add_argument("--example-data", metavar="DIR", default=None,
                   help="instead: write synthetic example records of the base model into DIR "
                        "(fsm_bench.npz, gyro_static.npz, flight_off.npz, flight_val.npz, "
                        "flight_on.npz: FGS on, the model's default controller; "
                        "synthetic: true)")
    p.add_argument("--seed", type=int, default=0, metavar="N",
                   help="seed of the example data (default: 0)")
    p.add_argument("--gyro-duration", type=float, default=7200.0, metavar="S",
                   help="length of the example static gyro record, s (default: 7200)")
    p.set_defaults(func=_identify)


#: The example FGS-on record's seed is ``--seed`` + this: independent of the runs that
#: validate against it (seeds 0 .. runs-1 by default).
FGS_ON_SEED_OFFSET = 1000


def _held_out(tel):
    import dataclasses

    return dataclasses.replace(tel, metadata={**tel.metadata, "use": "validation"})


def _examples(args, base) -> int:
    from ..disturbance.synthetic import synthesize_flight
    from ..disturbance.telemetry import write_telemetry
    from ..errors import BuildError
    from ..identify.synth import fsm_bench, gyro_static
    from ..validation.fgs_on import synthetic_fgs_on_record

    if args.seed < 0:
        raise BuildError(f"--seed must be a non-negative integer, got {args.seed}")
    if not 60.0 <= args.gyro_duration <= 86400.0:
        raise BuildError(f"--gyro-duration must be within 60..86400 s, got {args.gyro_duration}")
    out = Path(args.example_data)
    out.mkdir(parents=True, exist_ok=True)
    files = {"fsm_bench.npz": fsm_bench(base.spec, seed=args.seed),
             "gyro_static.npz": gyro_static(base.spec, duration_s=args.gyro_duration,
                                            seed=args.seed),
             "flight_off.npz": synthesize_flight(base.spec, duration_s=840.0, seed=args.seed),
             # a second, independent record, marked 'use: validation': identify holds it
             # out, model validate compares with it (data the fit did not see)
             "flight_val.npz": _held_out(synthesize_flight(base.spec, duration_s=840.0,
                                                           seed=args.seed + 1)),
             # closed loop (FGS on): what the FSCs and the gyro record under control; its
             # seed is one no validation run of the default seeds uses (runs 0..999)
             "flight_on.npz": synthetic_fgs_on_record(base.spec, duration_s=840.0,
                                                      seed=args.seed + FGS_ON_SEED_OFFSET)}
    for name, tel in files.items():
        write_telemetry(tel, out / name)
        print(f"wrote {out / name} (synthetic: true, model {base.spec.name}, seed {args.seed})")
    return 0


def _identify(args: argparse.Namespace) -> int:
    from ..errors import BuildError
    from ..identify.model_out import check_model, identified_data, write_model
    from ..identify.run import identify_files
    from ..spec import load_model
    from ..spec.loader import describe_model_file

    base = load_model(args.base, args.project)
    print(f"fgs-verify: base model {describe_model_file(base.path)}", file=sys.stderr)
    if args.example_data:
        return _examples(args, base)
    if not args.data:
        raise BuildError("identify needs at least one telemetry file (DATA ...), or "
                         "--example-data DIR")
    if not args.out:
        raise BuildError("identify needs --out FILE.yaml (the identified model to write)")
    out = Path(args.out)
    if out.suffix.lower() not in (".yaml", ".yml"):
        raise BuildError(f"--out {out}: the identified model is a .yaml file")
    every = identify_files(args.data, base)
    reports = [r for r in every if not r.held_out]
    params = [q for r in reports for q in r.parameters]
    data = identified_data(base, params, out, {r.source.file: r.path for r in reports})
    check_model(data, out)
    synthetic = [r.source.file for r in reports if r.source.synthetic]
    files = ", ".join(r.source.file for r in reports)
    header = (f"# Identified by fgs-verify identify from {files}"
              f" on base model {base.spec.name}.\n")
    if synthetic:
        header += (f"# SYNTHETIC source data ({', '.join(synthetic)}: synthetic: true): these "
                   "values are NOT measured.\n")
    header += "# Each identified value's provenance is under pedigree.parameters.\n"
    for q in params:
        if not q.written:
            header += (f"# NOT SIMULATED: {q.path} = {q.value:.6g} {q.unit} was identified but "
                       f"the model has no field for it ({q.note}); it is recorded under "
                       "pedigree.parameters only.\n")
    write_model(data, out, header)
    for r in every:
        for note in r.repairs:
            print(f"fgs-verify: repair: {note}", file=sys.stderr)
        for note in r.notes:
            print(f"fgs-verify: note: {note}", file=sys.stderr)
    for q in params:
        if not q.written:
            print(f"fgs-verify: note: {q.path} = {q.value:.6g} {q.unit} is identified but not "
                  f"simulated: {q.note}", file=sys.stderr)
    if args.json:
        print_json({"model": str(out), "base": base.spec.name,
                    "files": [{"file": str(r.path), "sha256": r.source.sha256,
                               "synthetic": r.source.synthetic, "seconds": r.seconds,
                               "held_out": r.held_out, "notes": r.notes} for r in every],
                    "parameters": [q.to_json() for q in params]})
    else:
        print(f"wrote {out} ({len([q for q in params if q.written])} parameters identified"
              f"{'; SYNTHETIC data' if synthetic else ''})")
        for q in params:
            lo, hi = q.interval
            flag = "" if q.written else "  (not in the model)"
            print(f"  {q.path:<52} {q.value:.6g} {q.unit}  95 % [{lo:.6g}, {hi:.6g}]  "
                  f"{q.source.file if q.source else ''}{flag}")
        for r in reports:
            took = ", ".join(f"{k} {v:.2f} s" for k, v in r.seconds.items())
            print(f"  {r.path}: {took}")
    return 0
