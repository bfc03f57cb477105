"""Warnings of third-party renderers become notes of the run, never failures.

A renderer library (matplotlib, Pillow) may warn about the machine it runs on (a font, a
library version), although the report is still written. Such a warning says nothing about
the verification, so :func:`capture_renderer_warnings`
records it as a one-line note (shown on the terminal and in the report's provenance) instead
of letting a ``-W error`` filter (as in the test suite) turn it into an exception.

Warnings raised by fgs-verify's own code are re-issued unchanged, so they stay errors in the
tests.
"""

from __future__ import annotations

import contextlib
import os
import warnings
from collections.abc import Iterator

_OWN_PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _is_own(filename: str) -> bool:
    try:
        return os.path.commonpath([os.path.abspath(filename), _OWN_PACKAGE_DIR]) == \
            _OWN_PACKAGE_DIR
    except ValueError:   # different drives
        return False


def _note(w: warnings.WarningMessage) -> str:
    origin = os.path.basename(os.path.dirname(w.filename)) or w.filename
    text = " ".join(str(w.message).split())
    return f"{w.category.__name__} from {origin}: {text}"


@contextlib.contextmanager
def capture_renderer_warnings(notes: list[str]) -> Iterator[None]:
    """Append third-party warnings raised in the block to ``notes`` (once each, in order).

    Warnings from fgs-verify's own modules are re-raised through :func:`warnings.warn_explicit`
    after the block, with their original category and location.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        yield
    for w in caught:
        if _is_own(w.filename):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno,
                                   source=w.source)
            continue
        note = _note(w)
        if note not in notes:
            notes.append(note)
