"""``fgs-verify simulate``: one closed-loop model-in-the-loop run, paper-style table."""

from __future__ import annotations

import argparse

from .common import (add_model_argument, add_set_argument, overrides_json, overrides_of,
                     print_json)
from .executor_args import add_executor_arguments

CONTROLLER_CHOICES = ("p", "pid", "lqr")
SENSOR_CHOICES = ("ideal", "fsc", "fsc+gyro")


def add_scenario_arguments(p: argparse.ArgumentParser) -> None:
    """Options shared by ``simulate`` and ``compare``."""
    add_model_argument(p)
    add_set_argument(p)
    p.add_argument("--sensors", choices=SENSOR_CHOICES, default=None,
                   help="feedback: ideal = true centroid at the control rate (the paper's "
                        "MIL); fsc = star camera alone (late, quantised, noisy frames); "
                        "fsc+gyro = Kalman fusion with the 300 Hz gyro (default: the model's "
                        "control.default_sensors)")
    p.add_argument("--duration", type=float, default=310.0, metavar="S",
                   help="run length in seconds (default 310); metrics cover [settle, "
                        "duration]")
    p.add_argument("--settle", type=float, default=None, metavar="S",
                   help="start-up transient excluded from the metrics, seconds (default: the "
                        "model's control.settle_s)")
    p.add_argument("--seed", type=int, default=1, metavar="N",
                   help="random seed (non-negative integer) for jitter, FSC timing and noise, "
                        "gyro noise (default 1)")
    p.add_argument("--elevation", type=float, default=None, metavar="DEG",
                   help="telescope elevation in degrees for the jitter projection (default: "
                        "the model's disturbance.default_elevation_deg)")
    p.add_argument("--disturbance", default="synthetic", metavar="SOURCE",
                   help="'synthetic' (seeded generator, default) or a telemetry file (.csv or "
                        ".npz) to replay")
    p.add_argument("--json", action="store_true",
                   help="print the results as JSON (arcsec values in mas, commands in mrad)")
    p.add_argument("--plot", metavar="DIR", default=None,
                   help="write figures (PNG and SVG) to DIR: residual centroid vs time, "
                        "amplitude spectra before/after, FSM commands")
    p.add_argument("--verbose", action="store_true",
                   help="print every design remark each time (the paper's LQR sign typo is "
                        "otherwise printed once per project; the report lists it)")


def register(sub) -> None:
    p = sub.add_parser(
        "simulate", help="run one closed-loop simulation (P, PID or LQR)",
        description="Run the FGS model-in-the-loop: FSM plant (exact ZOH at the model's "
                    "base rate), jitter, sensors and one controller. Prints per-axis input "
                    "jitter and residual centroid (std about the mean over the exposure "
                    "window as in the paper, RMS about the target, peak-to-valley; mas), "
                    "the largest FSM command (mrad) and how often it saturated.")
    p.add_argument("--controller", choices=CONTROLLER_CHOICES, default=None,
                   help="controller (default: the model's control.default_controller)")
    add_scenario_arguments(p)
    p.add_argument("--save", metavar="FILE.npz", default=None,
                   help="also write the run's time series to FILE.npz (time_s, residual, "
                        "estimate, knowledge error = estimate - residual, input jitter, all "
                        "arcsec; base rate, settle, model/controller/sensors/seed metadata) "
                        "for 'fgs-verify pointing analyze'")
    p.add_argument("--runs", type=int, default=1, metavar="N",
                   help="Monte Carlo: N runs with seeds --seed .. --seed+N-1 (default 1); "
                        "prints each run's metrics and their mean, std, min, p95, max "
                        "(mas, mrad, saturated fraction 0..1)")
    add_executor_arguments(p, what="Monte Carlo runs")
    p.set_defaults(func=_simulate)


def scenario_from_args(args: argparse.Namespace, loaded, controller: str):
    """The :class:`~fgs_verify.sim.scenario.Scenario` the options name (``--set`` included)."""
    from ..sim.scenario import Scenario

    return Scenario(model=str(loaded.path), controller=controller,
                    sensors=args.sensors or loaded.spec.control.default_sensors,
                    duration_s=args.duration, settle_s=args.settle,
                    elevation_deg=args.elevation, disturbance=args.disturbance,
                    overrides=overrides_of(args))


def load_sim_model(args: argparse.Namespace):
    from ..errors import BuildError
    from .common import load_cli_model

    loaded = load_cli_model(args)
    if loaded.spec.control is None:
        raise BuildError(f"{loaded.path}: the model has no 'control' section")
    if args.seed < 0:
        raise BuildError(f"--seed must be a non-negative integer, got {args.seed}")
    return loaded


