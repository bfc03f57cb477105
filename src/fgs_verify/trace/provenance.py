"""Provenance stamps: git commit and dirty flag, versions, input-file hashes, timestamp.

Everything but ``generated_at`` is a function of the inputs, so two runs on the same inputs
give identical stamps apart from the timestamp. :func:`stale_files` compares a stamp with
the files on disk (a result whose stamp no longer matches its inputs is stale).
"""

from __future__ import annotations

import datetime as _dt
import platform
import subprocess
from pathlib import Path

from .. import __version__
from ..campaign.fingerprint import as_digest, file_digest


def git_state(root: str | Path) -> dict[str, object]:
    """``{"commit": sha | "unknown", "dirty": bool | None}`` of the repository holding root."""
    def git(*args: str) -> str | None:
        try:
            out = subprocess.run(["git", "-C", str(root), *args], capture_output=True,
                                 text=True, timeout=10, check=False)
        except (OSError, subprocess.SubprocessError):
            return None
        return out.stdout if out.returncode == 0 else None

    commit = git("rev-parse", "HEAD")
    if commit is None:
        return {"commit": "unknown", "dirty": None}
    status = git("status", "--porcelain")
    return {"commit": commit.strip(), "dirty": bool(status and status.strip())}


def utc_timestamp() -> str:
    """Now, UTC, ISO 8601 to the second (``2026-12-13T12:00:00Z``)."""
    return _dt.datetime.now(_dt.UTC).replace(microsecond=0).isoformat().replace(
        "+00:00", "Z")


def stamp(root: str | Path, files: dict[str, str], options: dict[str, object]) -> dict:
    """The provenance record of a run. ``files``: project-relative path -> file digest."""
    import numpy

    return {
        "git": git_state(root),
        "package_version": __version__,
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "options": dict(options),
        "files": dict(sorted(files.items())),
    }


def stale_files(root: str | Path, files: dict[str, str]) -> list[str]:
    """Files of a stamp whose digest differs from (or that are missing on) disk now (a
    recorded bare hex SHA-256, as schema-1 results wrote it, compares equal to its
    ``sha256:`` form)."""
    out = []
    for rel, sha in sorted(files.items()):
        # Project-relative paths are looked up under root only (never in the current
        # directory, which may hold another project's files); paths outside the project
        # were recorded absolute and are read as such.
        p = Path(rel) if Path(rel).is_absolute() else Path(root) / rel
        if not p.is_file():
            out.append(f"{rel} (missing)")
        elif file_digest(p) != as_digest(sha):
            out.append(f"{rel} (changed)")
    return out
