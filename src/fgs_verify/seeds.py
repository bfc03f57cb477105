"""Named, independent random streams derived from one integer seed.

Every random source draws from its own stream, spawned from ``numpy.random.SeedSequence``
in a fixed order, so adding a source never changes another's numbers and results do not
depend on the number of workers or the order runs are executed in.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Stream names in spawn order. Append new sources at the END only (keeps old streams).
STREAM_NAMES = ("jitter", "fsc_schedule", "fsc_noise", "gyro", "initial_conditions", "spare")


@dataclass(frozen=True)
class RandomStreams:
    """One ``numpy.random.Generator`` per named source, all derived from ``seed``."""

    seed: int
    generators: dict[str, np.random.Generator]

    def __getitem__(self, name: str) -> np.random.Generator:
        try:
            return self.generators[name]
        except KeyError:
            known = ", ".join(STREAM_NAMES)
            raise KeyError(f"unknown random stream {name!r}; known: {known}") from None


def random_streams(seed: int) -> RandomStreams:
    """Fresh, independent generators for every source in :data:`STREAM_NAMES`."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    children = np.random.SeedSequence(int(seed)).spawn(len(STREAM_NAMES))
    return RandomStreams(int(seed), {n: np.random.default_rng(c)
                                     for n, c in zip(STREAM_NAMES, children, strict=True)})
