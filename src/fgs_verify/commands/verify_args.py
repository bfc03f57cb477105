"""Arguments shared by the verification subcommands (validate, run, report, list, trace, new)."""

from __future__ import annotations

import argparse

FORMATS = ("html", "pdf", "junit", "json", "csv")


def add_project_argument(p) -> None:
    """``--project DIR`` also after the subcommand (``fgs-verify run --project DIR``)."""
    p.add_argument("--project", metavar="DIR", default=argparse.SUPPRESS,
                   help="project folder holding models/, requirements/, verification/ "
                        "(default: the current directory; same as the global --project)")


def add_format_argument(p) -> None:
    """``--format`` shared by run and report."""
    p.add_argument("--format", dest="formats", metavar="FMT", nargs="+", choices=FORMATS,
                   default=list(FORMATS),
                   help="outputs to write: html (report.html), pdf (report.pdf), junit "
                        "(junit.xml), json (results.json), csv (traceability.csv); "
                        "default: all five")
