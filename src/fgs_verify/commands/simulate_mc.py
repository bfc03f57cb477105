"""``fgs-verify simulate --runs N``: the Monte Carlo part of ``simulate`` (not a command of
its own): N seeds on the chosen executor, per-run metrics and summary statistics."""

from __future__ import annotations

import argparse
import sys

from .common import overrides_json, print_json
from .executor_args import executor_from_args, progress_from_args


def monte_carlo_command(args: argparse.Namespace, loaded, scenario, executor=None) -> int:
    """Run ``args.runs`` seeds of ``scenario`` from ``args.seed``; print the tables or
    ``--json``."""
    from ..campaign.montecarlo import (MonteCarloFailed, format_runs, format_summary,
                                       simulate_batch, summarize)
    from ..campaign.progress import Progress
    from ..errors import BuildError, SimulationError

    if args.runs < 1:
        raise BuildError(f"--runs must be >= 1, got {args.runs}")
    if args.plot or getattr(args, "save", None):
        raise BuildError("--plot and --save show one run; use them without --runs, "
                         "--executor, --jobs or --scheduler")
    executor = executor or executor_from_args(args)
    settings, controller = scenario, scenario.controller
    seeds = list(range(args.seed, args.seed + args.runs))
    try:
        records = simulate_batch(loaded, scenario, seeds, executor=executor,
                              progress=Progress(progress_from_args(args)))
    except MonteCarloFailed as exc:
        raise SimulationError(str(exc)) from None
    summary = summarize(records)
    head = {"model": loaded.spec.name, "controller": controller, "sensors": settings.sensors,
            "duration_s": settings.duration_s, "settle_s": settings.settle_s,
            "elevation_deg": settings.elevation_deg, "disturbance": settings.disturbance,
            "seeds": seeds, "executor": executor.for_runs(len(seeds)).kind}
    if args.json:
        print_json({**head, "runs": [{"seed": r.seed, "metrics": dict(r.metrics)}
                                     for r in records],
                    "summary": summary, "overrides": overrides_json(args)})
        return 0
    elev = "model default" if settings.elevation_deg is None else f"{settings.elevation_deg:g} deg"
    window = records[0].metrics.get("exposure_window_s", float("nan"))
    print(f"model {head['model']}  controller {controller}  sensors {settings.sensors}  "
          f"elevation {elev}  disturbance {settings.disturbance}")
    print(f"Monte Carlo: {len(records)} runs, seeds {seeds[0]}..{seeds[-1]}; "
          f"{settings.duration_s:g} s each, exposure window {window:g} s")
    if getattr(args, "overrides", None):
        print(f"overrides: {', '.join(args.overrides)}")
    print(format_runs(records))
    print()
    print(format_summary(summary, len(records)))
    sys.stdout.flush()
    return 0
