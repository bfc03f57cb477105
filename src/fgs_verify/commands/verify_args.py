"""Arguments shared by the verification subcommands (validate, run, report, list, trace, new)."""

from __future__ import annotations

import argparse

FORMATS = ("html", "pdf", "junit", "json", "csv")


def add_project_argument(p) -> None:
    """``--project DIR`` also after the subcommand (``fgs-verify run --project DIR``)."""
    p.add_argument("--project", metavar="DIR", default=argparse.SUPPRESS,
                   help="project folder holding models/, requirements/, verification/ "
                        "(default: the current directory; same as the global --project)")


def in_project(args: argparse.Namespace, *parts: str) -> str:
    """A default path inside the project folder (``--project``, default the current
    directory): ``in_project(args, "reports")`` is ``<project>/reports``. Defaults follow
    ``--project``; a path given on the command line stays relative to the current folder."""
    from pathlib import Path

    return str(Path(getattr(args, "project", ".")).joinpath(*parts))


def add_format_argument(p) -> None:
    """``--format`` shared by run and report."""
    p.add_argument("--format", dest="formats", metavar="FMT", nargs="+", choices=FORMATS,
                   default=list(FORMATS),
                   help="outputs to write: html (report.html), pdf (report.pdf), junit "
                        "(junit.xml), json (results.json), csv (traceability.csv); "
                        "default: all five")


def check_out_dir(out: str, formats=FORMATS) -> None:
    """Raise a located ``SpecError`` (exit 2) when ``out`` cannot be an output folder: empty,
    it (or the nearest existing folder above it) is a file or not writable, or one of the
    report paths in it is a folder. Checked BEFORE running, so a long run never ends in an
    error for want of a place to write. Writes nothing."""
    import os
    from pathlib import Path

    from ..errors import NO_PLACE, Issue, SpecError
    from ..report.writer import OUTPUTS

    if not str(out).strip():
        raise SpecError(Issue("--out", *NO_PLACE, "the output folder is empty; name a folder "
                                             "(e.g. --out reports)"))
    p = Path(out)
    probe = p
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if probe.exists() and not probe.is_dir():
        what = "is a file" if probe == p else f"cannot be created: {probe} is a file"
        raise SpecError(Issue("--out", *NO_PLACE, f"output folder {str(p)!r} {what}; name a "
                                             "folder (it is created if needed)"))
    if probe.exists() and not os.access(probe, os.W_OK | os.X_OK):
        raise SpecError(Issue("--out", *NO_PLACE, f"output folder {str(p)!r}: {probe} is not "
                                             "writable"))
    for fmt in formats:
        target = p / OUTPUTS[fmt]
        if target.exists() and not target.is_file():
            raise SpecError(Issue(str(target), *NO_PLACE, "exists and is not a file; the "
                                  "report cannot replace it (remove it or choose another "
                                  "--out folder)"))


def prepare_out_dir(out: str) -> list[str]:
    """Create ``out`` and prove it writable by writing and removing a probe file (``os.access``
    says yes to root even on a read-only mount); complete or remove report writes a crash
    left there. Returns the recovery lines to print. Raises a ``SpecError`` (exit 2)."""
    import os
    import tempfile
    from pathlib import Path

    from ..errors import NO_PLACE, Issue, SpecError
    from ..report.writer import recover

    p = Path(out)
    try:
        p.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".fgs-verify-probe-", dir=p)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise SpecError(Issue("--out", *NO_PLACE, f"output folder {str(p)!r} is not writable: "
                                             f"{exc.strerror or exc}")) from None
    return recover(p)
