"""Command-line interface: parse -> call -> exit code. ``main(argv) -> int`` is testable.

Exit codes: 0 success (for ``run``: every requirement verified), 1 a requirement failed,
2 invalid input (bad YAML, bad arguments, bad telemetry), 3 internal error.

Each subcommand lives in ``fgs_verify.commands.<name>`` and exposes
``register(subparsers)``; heavy imports happen inside the handlers so ``--help`` is fast.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import traceback

from . import __version__
from .errors import FgsVerifyError, SpecError

#: Subcommand modules, in the order ``--help`` lists them.
COMMAND_MODULES = ("model", "flight", "identify", "simulate", "compare", "optics", "pointing",
                   "validate",
                   "run", "status", "diff", "cache", "trade", "report", "list", "trace",
                   "new", "init",
                   "export", "import_", "schema")   # import_: `import` is a Python keyword

EXIT_OK, EXIT_FAILED, EXIT_INVALID, EXIT_INTERNAL = 0, 1, 2, 3


class _Parser(argparse.ArgumentParser):
    """argparse that exits with status 2 and a one-line hint (its default is also 2)."""

    def error(self, message: str):
        self.print_usage(sys.stderr)
        self.exit(EXIT_INVALID, f"{self.prog}: error: {message}\n"
                                f"Try '{self.prog} --help' for more information.\n")


def build_parser() -> argparse.ArgumentParser:
    """The full parser with every available subcommand registered."""
    parser = _Parser(
        prog="fgs-verify",
        description="Model-based requirements verification for the Fine Guidance System (FGS) "
                    "of balloon-borne telescopes (SuperBIT -> GigaBIT). Requirements are YAML "
                    "under requirements/, verification cases under verification/, model "
                    "configurations under models/.",
        epilog="Exit codes: 0 ok / all verified, 1 a requirement failed, 2 invalid input, "
               "3 internal error. Run 'fgs-verify COMMAND --help' for each command.")
    parser.add_argument("--version", action="version", version=f"fgs-verify {__version__}")
    parser.add_argument("--project", metavar="DIR", default=".",
                        help="project folder holding models/, requirements/, verification/ "
                             "(default: the current directory)")
    parser.add_argument("--debug", action="store_true",
                        help="print a full traceback on internal errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(f"fgs_verify.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"fgs_verify.commands.{name}":
                continue  # command not part of this build
            raise
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the CLI with ``argv`` (default ``sys.argv[1:]``) and return the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_INVALID
    from .campaign.scratch import session

    try:
        with session():   # this process's temporary folder (removed at exit / next start)
            return int(args.func(args) or 0)
    except SpecError as exc:
        for issue in exc.issues:
            print(issue.format(), file=sys.stderr)
        n = sum(i.severity == "error" for i in exc.issues)
        print(f"fgs-verify: {n} error(s); nothing was run", file=sys.stderr)
        return EXIT_INVALID
    except FgsVerifyError as exc:
        print(f"fgs-verify: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except BrokenPipeError:  # output piped into e.g. `head`
        return EXIT_OK
    except KeyboardInterrupt:
        print("fgs-verify: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # the CLI never shows a bare traceback
        if args.debug:
            traceback.print_exc()
        print(f"fgs-verify: internal error: {type(exc).__name__}: {exc} "
              f"(re-run with --debug for the traceback)", file=sys.stderr)
        return EXIT_INTERNAL


def console_main() -> None:
    """Entry point of the ``fgs-verify`` console script."""
    sys.exit(main())


if __name__ == "__main__":
    console_main()
