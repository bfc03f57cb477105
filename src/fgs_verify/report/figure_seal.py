"""Cached figure files carry a digest of their key, use and bytes, like the run records.

A cache file is ``fgs-verify figure sha256:HEX\\n`` followed by the SVG or PNG bytes, where
``HEX = sha256(key NUL medium NUL bytes)``. Binding the key means a file renamed or swapped
with another figure's no longer matches its name, and neither does a file damaged in
place; such a file is not trusted (the figure is drawn again and the file replaced), and
:func:`say_untrusted` says so once per rendering, on stderr. A file without the header (an
earlier fgs-verify's, or not written by it) is redrawn the same way.
"""

from __future__ import annotations

import hashlib
import sys
from pathlib import Path

MAGIC = b"fgs-verify figure sha256:"
_untrusted: list[str] = []      # "path: why" since the last say_untrusted()


def _digest(key: str, medium: str, data: bytes) -> str:
    h = hashlib.sha256(key.encode("ascii") + b"\0" + medium.encode("ascii") + b"\0")
    h.update(data)
    return h.hexdigest()


def seal(key: str, medium: str, data: bytes) -> bytes:
    """The cache file's bytes for ``data``, the ``medium`` rendering of figure ``key``."""
    return MAGIC + _digest(key, medium, data).encode("ascii") + b"\n" + data


def unseal(path: Path, key: str, medium: str, raw: bytes) -> bytes | None:
    """The figure bytes of a cache file, or None (noted for :func:`say_untrusted`) when the
    file is not this figure's."""
    head, sep, data = raw.partition(b"\n")
    if not sep or not head.startswith(MAGIC):
        _untrusted.append(f"{path.name}: no digest")
        return None
    if head[len(MAGIC):].decode("ascii", "replace") != _digest(key, medium, data):
        _untrusted.append(f"{path.name}: its digest does not match (swapped or corrupted)")
        return None
    return data


def say_untrusted(folder: Path | None) -> list[str]:
    """Say once (stderr) which cached figures were not trusted since the last call; return
    those lines."""
    lines = list(dict.fromkeys(_untrusted))
    _untrusted.clear()
    if lines:
        shown = "; ".join(lines[:3]) + (f"; and {len(lines) - 3} more" if len(lines) > 3 else "")
        print(f"fgs-verify: figure cache {folder}: {len(lines)} cached figure file(s) not "
              f"trusted ({shown}): drawn again", file=sys.stderr, flush=True)
    return lines
