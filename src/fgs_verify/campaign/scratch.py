"""One temporary folder per fgs-verify process, removed when the process ends, and by the
next fgs-verify start when it was killed.

Everything a command and its helper processes put in ``$TMPDIR`` — multiprocessing's
``pymp-*`` (the fork server's socket), the report's raster folders, Dask's scratch space,
compilers' temporary files — goes into ``$TMPDIR/fgs-verify-<pid>-<hex>/``: :func:`session`
points ``TMPDIR`` (and :data:`tempfile.tempdir`) there while a command runs, and processes
started meanwhile inherit it. The folder holds ``owner.lock``, ``flock``-ed by its process
for its whole life (the kernel releases the lock however the process ends, SIGKILL
included); it is created under a staging name and renamed once locked, so no other process
sees it unlocked. At normal exit a finaliser removes it; at the first :func:`root` of a
process, :func:`sweep` removes every such folder whose lock is free (its owner has ended),
never one whose owner runs — two concurrent runs keep their folders. A folder without a
lock file (made elsewhere, or a staging folder) goes only when the pid in its name no
longer runs.

The folder lives as long as the process (the fork server's socket is in it), not just
:func:`session`: a long-lived process (a test session calling ``cli.main``) reuses it.
Library callers get it with ``with scratch.session():`` around their work.
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
import threading
from collections.abc import Iterator

PREFIX = "fgs-verify-"
LOCK_NAME = "owner.lock"
#: ``fgs-verify-<pid>-<4 hex>``; with a leading dot: a folder being created.
_NAME = re.compile(r"(\.?)fgs-verify-(\d+)-[0-9a-f]{4}")
#: multiprocessing puts its sockets at ``<TMPDIR>/pymp-XXXXXXXX/listener-XXXXXXXX`` (3.11),
#: and a socket path has at most 107 bytes on Linux (103 on macOS): a ``$TMPDIR`` deeper
#: than this is left as it is (the run works as before; a killed run's ``pymp-*`` stays).
MAX_BASE_BYTES = ((107 if sys.platform.startswith("linux") else 103)
                  - len("/fgs-verify-4194304-abcd/pymp-XXXXXXXX/listener-XXXXXXXX"))

_lock = threading.Lock()
_mine: dict = {"path": None, "fd": None, "pid": None, "finaliser": None}


def base_dir() -> str:
    """The temporary folder fgs-verify's folders are made in: ``$TMPDIR`` (``$TEMP``,
    ``$TMP``) as this process found it, else the platform's default."""
    for var in ("TMPDIR", "TEMP", "TMP"):
        value = os.environ.get(var)
        if value and os.path.isdir(value):
            return value
    if os.name == "posix":
        return "/tmp"
    import tempfile

    return tempfile.gettempdir()


def root() -> str:
    """This process's folder (made on first use, after a :func:`sweep`; OSError when none
    can be made)."""
    with _lock:
        if _mine["path"] is not None and _mine["pid"] == os.getpid():
            return _mine["path"]
        base = base_dir()
        sweep(base)
        _mine.update(path=_create(base), pid=os.getpid())
        if _mine["finaliser"] != os.getpid():
            _register_finaliser()
            _mine["finaliser"] = os.getpid()
        return _mine["path"]


def _register_finaliser() -> None:
    """:func:`remove` at exit, after multiprocessing's own clean-up (it removes its
    ``pymp-*`` folder, which may be in ours, and fails loudly when that is already gone):
    among its finalisers, last, when it is loaded; else by ``atexit``, which runs functions
    last-registered first, so before ours whatever multiprocessing registers later."""
    util = sys.modules.get("multiprocessing.util")
    if util is not None:
        util.Finalize(None, remove, exitpriority=-1000)
    else:
        import atexit

        atexit.register(remove)


