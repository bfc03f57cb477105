"""Executors: run picklable tasks in-process, on local processes, or on a Dask cluster.

::

    with open_executor("processes", jobs=2) as ex:          # or "serial", "dask"
        ex.warm_up(warm_fn, arg)                              # once per worker (optional)
        results = ex.map(fn, tasks, keys=None, on_done=None)  # list, in task order

* ``serial`` — in this process, one task after the other (tests, debugging, one core);
* ``processes`` — a ``ProcessPoolExecutor`` of ``jobs`` workers forked from a fork server
  that imported the simulation once (``spawn`` where there is no fork server): never a
  fork of this possibly threaded process, thread limits set before numpy loads
  (:func:`.pools.process_pool`, the one process-pool implementation, public for other
  rooms; the pool's whole tree ends with this process, even a killed one). A worker that
  dies takes the pool with it: the unfinished tasks are resubmitted to a new pool (up to
  :data:`RESUBMITS` times);
* ``dask`` — ``distributed.Client(scheduler)`` for an existing cluster (``--scheduler`` or
  ``$DASK_SCHEDULER_ADDRESS``), else a ``LocalCluster(n_workers=jobs, threads_per_worker=1,
  processes=True)`` started and stopped here. Tasks are submitted with explicit keys and
  ``pure=False`` (identical arguments are never silently merged, a rerun is never a stale
  scheduler-side hit); a lost worker's tasks are rescheduled by the scheduler on the
  others, and a task is retried :data:`RETRIES` times. Warm-up runs as a ``WorkerPlugin``,
  so workers that join later warm up too. A local cluster's worker processes come from the
  same fork server, so they end with this process too (:mod:`.lifeline`).

``fn`` must be a module-level function and tasks picklable; ``on_done(index, result)`` is
called in this process as each task finishes (progress). Results never depend on the
executor: a task's result is a function of the task alone.

Dask is an optional extra: without it ``--executor dask`` fails with
:class:`ExecutorUnavailable` (exit 2) naming ``pip install "fgs-verify[dask]"``.
"""

from __future__ import annotations

import os
import pickle
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import BuildError, FgsVerifyError
from .pools import (SIMULATION_PRELOAD, THREAD_VARS, limit_threads,  # noqa: F401 (public here)
                    mp_context, process_pool, with_lifeline)

EXECUTORS = ("serial", "processes", "dask")
INSTALL_HINT = 'pip install "fgs-verify[dask]"'
#: Environment variable naming a Dask scheduler (as in Dask itself).
SCHEDULER_ENV = "DASK_SCHEDULER_ADDRESS"
#: Task retries on Dask (worker-side failures; a lost worker's tasks are rescheduled anyway).
RETRIES = 2
#: Times a broken process pool is replaced and its unfinished tasks resubmitted.
RESUBMITS = 2
#: The default executor (no --executor / --jobs) simulates at least this many runs on
#: processes, fewer serially: a pool's start and warm-up (~0.3 s) outweigh a few 20 ms runs.
AUTO_MIN_RUNS = 24


class ExecutorUnavailable(BuildError):
    """The executor asked for cannot be used here (missing extra, unreachable scheduler)."""


class ExecutorFailed(FgsVerifyError):
    """Tasks could not be completed (workers kept dying); exit 3."""


def _init_worker(payload: bytes | None) -> None:
    """Process-pool initializer: thread limits, then the pickled warm-up ``(fn, args)``
    (unpickled only now, after the limits, since unpickling imports numpy)."""
    limit_threads()
    if payload:
        fn, args = pickle.loads(payload)
        fn(*args)