def result_json(r) -> dict:
    """The JSON block of one run (keys per the issue: input_rms_mas.{x,y} ...)."""
    m = r.metrics

    def pair(prefix):
        return {ax: m[f"{prefix}_{ax}"] for ax in "xy"}

    return {
        "controller": r.controller,
        "input_rms_mas": pair("input_rms_mas"), "input_std_mas": pair("input_std_mas"),
        "residual_rms_mas": pair("residual_rms_mas"),
        "residual_std_mas": pair("residual_std_mas"),
        "residual_p2v_mas": pair("residual_p2v_mas"),
        "residual_mean_mas": pair("residual_mean_mas"),
        "max_command_mrad": pair("max_command_mrad"),
        "saturated_fraction": m["saturated_fraction"],
        "metrics": dict(m),
    }


def header_json(r) -> dict:
    return {"model": r.model, "sensors": r.sensors, "seed": r.seed, "duration_s": r.duration_s,
            "settle_s": r.settle_s, "exposure_window_s": r.metrics["exposure_window_s"],
            "elevation_deg": r.elevation_deg, "disturbance": r.disturbance,
            "base_rate_hz": r.base_rate_hz, "controller_rate_hz": r.controller_rate_hz,
            "warnings": list(r.warnings)}


def overrides_lines(args: argparse.Namespace) -> list[str]:
    """One text line naming the ``--set`` overrides (none when there are none)."""
    return [f"overrides: {', '.join(args.overrides)}"] if getattr(args, "overrides", None) else []


def header_lines(r) -> list[str]:
    elev = "n/a" if r.elevation_deg is None else f"{r.elevation_deg:g} deg"
    return [f"model {r.model}  sensors {r.sensors}  seed {r.seed}  elevation {elev}  "
            f"disturbance {r.disturbance}",
            f"run {r.duration_s:g} s at {r.base_rate_hz} Hz (controller {r.controller_rate_hz}"
            f" Hz); exposure window {r.metrics['exposure_window_s']:g} s after "
            f"{r.settle_s:g} s settle"]


def format_table(results: list) -> str:
    """Paper-style table: input jitter, then residual per controller per axis."""
    first = results[0].metrics
    lines = [f"{'':24s}{'x [mas]':>12s}{'y [mas]':>12s}{'max|u| x,y [mrad]':>22s}"
             f"{'saturated':>11s}",
             f"{'input jitter (std)':24s}{first['input_std_mas_x']:12.2f}"
             f"{first['input_std_mas_y']:12.2f}"]
    for r in results:
        m = r.metrics
        name = r.controller.upper()
        red = [100.0 * (1.0 - m[f"residual_std_mas_{a}"] / m[f"input_std_mas_{a}"]) for a in "xy"]
        lines.append(f"{name + ' residual std':24s}{m['residual_std_mas_x']:12.2f}"
                     f"{m['residual_std_mas_y']:12.2f}"
                     f"{m['max_command_mrad_x']:11.4f},{m['max_command_mrad_y']:.4f}"
                     f"{100 * m['saturated_fraction']:10.2f}%")
        lines.append(f"{'  rms about target':24s}{m['residual_rms_mas_x']:12.2f}"
                     f"{m['residual_rms_mas_y']:12.2f}")
        lines.append(f"{'  peak-to-valley':24s}{m['residual_p2v_mas_x']:12.2f}"
                     f"{m['residual_p2v_mas_y']:12.2f}")
        lines.append(f"{'  reduction of std':24s}{red[0]:11.1f}%{red[1]:11.1f}%")
    return "\n".join(lines)


def _simulate(args: argparse.Namespace) -> int:
    from ..sim import simulate_scenario

    save = getattr(args, "save", None)
    if save is not None and not save.lower().endswith(".npz"):
        from ..errors import BuildError

        raise BuildError(f"--save {save}: use a .npz file name")
    monte_carlo = args.runs != 1 or args.executor or args.jobs or args.scheduler
    executor = None
    if monte_carlo:   # first: a pool's fork server starts importing while the model loads
        from .executor_args import executor_from_args

        executor = executor_from_args(args)
    loaded = load_sim_model(args)
    controller = args.controller or loaded.spec.control.default_controller
    if monte_carlo:
        from .simulate_mc import monte_carlo_command

        return monte_carlo_command(args, loaded, scenario_from_args(args, loaded, controller),
                                   executor)
    r = simulate_scenario(loaded, scenario_from_args(args, loaded, controller), seed=args.seed,
                          store_signals=bool(args.plot or save))
    written = []
    if save is not None:
        from ..pointing.series import save_simulation

        save = str(save_simulation(r, save))
    if args.plot:
        from ..sim.plots import plot_results

        written = plot_results([r], args.plot, stem=f"simulate_{r.model}_{r.controller}")
    if args.json:
        print_json({**header_json(r), **result_json(r),
                    "figures": [str(p) for p in written], "overrides": overrides_json(args),
                    "saved": save})
        return 0
    print("\n".join(header_lines(r) + overrides_lines(args)))
    print(format_table([r]))
    from ..notes_once import to_print

    for w in to_print(r.warnings, args.project, args.verbose):
        print(f"warning: {w}")
    for p in [*written, *([save] if save else [])]:
        print(f"wrote {p}")
    return 0
