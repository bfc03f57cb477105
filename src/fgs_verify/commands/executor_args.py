"""Options of every command that runs simulations: executor, workers, Dask scheduler, cache.

::

    add_executor_arguments(parser)      # --executor, --jobs, --scheduler
    spec = executor_from_args(args)     # ExecutorSpec (exit 2 on a bad combination)
    with spec.open() as ex: ex.map(fn, tasks)   # or pass spec to campaign.engine.run_scenarios

    add_cache_arguments(parser)         # --cache-dir, --no-cache
    cache = cache_from_args(args, project_dir)   # ResultCache or None
"""

from __future__ import annotations

EXECUTOR_HELP = (
    "where the simulations run: serial (this process), processes (--jobs local worker "
    "processes), dask (an existing Dask cluster given by --scheduler or "
    "$DASK_SCHEDULER_ADDRESS, else a local Dask cluster of --jobs workers; needs "
    'pip install "fgs-verify[dask]"). Default: processes on every CPU when the machine '
    "has more than one and at least 24 runs are to be simulated, else serial; processes "
    "with --jobs > 1, serial with --jobs 1, dask with --scheduler. Results are identical "
    "bit for bit on every executor")


def add_executor_arguments(p, *, what: str = "simulations") -> None:
    """``--executor``, ``--jobs``, ``--scheduler`` (see :data:`EXECUTOR_HELP`)."""
    p.add_argument("--executor", choices=("serial", "processes", "dask"), default=None,
                   help=EXECUTOR_HELP)
    p.add_argument("--jobs", metavar="N", type=int, default=None,
                   help=f"worker processes for the {what} (processes, or a local Dask "
                        "cluster; default: the number of CPUs; 1 means serial); results "
                        "do not depend on N")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="address of a running Dask scheduler (e.g. tcp://10.0.0.5:8786; "
                        "implies --executor dask; default $DASK_SCHEDULER_ADDRESS). Its "
                        "workers need the same fgs-verify, numpy and numba installed")


def executor_from_args(args, *, prestart: bool = True):
    """The :class:`~fgs_verify.campaign.executors.ExecutorSpec` the options ask for; a
    ``--scheduler`` (or ``$DASK_SCHEDULER_ADDRESS``) that is no Dask scheduler is refused
    here (:func:`~fgs_verify.campaign.dask_probe.probe_scheduler`), before anything is
    written. ``prestart``: start its fork server now (it imports the simulation while the
    project loads; otherwise the campaign starts it once it knows something is to be
    simulated)."""
    from ..campaign.executors import resolve_executor

    spec = resolve_executor(getattr(args, "executor", None), getattr(args, "jobs", None),
                            getattr(args, "scheduler", None))
    if spec.kind == "dask" and spec.scheduler:   # before any output exists: fail within 5 s
        from ..campaign.dask_probe import probe_scheduler

        probe_scheduler(spec.scheduler)
    if prestart:
        spec.prestart()   # a process pool's server imports the simulation while we load
    return spec


def cache_likely_serves(cache) -> bool:
    """True when ``cache`` (a ``ResultCache`` or None) was last written by this very code
    (its recorded code identity is this process's): a rerun it most likely serves whole,
    where a fork server started at once would import the simulation for nothing
    (~1.3 CPU s on the other core)."""
    if cache is None:
        return False
    from ..campaign.fingerprint import code_identity

    return cache.recorded_identity() == code_identity()


def add_cache_arguments(p) -> None:
    """``--cache-dir DIR`` and ``--no-cache``."""
    p.add_argument("--cache-dir", metavar="DIR", default=None,
                   help="result cache folder (default: $FGS_VERIFY_CACHE_DIR, else "
                        "<project>/.fgs-verify/cache); runs whose model, scenario, seed, "
                        "code and library versions are unchanged are read from it instead "
                        "of simulated")
    p.add_argument("--no-cache", action="store_true",
                   help="simulate every run; read and write no cache")


def cache_from_args(args, project_dir):
    """The :class:`~fgs_verify.campaign.cache.ResultCache` to use, or None (``--no-cache``)."""
    if getattr(args, "no_cache", False):
        return None
    from ..campaign.cache import ResultCache, resolve_cache_dir

    return ResultCache(resolve_cache_dir(getattr(args, "cache_dir", None), project_dir))


def progress_from_args(args) -> str | None:
    """``"bar"`` on a terminal, ``"lines"`` otherwise, None with ``--no-progress``."""
    if getattr(args, "no_progress", False):
        return None
    from ..campaign.progress import default_mode

    return default_mode()