class Executor:
    """Base: :meth:`map` in task order, optional :meth:`warm_up`, context manager."""

    kind = "serial"

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Release workers (idempotent)."""

    def warm_up(self, fn: Callable, *args: Any) -> None:
        """Run ``fn(*args)`` once on every worker before tasks (no-op in-process)."""

    def code_identity(self) -> dict:
        """The identity of the code that simulates here (part of every run key):
        :func:`~.fingerprint.code_identity` of this process (the workers must match it)."""
        from .fingerprint import code_identity

        return code_identity()

    @staticmethod
    def prepare_plan(model: Any, scenario: Any) -> Any:
        """The seed-independent plan of ``scenario`` (``sim.api.prepare_scenario``)."""
        from ..sim.api import prepare_scenario

        return prepare_scenario(model, scenario)

    def prepare(self, model: Any, scenario: Any) -> Any:
        """The plan the tasks of ``scenario`` carry (built once, in this process)."""
        return self.prepare_plan(model, scenario)

    @property
    def workers(self) -> int:
        return 1

    def describe(self) -> str:
        """``serial`` / ``processes x2`` / ``dask tcp://... (2 workers)`` for messages."""
        return self.kind

    def map(self, fn: Callable, tasks: Sequence, *, keys: Sequence[str] | None = None,
            on_done: Callable[[int, Any], None] | None = None) -> list:
        """``[fn(t) for t in tasks]``; ``on_done(i, result)`` as each finishes."""
        out = []
        for i, task in enumerate(tasks):
            out.append(fn(task))
            if on_done:
                on_done(i, out[-1])
        return out


class SerialExecutor(Executor):
    """In this process."""


class ProcessExecutor(Executor):
    """``jobs`` spawned worker processes (see the module docstring)."""

    kind = "processes"

    def __init__(self, jobs: int):
        self.jobs = jobs
        self._pool = None
        self._payload: bytes | None = None

    @property
    def workers(self) -> int:
        return self.jobs

    def describe(self) -> str:
        return f"processes x{self.jobs}"

    def warm_up(self, fn: Callable, *args: Any) -> None:
        if self._pool is None:   # the initializer of the pool about to be made
            self._payload = pickle.dumps((fn, args))

    def _new_pool(self):
        return process_pool(self.jobs, initializer=_init_worker, initargs=(self._payload,))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def map(self, fn, tasks, *, keys=None, on_done=None) -> list:
        from concurrent.futures import as_completed
        from concurrent.futures.process import BrokenProcessPool

        out: list = [None] * len(tasks)
        pending = set(range(len(tasks)))
        for attempt in range(RESUBMITS + 1):
            if self._pool is None:
                self._pool = self._new_pool()
            futures = {self._pool.submit(fn, tasks[i]): i for i in sorted(pending)}
            try:
                for fut in as_completed(futures):
                    i = futures[fut]
                    out[i] = fut.result()
                    pending.discard(i)
                    if on_done:
                        on_done(i, out[i])
                return out
            except BrokenProcessPool as exc:
                self._pool.shutdown(wait=False, cancel_futures=True)
                self._pool = None
                if attempt == RESUBMITS:
                    raise ExecutorFailed(f"worker processes died {attempt + 1} times "
                                         f"({len(pending)} task(s) unfinished): {exc}") from None
        return out


