"""A second process for the report: it draws about half of the figures while this process
draws the others (matplotlib is single-threaded Python; the PDF itself is typeset by Typst
here, in a fraction of a second, once every figure is drawn).

A :class:`RenderWorker` started early — when ``run`` has parsed its options — imports
matplotlib and loads the report's font while the simulations run::

    worker = RenderWorker.start()                  # imports in the background
    ...                                            # the verification
    render_reports(results, ..., worker=worker)    # half of the figures there
    worker.close()

Nothing depends on where a figure is drawn: the worker runs the same function on the same
inputs (:func:`.figures.draw_batch`). Warnings raised in the worker are sent back and
re-issued here (:func:`reissue`), so they become notes or errors exactly as in-process ones
do. A worker that cannot start, raises or dies only costs speed: :meth:`call` then returns
None and the caller does the work itself.
"""

from __future__ import annotations

import contextlib
import os
import threading
import warnings
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future
from typing import Any

#: Fewer CPUs than this: no worker (it would only take turns with this process).
MIN_CPUS = 2
#: Environment variable: ``0`` renders everything in the one process.
ENV = "FGS_VERIFY_RENDER_WORKER"

#: A warning sent back from the worker: (message, category, filename, lineno).
SentWarning = tuple[Warning, type, str, int]


# --- in the worker ---------------------------------------------------------------------------

def _init() -> None:
    """Worker initialiser: import matplotlib and load the report's font (a failure is left
    to the drawing itself, which then fails as it would here)."""
    _preload_matplotlib()


def _recorded(fn: Callable, *args: Any) -> tuple[Any, list[SentWarning]]:
    """``fn(*args)`` and the warnings it raised, to be re-issued by the caller."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        value = fn(*args)
    return value, [(w.message, w.category, w.filename, w.lineno) for w in caught]


def _ready() -> bool:
    return True


# --- in this process -------------------------------------------------------------------------

def reissue(sent: list[SentWarning]) -> None:
    """Raise again, here, the warnings a worker call recorded (same category and origin)."""
    for message, category, filename, lineno in sent:
        warnings.warn_explicit(message, category, filename, lineno)


class RenderWorker:
    """One worker process for the report (see the module docstring)."""

    def __init__(self, pool) -> None:
        self._pool = pool
        self._used = False
        self._warm: Future = pool.submit(_ready)   # starts the process and its imports now

    @classmethod
    def start(cls) -> RenderWorker | None:
        """A started worker, or None on a single CPU, with ``FGS_VERIFY_RENDER_WORKER=0``
        or where no process can be started."""
        if (os.cpu_count() or 1) < MIN_CPUS or os.environ.get(ENV, "").strip() == "0":
            return None
        from ..campaign.executors import process_pool   # the one process-pool implementation

        try:   # preload=None: the fork server keeps the simulation's preload list
            return cls(process_pool(1, initializer=_init, preload=None))
        except (OSError, RuntimeError, ValueError):
            return None

    def submit(self, fn: Callable, *args: Any) -> Future | None:
        """``fn(*args)`` in the worker, its warnings recorded (:meth:`result` re-issues
        them); None when the worker is gone."""
        if self._pool is None:
            return None
        self._used = True
        try:
            return self._pool.submit(_recorded, fn, *args)
        except RuntimeError:   # broken or shut down
            self._pool = None
            return None

    def result(self, future: Future | None) -> Any | None:
        """The value of a :meth:`submit` future (its warnings re-issued here), or None when
        the worker failed: the caller then does the work itself."""
        if future is None:
            return None
        try:
            value, sent = future.result()
        except Exception:   # the worker died or the call raised: redo it here
            return None
        reissue(sent)
        return value

    def call(self, fn: Callable, *args: Any) -> Any | None:
        """:meth:`submit` and wait for its :meth:`result`."""
        return self.result(self.submit(fn, *args))

    def close(self) -> None:
        """Stop the worker (idempotent). A worker that was never asked for anything (every
        figure and the PDF came from the cache) is terminated instead of being waited for
        while it still imports."""
        pool, self._pool = self._pool, None
        if pool is None:
            return
        if not self._used:
            if hasattr(pool, "terminate_workers"):   # Python >= 3.14
                pool.terminate_workers()
            else:   # no public way before 3.14
                for proc in list((getattr(pool, "_processes", None) or {}).values()):
                    proc.terminate()
        pool.shutdown(wait=True, cancel_futures=True)


class WorkerSlot:
    """A :class:`RenderWorker` started on demand (:meth:`start`, idempotent), e.g. when the
    first simulation starts: a rerun whose results, figures and PDF all come from the caches
    then never pays for one (~0.5 s of imports on the second CPU). It is started on a thread
    (starting a process waits for the fork server, which may still be importing the
    simulation); a second thread imports matplotlib and loads the report's font here
    meanwhile (:func:`.figures.preload`, ~0.5 s that would otherwise delay the first
    figure). :attr:`worker` waits for both, so no drawing here overlaps the preload (it
    changes matplotlib's rcParams while it runs)."""

    def __init__(self, wanted: bool) -> None:
        self._wanted = wanted
        self._worker: RenderWorker | None = None
        self._threads: list[threading.Thread] = []

    def start(self) -> None:
        if self._wanted and not self._threads:
            self._wanted = False
            self._threads = [threading.Thread(target=fn, name=f"fgs-verify-report-{i}",
                                              daemon=True)
                             for i, fn in enumerate((self._make, _preload_matplotlib))]
            for t in self._threads:
                t.start()

    def _make(self) -> None:
        self._worker = RenderWorker.start()

    @property
    def worker(self) -> RenderWorker | None:
        """The started worker (waits for its start and the preload), or None."""
        for t in self._threads:
            t.join()
        return self._worker

    def close(self) -> None:
        worker = self.worker
        if worker is not None:
            worker.close()


def _preload_matplotlib() -> None:
    """:func:`.figures.preload`, a failure ignored (only speed is at stake; the report's own
    drawing fails as it would). No ``catch_warnings`` here: it would change the warning
    filters of the whole process while the main thread runs."""
    from .figures import preload

    try:
        preload()
    except Exception:
        pass


@contextlib.contextmanager
def render_worker_for(formats: Sequence[str], *, now: bool = True) -> Iterator[WorkerSlot]:
    """A :class:`WorkerSlot` while the block runs, for a worker when ``formats`` has the HTML
    or the PDF: started now, or (``now`` False) by ``slot.start()``."""
    slot = WorkerSlot(bool({"html", "pdf"} & set(formats)))
    if now:
        slot.start()
    try:
        yield slot
    finally:
        slot.close()
