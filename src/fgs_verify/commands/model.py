"""``fgs-verify model show NAME``: the plant and LOS figures of a model file."""

from __future__ import annotations

import argparse

from .common import add_model_argument, add_set_argument, emit
from .executor_args import add_cache_arguments


def register(sub) -> None:
    p = sub.add_parser("model", help="inspect a model configuration (models/*.yaml)",
                       description="Inspect a model configuration.")
    msub = p.add_subparsers(dest="model_command", metavar="ACTION", required=True)
    show = msub.add_parser(
        "show", help="print the LOS Jacobian, FSM step figures and nonlinearity",
        description="Validate a model file and print its derived figures: the LOS sensitivity "
                    "matrix J from the ray trace (m/rad and sky arcsec/rad), the FSM step "
                    "response (2 % and 5 % settling time in ms, overshoot in %, rise time), "
                    "the -3 dB bandwidth in Hz, and the largest deviation of the nonlinear "
                    "centroid map from J over the FSM range (µm).")
    add_model_argument(show, positional=True)
    show.add_argument("--json", action="store_true", help="print the figures as JSON")
    show.set_defaults(func=_show)
    val = msub.add_parser(
        "validate", help="compare a model's prediction with a measured record (V&V 20)",
        description="Model validation (ASME V&V 20): simulate the record's configuration "
                    "(an FGS-off telemetry record: the model's jitter measured by its FSCs and "
                    "gyro; an FGS-on record (meta fgs: on, controller, sensors, or the flags): "
                    "the closed loop's FSC centroids under control and the gyro; same "
                    "duration and elevation) over Monte Carlo runs and compare per "
                    "metric (per-axis RMS, RPE over the record's windows, spectral peak, band "
                    "RMS, FSC-gyro lag): E = S - D, u_val = sqrt(u_num^2 + u_input^2 + u_D^2), "
                    "verdict pass (|E| + 2 u_val <= tolerance), fail (|E| - 2 u_val > "
                    "tolerance) or inconclusive. Exit 0 pass, 1 fail or inconclusive.")
    add_model_argument(val, positional=True)
    val.add_argument("--data", required=True, metavar="FILE",
                     help="measured telemetry record (.csv or .npz, telemetry v1)")
    val.add_argument("--runs", type=int, default=8, metavar="N",
                     help="Monte Carlo runs (default: 8)")
    val.add_argument("--seed", type=int, default=0, metavar="N", help="first seed (default: 0)")
    val.add_argument("--window", type=float, default=60.0, metavar="S",
                     help="RPE window, s (default: 60)")
    val.add_argument("--tolerance", action="append", default=[], metavar="METRIC=VALUE",
                     help="tolerance of a metric or family (rms, rpe, band, peak, lag) in the "
                          "metric's unit, e.g. rms=0.05 (arcsec); default: 30 %% of D for "
                          "rms/rpe, 50 %% for band RMS, 0.01 Hz for peaks, 5 ms for the lag")
    val.add_argument("--fgs", choices=("on", "off"), default=None,
                     help="the record's FGS state (default: its meta fgs, else off)")
    val.add_argument("--controller", choices=("p", "pid", "lqr"), default=None,
                     help="FGS on: the controller that flew (default: the record's meta "
                          "controller)")
    val.add_argument("--sensors", choices=("fsc", "fsc+gyro"), default=None,
                     help="FGS on: the sensors the loop closed through (default: the "
                          "record's meta sensors, else the model's default)")
    add_set_argument(val)
    add_cache_arguments(val)
    val.add_argument("--json", action="store_true",
                     help="one JSON entry per metric: simulated, measured, error, "
                          "uncertainty, tolerance, verdict")
    val.set_defaults(func=_validate)


def _show(args: argparse.Namespace) -> int:
    from ..model_summary import summarize_model
    from .common import load_cli_model

    loaded = load_cli_model(args)
    summary = summarize_model(loaded)
    return emit(args, summary, format_summary)


