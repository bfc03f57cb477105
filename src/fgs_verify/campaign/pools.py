"""The one process-pool implementation of fgs-verify: :func:`process_pool` (the campaign's
``ProcessExecutor`` and the report's drawing process use it) on :func:`mp_context` — the
fork server where there is one, else spawn — and the thread limits of its workers.

Every pool's tree ends with the process that made it, even when that one is killed: the
fork server imports :data:`.lifeline.FORKSERVER_MODULE` first and every worker watches
its parent (:mod:`.lifeline`).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence

#: Thread-count variables set to 1 in workers (one process per core; no oversubscription).
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
               "NUMBA_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")


def limit_threads() -> None:
    """One thread per worker process for BLAS / OpenMP / numba (environment first, so a
    numpy loaded afterwards obeys; numba's pool is also capped at run time)."""
    for var in THREAD_VARS:
        os.environ[var] = "1"
    try:
        import numba

        numba.set_num_threads(1)
    except Exception:  # numba missing or its pool already fixed: nothing to cap
        pass


#: What the fork server imports before it forks a worker: the simulation and its kernels.
SIMULATION_PRELOAD = ("fgs_verify.campaign._preload",)


def mp_context(preload: Sequence[str] | None = SIMULATION_PRELOAD):
    """The multiprocessing context of every fgs-verify process pool: the fork server where
    there is one (workers start in milliseconds from a clean single-threaded process, never
    a fork of this possibly threaded one), else spawn. ``preload``: modules the fork server
    imports before its first fork (None: leave its list as it is; the server is one per
    process, started by the first pool that needs it). Its list always starts with
    :data:`.lifeline.FORKSERVER_MODULE`: the server and its children end with this process
    (:mod:`.lifeline`)."""
    import multiprocessing

    from . import lifeline

    os.environ[lifeline.ENV] = lifeline.token()   # inherited by the fork server
    if "forkserver" in multiprocessing.get_all_start_methods():
        ctx = multiprocessing.get_context("forkserver")
        if preload is None:
            from multiprocessing import forkserver

            preload = getattr(forkserver._forkserver, "_preload_modules", None) or []
        ctx.set_forkserver_preload(with_lifeline(preload))
        return ctx
    return multiprocessing.get_context("spawn")


def with_lifeline(preload: Sequence[str]) -> list[str]:
    """``preload`` with :data:`.lifeline.FORKSERVER_MODULE` first."""
    from .lifeline import FORKSERVER_MODULE

    return [FORKSERVER_MODULE, *(m for m in preload if m != FORKSERVER_MODULE)]


def _start_child(parent: str, initializer: Callable | None, initargs: tuple) -> None:
    """Every pool worker's initializer: end with the process that made the pool
    (``parent``, a :func:`.lifeline.token`), then the pool's own initializer."""
    from .lifeline import watch

    watch(parent)
    if initializer is not None:
        initializer(*initargs)


def process_pool(workers: int, *, initializer: Callable | None = None, initargs: tuple = (),
                 preload: Sequence[str] | None = SIMULATION_PRELOAD):
    """A ``concurrent.futures.ProcessPoolExecutor`` of ``workers`` processes on
    :func:`mp_context` (the one process-pool implementation: the campaign's
    :class:`ProcessExecutor` uses it, and so can any other room that needs a worker, e.g. the
    report's drawing process with ``preload=None``). Its workers end with this process,
    even when it is killed (:mod:`.lifeline`)."""
    from concurrent.futures import ProcessPoolExecutor

    from .lifeline import token

    return ProcessPoolExecutor(max_workers=workers, mp_context=mp_context(preload),
                               initializer=_start_child,
                               initargs=(token(), initializer, initargs))
