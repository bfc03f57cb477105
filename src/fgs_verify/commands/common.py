"""Helpers shared by the subcommands: JSON output and model loading."""

from __future__ import annotations

import json
import math
import sys
from typing import Any


def to_jsonable(value: Any) -> Any:
    """Convert numpy scalars/arrays and tuples to plain JSON types; NaN/inf become None."""
    import numpy as np   # lazily: the commands that never touch arrays start faster

    if isinstance(value, dict):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, (np.floating, float)):
        f = float(value)
        return f if math.isfinite(f) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def print_json(data: Any) -> None:
    """Print ``data`` as indented JSON on stdout."""
    json.dump(to_jsonable(data), sys.stdout, indent=2)
    sys.stdout.write("\n")


def emit(args, data: dict, formatter) -> int:
    """Print ``data`` as JSON when ``--json`` was given, else ``formatter(data)``; exit 0."""
    if getattr(args, "json", False):
        print_json(data)
    else:
        print(formatter(data))
    return 0


def add_model_argument(parser, *, positional: bool = False, default: str | None = None) -> None:
    """Add the model argument: a name in ``<project>/models/`` or a path to a YAML file."""
    help_text = ("model name, looked up in <project>/models/NAME.yaml then among the built-in "
                 "models (gigabit, superbit), or a path to a YAML file")
    if positional:
        parser.add_argument("model", metavar="NAME", help=help_text)
    else:
        parser.add_argument("--model", default=default, required=default is None,
                            metavar="NAME", help=help_text + (f" (default: {default})"
                                                              if default else ""))


def add_set_argument(parser) -> None:
    """``--set PATH=VALUE`` (repeatable): change a model field for this command only."""
    parser.add_argument(
        "--set", dest="overrides", metavar="PATH=VALUE", action="append", default=[],
        help="change a model field by its dotted path, e.g. --set "
             "sensors.gyro.arw_deg_per_sqrt_h=0.0005 (deg/sqrt(h)) or --set "
             "sensors.fsc.cameras.0.centroid_noise_arcsec=0.02; VALUE is YAML (0.06, true, "
             "[1, 2], {x: 1, y: 2}) in the field's own unit (its name says which); validated "
             "like the file; repeatable, later ones win; recorded in the outputs")


def overrides_of(args) -> tuple:
    """The parsed ``--set`` overrides of ``args`` (``SpecError``, exit 2, when malformed)."""
    from ..spec.overrides import parse_set

    return tuple(parse_set(text) for text in getattr(args, "overrides", None) or [])


def overrides_json(args) -> list[dict]:
    """The ``--set`` overrides as the outputs record them: ``[{"path", "value"}, ...]``."""
    return [ov.to_json() for ov in overrides_of(args)]


def load_cli_model(args, *, announce: bool = True):
    """Load ``args.model`` with the ``--set`` overrides (if the command has them) and say on
    stderr which file was used (``built-in gigabit (...)`` or the project's path)."""
    import sys

    from ..spec import load_model
    from ..spec.loader import describe_model_file

    loaded = load_model(args.model, args.project, overrides=overrides_of(args))
    if announce:
        print(f"fgs-verify: model {describe_model_file(loaded.path)}", file=sys.stderr)
    return loaded
