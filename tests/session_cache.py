"""Where the tests keep what outlives a session: ``$FGS_VERIFY_TEST_CACHE`` (``0``: nothing
is kept), else ``$XDG_CACHE_HOME/fgs-verify/tests`` (``~/.cache/...``), beside the build's
kernel cache and outside the checkout. What is kept there is keyed by everything it was made
from (a changed input makes a new entry), so a kept result is the one this session would make.
Its users: the SysML parser's DFA (``tests/longeron_dfa.py``), the built wheel
(``tests/test_wheel.py``)."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path


def test_cache_dir() -> Path | None:
    """The cache folder (it may not exist yet), None when ``FGS_VERIFY_TEST_CACHE=0``."""
    env = os.environ.get("FGS_VERIFY_TEST_CACHE")
    if env == "0":
        return None
    if env:
        return Path(env)
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "fgs-verify" / "tests"


test_cache_dir.__test__ = False   # not a test (pytest collects test_* functions it sees)

#: Never part of a digest: caches and build by-products inside the hashed folders.
_SKIPPED_DIRS = {"__pycache__", ".fgs-verify", ".pytest_cache", ".hypothesis"}


def tree_digest(root: Path, names: tuple[str, ...], extra: str = "") -> str:
    """sha256 of every file under ``root/<name>`` for ``names`` (files or folders; relative
    path and bytes, symlinked folders not followed, caches and ``*.egg-info`` left out) and
    ``extra`` (e.g. the versions of the tools that use them)."""
    h = hashlib.sha256(extra.encode())
    for name in names:
        top = root / name
        paths = [top] if top.is_file() else []
        for folder, dirs, files in os.walk(top):
            dirs[:] = sorted(d for d in dirs
                             if d not in _SKIPPED_DIRS and not d.endswith(".egg-info"))
            paths += [Path(folder) / f for f in sorted(files) if not f.endswith(".pyc")]
        for path in paths:
            rel = path.relative_to(root).as_posix()
            data = os.readlink(path).encode() if path.is_symlink() else path.read_bytes()
            h.update(f"{rel}\0{len(data)}\0".encode())
            h.update(data)
    return h.hexdigest()
