"""``fgs-verify compare``: P, PID and LQR on the same disturbance, the paper's table."""

from __future__ import annotations

import argparse

from .common import print_json
from .simulate import (
    CONTROLLER_CHOICES,
    add_scenario_arguments,
    format_table,
    header_json,
    header_lines,
    load_sim_model,
    overrides_json,
    overrides_lines,
    result_json,
    scenario_from_args,
)


def register(sub) -> None:
    p = sub.add_parser(
        "compare", help="run P, PID and LQR on the same disturbance and tabulate them",
        description="Run all three controllers on the same seeded disturbance and sensor "
                    "noise and print the paper-style table: input jitter, residual centroid "
                    "per controller per axis (std about the mean over the exposure window, "
                    "RMS about the target, peak-to-valley; mas), the largest FSM command "
                    "(mrad) and the saturated fraction of controller updates.")
    add_scenario_arguments(p)
    p.set_defaults(func=_compare)


def _compare(args: argparse.Namespace) -> int:
    from ..sim import simulate_scenario

    loaded = load_sim_model(args)
    base = scenario_from_args(args, loaded, CONTROLLER_CHOICES[0])
    results = [simulate_scenario(loaded, base.replace(controller=c), seed=args.seed,
                                 store_signals=bool(args.plot)) for c in CONTROLLER_CHOICES]
    written = []
    if args.plot:
        from ..sim.plots import plot_results

        written = plot_results(results, args.plot, stem=f"compare_{results[0].model}")
    if args.json:
        first = result_json(results[0])
        print_json({**header_json(results[0]),
                    "warnings": sorted({w for r in results for w in r.warnings}),
                    "input_rms_mas": first["input_rms_mas"],
                    "input_std_mas": first["input_std_mas"],
                    "controllers": {r.controller: result_json(r) for r in results},
                    "figures": [str(p) for p in written], "overrides": overrides_json(args)})
        return 0
    print("\n".join(header_lines(results[0]) + overrides_lines(args)))
    print(format_table(results))
    from ..notes_once import to_print

    for w in to_print(sorted({w for r in results for w in r.warnings}), args.project,
                      args.verbose):
        print(f"warning: {w}")
    for p in written:
        print(f"wrote {p}")
    return 0