class DaskExecutor(Executor):
    """A Dask cluster: existing (``scheduler``) or a ``LocalCluster`` of ``jobs`` workers."""

    kind = "dask"

    def __init__(self, jobs: int, scheduler: str | None):
        self.jobs, self.scheduler = jobs, scheduler
        self.client = self.cluster = self._config = None

    def __enter__(self) -> DaskExecutor:
        try:
            import distributed
        except ImportError:
            raise ExecutorUnavailable(f"--executor dask needs Dask: {INSTALL_HINT}") from None
        if self.scheduler:
            try:
                self.client = distributed.Client(self.scheduler, timeout="20s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise ExecutorUnavailable(f"cannot reach the Dask scheduler at "
                                          f"{self.scheduler}: {exc}") from None
        else:   # short-lived: no dashboard (its start-up costs more than it shows)
            import dask

            # Workers forked from a fork server that imported distributed and the simulation
            # once (as the process pool's) start in well under a second instead of spawning
            # fresh interpreters; the setting is undone on close.
            self._config = dask.config.set(DASK_FORKSERVER)
            self.cluster = _local_cluster(self.jobs)
            self.client = distributed.Client(self.cluster)
        from ._dask_plugin import CallPlugin

        self.client.register_plugin(CallPlugin(limit_threads, ()), name="fgs-verify-threads")
        return self

    @property
    def workers(self) -> int:
        return len(self.client.scheduler_info(n_workers=-1)["workers"]) if self.client else 0

    def describe(self) -> str:
        where = "LocalCluster" if self.cluster is not None else self.scheduler
        dash = None
        if self.cluster is None:   # an existing cluster's dashboard, when it has one
            try:
                dash = self.client.dashboard_link
            except Exception:
                dash = None
        return (f"dask {where} ({self.workers} workers)"
                + (f", dashboard {dash}" if dash else ""))

    def warm_up(self, fn, *args) -> None:
        from ._dask_plugin import CallPlugin

        self.client.register_plugin(CallPlugin(fn, args), name="fgs-verify-warmup")

    def close(self) -> None:
        if self.client is not None:
            self.client.close()
            self.client = None
        if self.cluster is not None:
            self.cluster.close()
            self.cluster = None
        if self._config is not None:
            self._config.__exit__(None, None, None)
            self._config = None

    def map(self, fn, tasks, *, keys=None, on_done=None) -> list:
        import uuid

        import distributed

        if not tasks:
            return []
        if keys is None:
            run = uuid.uuid4().hex[:12]
            keys = [f"fgs-verify-{run}-{i}" for i in range(len(tasks))]
        futures = self.client.map(fn, list(tasks), key=list(keys), pure=False,
                                  retries=RETRIES)
        where = {}
        for i, f in enumerate(futures):
            where.setdefault(f.key, []).append(i)
        out: list = [None] * len(tasks)
        try:
            for fut in distributed.as_completed(futures):
                try:
                    result = fut.result()
                except distributed.KilledWorker as exc:
                    raise ExecutorFailed(f"Dask task {fut.key} failed on every worker it "
                                         f"was given to ({exc})") from None
                for i in where.pop(fut.key, []):
                    out[i] = result
                    if on_done:
                        on_done(i, result)
        finally:
            for f in futures:
                f.release()
        return out


#: Dask configuration of a local cluster: workers forked from a preloaded fork server, and
#: no statistical profiler in the workers (it samples every 10 ms: on a machine with as many
#: workers as cores its thread takes the cycles the simulations need).
DASK_FORKSERVER = {"distributed.worker.multiprocessing-method": "forkserver",
                   "distributed.worker.profile.enabled": False}

def _local_cluster(jobs: int):
    """A ``LocalCluster`` of ``jobs`` single-threaded worker processes, no dashboard."""
    import logging

    import distributed

    _dask_mp_context()
    return distributed.LocalCluster(
        n_workers=jobs, threads_per_worker=1, processes=True, dashboard_address=None,
        silence_logs=logging.ERROR, env=dict.fromkeys(THREAD_VARS, "1"))


def _dask_mp_context():
    """Dask's multiprocessing context, its fork server preloading distributed and the
    simulation (None without Dask)."""
    try:
        import dask
        from distributed.utils import get_mp_context
    except ImportError:
        return None
    with dask.config.set(DASK_FORKSERVER):
        ctx = get_mp_context()
    if ctx.get_start_method() == "forkserver":
        from . import lifeline

        os.environ[lifeline.ENV] = lifeline.token()
        ctx.set_forkserver_preload(with_lifeline(["distributed",
                                                  "fgs_verify.campaign._preload"]))
    return ctx


