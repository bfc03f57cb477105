"""Implementation limits shared by validation and the code that relies on them.

One place for every bound that is not physics but what this implementation handles in
bounded time and memory, so that what validates also runs. Light to import (no numpy).
"""

from __future__ import annotations

#: Longest simulated run, s: at 1 kHz one hour is 3.6 M ticks, ~0.5 GB with signals stored.
MAX_DURATION_S = 3600.0

#: Most kernel ticks of one run (duration_s x base_rate_hz): memory grows with the ticks, so a
#: faster base rate allows a proportionally shorter run (one hour at 1 kHz, 36 s at 100 kHz).
MAX_SIM_TICKS = 3_600_000


def run_length_problem(duration_s: float, base_rate_hz: float) -> str | None:
    """Why a run of ``duration_s`` at ``base_rate_hz`` exceeds the simulator's limits, or
    None when it does not."""
    if duration_s > MAX_DURATION_S:
        return (f"duration_s = {duration_s:g} s is longer than the simulator's limit of "
                f"{MAX_DURATION_S:g} s")
    if duration_s * base_rate_hz > MAX_SIM_TICKS:
        return (f"duration_s = {duration_s:g} s at base_rate_hz = {base_rate_hz:g} Hz is "
                f"{duration_s * base_rate_hz:.4g} ticks, more than the simulator's limit of "
                f"{MAX_SIM_TICKS} (at most {MAX_SIM_TICKS / base_rate_hz:g} s at this rate)")
    return None

#: Largest spec file (requirement, case, model), bytes; checked before the file is read.
MAX_SPEC_BYTES = 1024 * 1024

#: Longest single string (a statement, a description) in a spec file, characters.
MAX_STRING_CHARS = 64 * 1024

#: Deepest nesting of mappings and lists in a spec file (the shipped models reach 5).
MAX_YAML_DEPTH = 64

#: Most values a spec document may hold once its aliases are expanded (every key, value and
#: list item counts as one); bounds "billion laughs" alias files and the schema check's work.
MAX_YAML_NODES = 100_000

#: Largest results.json that ``status``, ``diff``, ``report``, ``trace`` and ``export`` read,
#: bytes; checked before the file is read. The shipped project writes 1.6 MB and 673 cases
#: 7.5 MB; validating 32 MiB takes ~0.2 s and a few hundred MB.
MAX_RESULTS_BYTES = 32 * 1024 * 1024


def size_text(n_bytes: int) -> str:
    """``1048576`` -> ``'1 MiB'``, ``56623104`` -> ``'54 MiB'``, ``900`` -> ``'900 bytes'``."""
    for unit, factor in (("TiB", 1024 ** 4), ("GiB", 1024 ** 3), ("MiB", 1024 ** 2),
                         ("KiB", 1024)):
        if n_bytes >= factor:
            return f"{n_bytes / factor:.3g} {unit}"
    return f"{n_bytes} bytes"


__all__ = ["MAX_DURATION_S", "MAX_RESULTS_BYTES", "MAX_SIM_TICKS", "MAX_SPEC_BYTES",
           "MAX_STRING_CHARS", "MAX_YAML_DEPTH", "MAX_YAML_NODES", "run_length_problem",
           "size_text"]
