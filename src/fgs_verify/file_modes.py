"""File modes of what fgs-verify writes: like ``open(path, "w")``, i.e. ``0o666 & ~umask``.

Atomic writers create a temporary file with :func:`tempfile.mkstemp` (mode 0600, so no
reader sees a half-written file under its final name) and rename it into place; without a
``chmod`` the result would stay 0600, unreadable for a CI artifact uploader or a colleague
running as another user. :func:`follow_umask` gives such a file the mode ``open`` would have.
"""

from __future__ import annotations

import os
import threading

_lock = threading.Lock()


def current_umask() -> int:
    """The process umask. Read from ``/proc/self/status`` where Linux has it (no side
    effect); else set and restored under a lock (``os.umask`` has no read-only form)."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    with _lock:
        mask = os.umask(0o022)
        os.umask(mask)
    return mask


def new_file_mode() -> int:
    """The mode a new regular file gets from ``open``: ``0o666 & ~umask``."""
    return 0o666 & ~current_umask()


def follow_umask(fd: int) -> None:
    """Give the open file ``fd`` (e.g. from ``mkstemp``) the mode ``open`` would have."""
    os.fchmod(fd, new_file_mode())