@dataclass(frozen=True)
class ExecutorSpec:
    """A validated executor choice; :meth:`open` makes the executor (a context manager)."""

    kind: str = "serial"
    jobs: int = 1
    scheduler: str | None = None
    #: chosen by default (no option given): a campaign of fewer than :data:`AUTO_MIN_RUNS`
    #: runs to simulate then runs serially (a pool would cost more than it saves)
    auto: bool = False

    def for_runs(self, n_runs: int) -> ExecutorSpec:
        """The executor for a campaign of ``n_runs`` simulations: serial when chosen by
        default (``auto``) and ``n_runs`` < :data:`AUTO_MIN_RUNS`, else this one."""
        return ExecutorSpec() if self.auto and n_runs < AUTO_MIN_RUNS else self

    def open(self) -> Executor:
        if self.kind == "serial":
            return SerialExecutor()
        if self.kind == "processes":
            return ProcessExecutor(self.jobs)
        return DaskExecutor(self.jobs, self.scheduler)

    def prestart(self) -> None:
        """Start the fork server of a process pool or of a local Dask cluster now, in the
        background: it imports the simulation (and Dask) while this process loads the
        project, instead of after it (~1 s each). A no-op for the serial executor, an existing
        Dask cluster, and where there is no fork server."""
        if self.kind == "processes":
            ctx = mp_context()
        elif self.kind == "dask" and not self.scheduler:
            ctx = _dask_mp_context()
        else:
            return
        if ctx is not None and ctx.get_start_method() == "forkserver":
            from multiprocessing import forkserver

            forkserver.ensure_running()


def resolve_executor(kind: str | None = None, jobs: int | None = None,
                     scheduler: str | None = None, environ=None,
                     cpus: int | None = None) -> ExecutorSpec:
    """The executor for the options given (:class:`BuildError`, exit 2, when they clash).

    ``kind`` None: ``dask`` with a scheduler, ``processes`` when ``jobs`` > 1, ``serial``
    with ``jobs`` 1; with neither, ``processes`` on every CPU (``auto``: serial for fewer
    than :data:`AUTO_MIN_RUNS` runs) when there is more than one, else ``serial``.
    ``scheduler`` None with ``dask``: ``$DASK_SCHEDULER_ADDRESS``, else a LocalCluster.
    ``jobs`` None: 1 for serial, the number of CPUs (``cpus``, default ``os.cpu_count()``)
    for local pools."""
    environ = os.environ if environ is None else environ
    cpus = max(1, cpus if cpus is not None else (os.cpu_count() or 1))
    if kind is None and jobs is None and not scheduler:
        return ExecutorSpec("processes", cpus, None, auto=True) if cpus > 1 else ExecutorSpec()
    if kind is not None and kind not in EXECUTORS:
        raise BuildError(f"unknown executor {kind!r}; choose one of {', '.join(EXECUTORS)}")
    if jobs is not None and (isinstance(jobs, bool) or jobs < 1):
        raise BuildError(f"--jobs must be >= 1, got {jobs}")
    if kind is None:
        kind = "dask" if scheduler else ("processes" if jobs and jobs > 1 else "serial")
    if scheduler and kind != "dask":
        raise BuildError(f"--scheduler needs --executor dask (got --executor {kind})")
    if kind == "serial" and jobs not in (None, 1):
        raise BuildError("--jobs > 1 needs --executor processes or dask (serial runs one "
                         "simulation at a time)")
    if kind == "dask" and not scheduler:
        scheduler = environ.get(SCHEDULER_ENV, "").strip() or None
    if kind == "dask":
        import importlib.util

        if importlib.util.find_spec("distributed") is None:
            raise ExecutorUnavailable(f"--executor dask needs Dask: {INSTALL_HINT}")
    if jobs is None:
        jobs = 1 if kind == "serial" else cpus
    return ExecutorSpec(kind, int(jobs), scheduler)


def open_executor(kind: str | None = "serial", jobs: int | None = None,
                  scheduler: str | None = None) -> Executor:
    """``resolve_executor(...).open()``: use as ``with open_executor(...) as ex:``."""
    return resolve_executor(kind, jobs, scheduler).open()

