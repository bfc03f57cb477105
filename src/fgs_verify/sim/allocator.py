"""Keep freed large arrays in the process heap, so a Monte Carlo does not page-fault per run.

A 310 s run at 1 kHz allocates ~13 MB of per-tick arrays (disturbance, gyro series) and
frees them at its end. glibc's malloc serves blocks of that size with ``mmap`` and returns
them to the kernel on ``free`` (its adaptive threshold only grows past the sizes freed), so
every run faulted the same 8 MB in again: ~2000 page faults, ~15 % of a run (measured by
``benchmarks/bench_sim.py``). Raising the mmap and trim thresholds keeps that memory in the
heap for the next run; peak memory is unchanged (the same arrays, reused). Linux / glibc
only; elsewhere it does nothing.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import sys

#: Blocks below this come from the heap (a one-hour run's (3.6 M, 2) arrays are 58 MB).
MMAP_THRESHOLD_BYTES = 64 * 2**20
#: Free memory at the top of the heap kept for reuse before it is returned to the system.
TRIM_THRESHOLD_BYTES = 256 * 2**20
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3  # glibc's mallopt parameters

_done: bool | None = None


def keep_freed_memory() -> bool:
    """Set glibc's thresholds once per process; True when they are in effect."""
    global _done
    if _done is None:
        _done = False
        if sys.platform.startswith("linux"):
            try:
                libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
                mallopt = libc.mallopt
            except (OSError, AttributeError):  # not glibc (musl has no mallopt)
                return False
            _done = bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)
                         and mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES))
    return _done