def _create(base: str) -> str:
    name = f"{PREFIX}{os.getpid()}-{os.urandom(2).hex()}"
    staging = os.path.join(base, "." + name)
    os.mkdir(staging, 0o700)
    try:
        fd = os.open(os.path.join(staging, LOCK_NAME),
                     os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0), 0o600)
        try:
            _flock(fd, blocking=False)
        except OSError:
            os.close(fd)
            raise
        path = os.path.join(base, name)
        os.rename(staging, path)
    except OSError:
        _rmtree(staging)
        raise
    _mine["fd"] = fd
    return path


def _flock(fd: int, *, blocking: bool) -> None:
    try:
        import fcntl
    except ImportError:   # no flock (Windows): the pid in the name decides
        return
    fcntl.flock(fd, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))


def remove() -> None:
    """Remove this process's folder (the finaliser; idempotent; not in a forked child)."""
    with _lock:
        path, fd = _mine["path"], _mine["fd"]
        if path is None or _mine["pid"] != os.getpid():
            return
        _mine.update(path=None, fd=None)
        try:   # a quick command leaves only the lock: no shutil to import
            os.remove(os.path.join(path, LOCK_NAME))
            os.rmdir(path)
        except OSError:
            _rmtree(path)
        if fd is not None:
            os.close(fd)


def sweep(base: str | None = None) -> list[str]:
    """Remove the fgs-verify folders in ``base`` (default :func:`base_dir`) whose owner has
    ended; returns their paths. Only this user's real folders (no symbolic links)."""
    base = base or base_dir()
    removed = []
    try:
        entries = list(os.scandir(base))
    except OSError:
        return removed
    for entry in entries:
        m = _NAME.fullmatch(entry.name)
        if m is None or entry.path == _mine["path"]:
            continue
        try:
            st = entry.stat(follow_symlinks=False)
        except OSError:
            continue
        import stat

        if not stat.S_ISDIR(st.st_mode) or (hasattr(os, "getuid")
                                             and st.st_uid != os.getuid()):
            continue
        if m[1]:   # staging: the lock is not taken yet
            gone = not _pid_runs(int(m[2]))
            if gone:
                _rmtree(entry.path)
        else:
            gone = _remove_if_unlocked(entry.path, int(m[2]))
        if gone:
            removed.append(entry.path)
    return removed


def _remove_if_unlocked(path: str, pid: int) -> bool:
    try:
        fd = os.open(os.path.join(path, LOCK_NAME),
                     os.O_RDWR | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        if _pid_runs(pid):
            return False
        _rmtree(path)
        return True
    except OSError:   # cannot tell: keep it
        return False
    try:
        try:
            _flock(fd, blocking=False)
        except OSError:   # held: its owner runs
            return False
        if "fcntl" not in sys.modules and _pid_runs(pid):
            return False
        _rmtree(path)
        return True
    finally:
        os.close(fd)


def _pid_runs(pid: int) -> bool:
    from .lifeline import alive

    return alive(f"{pid}:")


def _rmtree(path: str) -> None:
    import shutil

    shutil.rmtree(path, ignore_errors=True)


@contextlib.contextmanager
def session() -> Iterator[str | None]:
    """While the block runs, ``TMPDIR`` and :data:`tempfile.tempdir` name this process's
    folder (:func:`root`; None and nothing changed when it cannot be made, or when
    ``$TMPDIR`` is deeper than :data:`MAX_BASE_BYTES`)."""
    try:
        if len(os.fsencode(base_dir())) > MAX_BASE_BYTES and _mine["path"] is None:
            raise OSError("TMPDIR too deep for multiprocessing's sockets inside a folder")
        path = root()
    except OSError:
        yield None
        return
    saved_env = os.environ.get("TMPDIR")
    had_tempfile = "tempfile" in sys.modules
    saved_tempdir = sys.modules["tempfile"].tempdir if had_tempfile else None
    os.environ["TMPDIR"] = path
    if had_tempfile:
        sys.modules["tempfile"].tempdir = path
    try:
        yield path
    finally:
        if saved_env is None:
            os.environ.pop("TMPDIR", None)
        else:
            os.environ["TMPDIR"] = saved_env
        if "tempfile" in sys.modules:   # imported meanwhile: it cached our folder
            sys.modules["tempfile"].tempdir = saved_tempdir
