"""Helpers shared by the subcommands: JSON output and model loading."""

from __future__ import annotations

import json
import math
import sys
from typing import Any

import numpy as np


def to_jsonable(value: Any) -> Any:
    """Convert numpy scalars/arrays and tuples to plain JSON types; NaN/inf become None."""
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
    help_text = "model name in <project>/models/ (e.g. gigabit, superbit) or a path to a YAML file"
    if positional:
        parser.add_argument("model", metavar="NAME", help=help_text)
    else:
        parser.add_argument("--model", default=default, required=default is None,
                            metavar="NAME", help=help_text + (f" (default: {default})"
                                                              if default else ""))
