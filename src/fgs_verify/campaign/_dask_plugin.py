"""The Dask worker plugin of :mod:`.executors` (imported only when Dask is used)."""

from __future__ import annotations

from distributed import WorkerPlugin


class CallPlugin(WorkerPlugin):
    """Calls ``fn(*args)`` on every worker, present and future (thread limits, warm-up)."""

    def __init__(self, fn, args):
        self.fn, self.args = fn, tuple(args)

    def setup(self, worker) -> None:
        self.fn(*self.args)
