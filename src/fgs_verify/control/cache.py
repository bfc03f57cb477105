"""A small on-disk cache for design results (LQR gains, IIR filters), keyed by their inputs.

python-control takes ~1.8 s to import on this machine and ``scipy.signal`` ~1.4 s, which
would dominate a 300 s ``fgs-verify simulate``; a design is therefore computed once and
reused while its inputs (matrices, weights, frequencies, format version) are bit-identical.
The cache lives in ``$FGS_VERIFY_CACHE_DIR`` or ``~/.cache/fgs-verify``; deleting it is
always safe.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path

import numpy as np

from ..file_modes import follow_umask

#: Bump when the meaning of a cached entry changes.
CACHE_FORMAT = "lqr-v1"


def cache_dir() -> Path:
    """Folder holding cached designs (created on first write)."""
    env = os.environ.get("FGS_VERIFY_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "fgs-verify"


def design_key(*arrays: np.ndarray, tag: str = CACHE_FORMAT) -> str:
    """SHA-256 over the format ``tag`` (one per kind of design) and the float64 bytes and
    shapes of ``arrays``."""
    h = hashlib.sha256(tag.encode())
    for a in arrays:
        a = np.ascontiguousarray(a, dtype=np.float64)
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()[:32]


def load(key: str) -> dict[str, np.ndarray] | None:
    """The cached arrays for ``key``, or None (missing or unreadable entries are ignored)."""
    path = cache_dir() / f"{key}.npz"
    try:
        with np.load(path) as data:
            return {k: data[k].copy() for k in data.files}
    except (OSError, ValueError, KeyError):
        return None


def store(key: str, **arrays: np.ndarray) -> None:
    """Write ``arrays`` under ``key`` atomically; failures (read-only home) are ignored."""
    folder = cache_dir()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, suffix=".npz.tmp")
        follow_umask(fd)
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **arrays)
        os.replace(tmp, folder / f"{key}.npz")
    except OSError:
        pass


def cached_design(tag: str, inputs: tuple[float, ...], design, *, use_cache: bool = True
                  ) -> dict[str, np.ndarray]:
    """``design()`` (a dict of arrays) for the float ``inputs``, from the cache when there."""
    key = design_key(np.asarray(inputs, dtype=np.float64), tag=tag)
    if use_cache:
        hit = load(key)
        if hit is not None:
            return hit
    out = {k: np.asarray(v, dtype=np.float64) for k, v in design().items()}
    if use_cache:
        store(key, **out)
    return out