def _validate(args: argparse.Namespace) -> int:
    from ..errors import BuildError
    from ..validation.compare import overall_verdict, validate_record
    from .common import load_cli_model, print_json
    from .executor_args import cache_from_args

    tol = {}
    for text in args.tolerance:
        key, sep, value = text.partition("=")
        try:
            tol[key.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep:
            raise BuildError(f"--tolerance {text!r}: expected METRIC=NUMBER, e.g. rms=0.05")
    if args.seed < 0:
        raise BuildError(f"--seed must be a non-negative integer, got {args.seed}")
    if args.runs > 1000:
        raise BuildError(f"--runs must be within 2..1000, got {args.runs}")
    loaded = load_cli_model(args)
    rows, config = validate_record(loaded, args.data, runs=args.runs, seed=args.seed,
                                   window_s=args.window, tolerances=tol, fgs=args.fgs,
                                   controller=args.controller, sensors=args.sensors,
                                   cache=cache_from_args(args, args.project))
    verdict = overall_verdict(rows)
    if args.json:
        print_json({"model": loaded.spec.name, "data": args.data, "configuration": config,
                    "verdict": verdict, "metrics": [r.to_json() for r in rows]})
    else:
        loop = ("FGS-off" if config["fgs"] == "off" else
                f"FGS-on ({config['controller']}, {config['sensors']})")
        print(f"validation of model {loaded.spec.name} against {args.data} "
              f"({'SYNTHETIC ' if config['synthetic_data'] else ''}{loop} record, "
              f"{config['duration_s']:.0f} s, {config['runs']} runs): {verdict}")
        print(f"  {'metric':<34} {'S':>10} {'D':>10} {'E':>10} {'u_val':>9} {'tol':>9}  verdict")
        for r in rows:
            print(f"  {r.metric:<34} {r.simulated:10.5g} {r.measured:10.5g} {r.error:10.3g} "
                  f"{r.u_val:9.3g} {r.tolerance:9.3g}  {r.verdict}")
        for m, why in config.get("not_compared", {}).items():
            print(f"  {m:<34} not compared: {why}")
        if config["propagated"]:
            print(f"  u_input from: {', '.join(config['propagated'])}")
    return 0 if verdict == "pass" else 1


def format_summary(s: dict) -> str:
    """Human-readable rendering of :func:`summarize_model`'s dictionary."""
    jm, ja = s["los_jacobian_m_per_rad"], s["los_jacobian_arcsec_per_rad"]
    st = s["settling_time_ms"]
    lines = [
        f"model {s['name']}  ({s['path']})",
        f"  LOS Jacobian J [m/rad]        [[{jm[0][0]:.6f}, {jm[0][1]:.2e}], "
        f"[{jm[1][0]:.2e}, {jm[1][1]:.6f}]]",
        f"  LOS Jacobian J [arcsec/rad]   [[{ja[0][0]:.1f}, {ja[0][1]:.2e}], "
        f"[{ja[1][0]:.2e}, {ja[1][1]:.1f}]]",
        f"  plate scale                   {s['plate_scale_arcsec_per_m']:.1f} arcsec/m "
        f"(reading: {s['plate_scale_reading']})",
        f"  FSM natural frequency         x {s['natural_frequency_rad_s'][0]:.1f} rad/s, "
        f"y {s['natural_frequency_rad_s'][1]:.1f} rad/s",
        f"  FSM command range             ±{s['command_limit_mrad']:g} mrad "
        f"(reading: {s['range_reading']})",
        f"  step settling time            {st['2%']:.3f} ms (2 %), {st['5%']:.3f} ms (5 %)",
        f"  step overshoot                {s['overshoot_pct']:.2f} %",
        f"  step rise time (10-90 %)      {s['rise_time_ms']:.3f} ms",
        f"  -3 dB bandwidth               {s['bandwidth_hz']:.1f} Hz",
        f"  nonlinearity over ±{s['command_limit_mrad']:g} mrad   "
        f"{s['nonlinearity_max_um']:.3f} µm max |c - J q| "
        f"(x {s['nonlinearity_axis_um']['x']:.3f} µm, y {s['nonlinearity_axis_um']['y']:.3f} µm)",
    ]
    if s.get("choices"):
        lines.append("  readings of ambiguous points (model settings):")
        for c in s["choices"]:
            lines.append(f"    {c['setting']:<40} {c['value']}")
    for w in s.get("warnings", []):
        lines.append(f"  warning: {w}")
    return "\n".join(lines)
