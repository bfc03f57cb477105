"""Campaign progress on stderr: a tqdm bar on a terminal, plain lines in CI logs.

``Progress("bar")`` shows runs done / total, rate and ETA; ``Progress("lines")`` prints one
line per stage and at 25 / 50 / 75 % (a CI log shows where a long campaign is without a
line per run); ``Progress(None)`` is silent. :func:`default_mode` picks bar or lines from
whether the stream is a terminal.
"""

from __future__ import annotations

import sys
import time

MODES = ("bar", "lines")


def default_mode(stream=None) -> str:
    """``"bar"`` when ``stream`` (default stderr) is a terminal, else ``"lines"``."""
    stream = stream or sys.stderr
    return "bar" if getattr(stream, "isatty", lambda: False)() else "lines"


class Progress:
    """See the module docstring. ``mode`` True means ``"bar"`` (the old boolean flag)."""

    def __init__(self, mode: str | bool | None, *, file=None, desc: str = "simulating",
                 unit: str = "run", prefix: str = "fgs-verify: ", on_start=None):
        """``on_start``: called once, with no argument, when counting first starts with a
        total > 0 (e.g. ``run`` then starts its report worker: something will change)."""
        self._on_start = on_start
        self.mode = "bar" if mode is True else (mode or None)
        if self.mode not in (None, *MODES):
            raise ValueError(f"progress mode {mode!r}: choose bar, lines or None")
        self.file, self.desc, self.unit, self.prefix = file, desc, unit, prefix
        self._bar = None
        self._total = self._done = 0
        self._t0 = 0.0
        self._next_quarter = 1

    @property
    def _out(self):
        return self.file or sys.stderr

    def stage(self, text: str) -> None:
        """One line (any mode but silent)."""
        if self.mode:
            print(f"{self.prefix}{text}", file=self._out, flush=True)

    def start(self, total: int) -> None:
        """Begin counting ``total`` units."""
        if total > 0 and self._on_start is not None:
            hook, self._on_start = self._on_start, None
            hook()
        self._total, self._done, self._t0, self._next_quarter = total, 0, time.perf_counter(), 1
        if self.mode == "bar" and total > 0:
            import shutil

            from tqdm import tqdm
            size = shutil.get_terminal_size((80, 20))   # a 0x0 pty would hide the bar
            self._bar = tqdm(total=total, unit=self.unit, desc=self.desc, file=self._out,
                             leave=False, ncols=size.columns or 80, nrows=size.lines or 20)

    def advance(self, n: int = 1) -> None:
        """``n`` more units done."""
        self._done += n
        if self._bar is not None:
            self._bar.update(n)
        elif self.mode == "lines" and 0 < self._done < self._total:
            quarter = min(3, self._done * 4 // self._total)
            if quarter >= self._next_quarter:
                self._next_quarter = quarter + 1
                elapsed = time.perf_counter() - self._t0
                rate = self._done / elapsed if elapsed > 0 else 0.0
                eta = (self._total - self._done) / rate if rate > 0 else float("nan")
                self.stage(f"{self.desc} {self._done}/{self._total} {self.unit}s "
                           f"({rate:.3g} {self.unit}s/s, ETA {eta:.0f} s)")

    def finish(self, summary: str | None = None) -> float:
        """Close the bar; print ``summary`` (``{elapsed}`` and ``{rate}`` are filled in).
        Returns the seconds since :meth:`start`."""
        elapsed = time.perf_counter() - self._t0
        if self._bar is not None:
            self._bar.close()
            self._bar = None
        if summary:
            rate = self._done / elapsed if elapsed > 0 else 0.0
            self.stage(summary.format(elapsed=f"{elapsed:.3g} s", rate=f"{rate:.3g}"))
        return elapsed
