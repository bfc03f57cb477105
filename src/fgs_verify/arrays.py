"""Small helpers for the immutable arrays that results and inputs carry."""

from __future__ import annotations

import numpy as np


def frozen_array(a, dtype=None) -> np.ndarray:
    """A C-contiguous, read-only view/copy of ``a`` (results are values, never mutated)."""
    out = np.ascontiguousarray(a, dtype=dtype)
    out.setflags(write=False)
    return out
