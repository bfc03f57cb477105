"""Where the PDF renderer takes the figures' print rasters from.

The print HTML shows each figure as an SVG box of the figure's design size holding
``<image href="fgsfig:KEY">`` (:func:`figure_url`). WeasyPrint lays the document out from
the boxes alone and fetches an image only when it paints it, so the PDF can be laid out by
one process while another draws the figures:

* :class:`FigureMemory` — every figure already drawn, in this process;
* :class:`FigureFolder` — a folder another process fills while the PDF is laid out; a read
  waits for ``<key>.png`` (written atomically) and gives up when the writer aborts
  (an ``ABORT`` file), its folder disappears, the writing process is gone, or after
  :data:`WAIT_S`;
* :class:`FigureExchange` — the writing side: a private temporary folder, one atomic file per
  figure, aborted on an error and removed when done.

Both sources are small picklable values (a worker process receives them with its task).
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

#: URL scheme of a figure in the print HTML.
SCHEME = "fgsfig:"
#: Longest wait for one figure, seconds (a guard only: an abort or a vanished writer ends a
#: wait at once).
WAIT_S = 600.0
#: Interval between looks into the folder, seconds.
POLL_S = 0.002
ABORT_MARKER = "ABORT"


class FigureUnavailable(RuntimeError):
    """A figure the PDF shows cannot be had (never drawn, or its writer stopped)."""


def figure_url(key: str) -> str:
    """The URL of figure ``key`` in the print HTML."""
    return SCHEME + key


def key_of(url: str) -> str | None:
    """The figure key of a :func:`figure_url`, None for any other URL."""
    return url[len(SCHEME):] if url.startswith(SCHEME) else None


@dataclass(frozen=True)
class FigureMemory:
    """Print rasters held in memory: ``{key: PNG bytes}``."""

    pngs: Mapping[str, bytes]

    def print_png(self, key: str) -> bytes:
        try:
            return self.pngs[key]
        except KeyError:
            raise FigureUnavailable(f"figure {key[:12]} was not drawn") from None


@dataclass(frozen=True)
class FigureFolder:
    """Print rasters that appear in ``path`` as ``<key>.png`` (see the module docstring)."""

    path: str
    #: The writing process: its end ends every wait.
    writer_pid: int = field(default_factory=os.getpid)
    wait_s: float = WAIT_S

    def print_png(self, key: str) -> bytes:
        folder = Path(self.path)
        deadline = time.monotonic() + self.wait_s
        while True:
            try:
                return (folder / f"{key}.png").read_bytes()
            except FileNotFoundError:
                pass
            if (folder / ABORT_MARKER).exists() or not folder.is_dir():
                raise FigureUnavailable(f"figure {key[:12]}: its writer stopped")
            if not _alive(self.writer_pid):
                raise FigureUnavailable(f"figure {key[:12]}: its writer is gone")
            if time.monotonic() > deadline:
                raise FigureUnavailable(f"figure {key[:12]} did not arrive in "
                                        f"{self.wait_s:g} s")
            time.sleep(POLL_S)


def _alive(pid: int) -> bool:
    """Whether process ``pid`` still runs (POSIX; elsewhere assumed)."""
    if os.name != "posix":
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class FigureExchange:
    """A private folder that a :class:`FigureFolder` reads (context manager: aborted on an
    exception, removed on exit)."""

    def __init__(self) -> None:
        self.path = Path(tempfile.mkdtemp(prefix="fgs-verify-figures-"))

    def reader(self) -> FigureFolder:
        """The reading side (for another process), with this process as the writer."""
        return FigureFolder(str(self.path))

    def put(self, key: str, png: bytes) -> None:
        """Publish figure ``key`` (atomically: a reader never sees part of it)."""
        fd, tmp = tempfile.mkstemp(prefix=".part-", dir=self.path)
        with os.fdopen(fd, "wb") as fh:
            fh.write(png)
        os.replace(tmp, self.path / f"{key}.png")

    def abort(self) -> None:
        """Tell the reader that no more figures will come."""
        (self.path / ABORT_MARKER).touch()

    def close(self) -> None:
        shutil.rmtree(self.path, ignore_errors=True)

    def __enter__(self) -> FigureExchange:
        return self

    def __exit__(self, exc_type, *_exc) -> None:
        if exc_type is not None:
            self.abort()
        self.close()
