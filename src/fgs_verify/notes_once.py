"""Design remarks that a project needs to read once, not on every ``simulate``.

The paper's LQR sign typo (:data:`fgs_verify.control.lqr.SIGN_NOTE`) is a remark about the
design, true of every LQR run: ``simulate`` and ``compare`` print it the first time in a
project and then only with ``--verbose`` (or ``FGS_VERIFY_NOTES=always``); the verification
report lists it among each model's warnings, and ``--json`` output always carries it.

Where "shown" is remembered: ``<project>/.fgs-verify/notes-shown.json`` when the project
folder is a project (it has ``models/``, ``requirements/``, ``verification/`` or
``.fgs-verify/``), else ``$XDG_CACHE_HOME/fgs-verify/notes/`` (default ``~/.cache``) under a
digest of the folder's path. A place that cannot be written only means the remark is shown
again.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

ENV_VAR = "FGS_VERIFY_NOTES"
_PROJECT_MARKS = ("models", "requirements", "verification", ".fgs-verify")


def once_per_project() -> dict[str, str]:
    """The remarks shown once per project, by a short key."""
    from .control.lqr import SIGN_NOTE

    return {SIGN_NOTE: "lqr-sign-typo"}


def record_path(project: str | Path) -> Path:
    """The file that remembers which remarks ``project`` has seen (see the module doc)."""
    root = Path(project).resolve()
    if any((root / m).exists() for m in _PROJECT_MARKS):
        return root / ".fgs-verify" / "notes-shown.json"
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    digest = hashlib.sha256(str(root).encode("utf-8")).hexdigest()[:16]
    return base / "fgs-verify" / "notes" / f"{digest}.json"


def _read(path: Path) -> set[str]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return set()
    return {k for k in data.get("shown", []) if isinstance(k, str)} if isinstance(
        data, dict) else set()


def _write(path: Path, keys: set[str]) -> None:
    from .file_modes import follow_umask

    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        follow_umask(fd)
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump({"shown": sorted(keys)}, fh)
        os.replace(tmp, path)
    except OSError:
        pass   # not remembered: shown again next time


def to_print(warnings: list[str] | tuple[str, ...], project: str | Path,
             verbose: bool = False) -> list[str]:
    """The ``warnings`` to print: all of them with ``verbose`` (or ``FGS_VERIFY_NOTES=always``),
    else without the remarks this project has already seen (and those are now recorded)."""
    once = once_per_project()
    if verbose or os.environ.get(ENV_VAR, "").strip().lower() == "always":
        return list(warnings)
    due = [w for w in warnings if w in once]
    if not due:
        return list(warnings)
    path = record_path(project)
    seen = _read(path)
    new = {once[w] for w in due} - seen
    if new:
        _write(path, seen | new)
    return [w for w in warnings if w not in once or once[w] in new]
