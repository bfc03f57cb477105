"""Typed errors of fgs-verify. Every user-facing error carries a location.

::

    FgsVerifyError                 base; the CLI turns it into a message and an exit code
    ├── SpecError                  invalid input file (YAML/schema); holds Issue records; exit 2
    ├── TelemetryError             invalid flight-data file (file, row, column); exit 2
    ├── BuildError                 a valid spec that cannot be built into a model; exit 2
    └── SimulationError            the simulation broke (NaN, divergence); exit 3
    OpticsGeometryError(BuildError) a ray parallel to a surface, or a surface that is missed
"""

from __future__ import annotations

from dataclasses import dataclass


#: ``line, col`` of an :class:`Issue` about a whole file or a command-line argument.
NO_PLACE = (0, 0)


@dataclass(frozen=True)
class Issue:
    """One problem found in an input file, printed like a compiler diagnostic."""

    path: str
    line: int  # 1-based; 0: the whole file or argument (see NO_PLACE)
    col: int
    message: str
    severity: str = "error"  # "error" | "warning"

    def format(self) -> str:
        """``path:line:col: severity: message``; ``path: severity: message`` when the problem
        has no place inside it (``line`` 0: a missing file, a command-line argument)."""
        if self.line <= 0:
            return f"{self.path}: {self.severity}: {self.message}"
        return f"{self.path}:{self.line}:{self.col}: {self.severity}: {self.message}"


class FgsVerifyError(Exception):
    """Base class of all errors this package raises on purpose."""

    exit_code = 3


class SpecError(FgsVerifyError):
    """One or more problems in input files; ``issues`` lists them all."""

    exit_code = 2

    def __init__(self, issues: list[Issue] | Issue):
        self.issues = [issues] if isinstance(issues, Issue) else list(issues)
        super().__init__("\n".join(i.format() for i in self.issues))


class TelemetryError(FgsVerifyError):
    """A flight-data file that cannot be read; the message names file, row and column."""

    exit_code = 2


class BuildError(FgsVerifyError):
    """A specification that validates but cannot be turned into a model."""

    exit_code = 2


class OpticsGeometryError(BuildError):
    """A ray that is parallel to a surface or misses it."""


class SimulationError(FgsVerifyError):
    """A simulation that failed at run time (non-finite values, divergence)."""

    exit_code = 3
