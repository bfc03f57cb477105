"""Process-tree helpers for the tests that kill real runs (Linux: read from /proc)."""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path


def _stat(pid: int) -> list[str] | None:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None


def group_members(pgid: int) -> dict[int, str]:
    """Live (not zombie) processes of process group ``pgid``: pid -> command line."""
    out = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        st = _stat(int(d))
        if st is None or st[0] in ("Z", "X") or int(st[2]) != pgid:
            continue
        try:
            cmd = Path(f"/proc/{d}/cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue
        out[int(d)] = cmd.strip()
    return out


def children(pid: int) -> list[int]:
    """The direct children of ``pid``."""
    out = []
    for d in os.listdir("/proc"):
        st = _stat(int(d)) if d.isdigit() else None
        if st is not None and int(st[1]) == pid:
            out.append(int(d))
    return out


def kill_group(pgid: int) -> None:
    """SIGKILL what is left of group ``pgid`` (a group this test started)."""
    try:
        os.killpg(pgid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


class PipeEnd:
    """Reads a pipe to its end on a thread; :attr:`eof_at` is the time it ended."""

    def __init__(self, stream) -> None:
        self.lines: list[str] = []
        self.eof_at: float | None = None
        self._stream = stream
        self._thread = threading.Thread(target=self._read, daemon=True)
        self._thread.start()

    def _read(self) -> None:
        for raw in self._stream:
            self.lines.append(raw.decode(errors="replace"))
        self.eof_at = time.monotonic()

    def close(self, timeout_s: float = 5.0) -> None:
        """Close the pipe once read to its end (or after ``timeout_s``)."""
        self._thread.join(timeout_s)
        self._stream.close()

    def has(self, text: str) -> bool:
        return any(text in line for line in list(self.lines))


def wait_until(cond, timeout_s: float, step_s: float = 0.02) -> bool:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if cond():
            return True
        time.sleep(step_s)
    return bool(cond())
