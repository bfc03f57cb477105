"""Imported by the process pool's fork server before it forks any worker: thread limits
first (so numpy's BLAS starts single-threaded), then the simulation modules and the kernels
of the shipped variants (``sim.precompile.VARIANTS``, as a worker runs them), so that every
worker starts with them imported and loaded (see :class:`.executors.ProcessExecutor`)."""

from .executors import limit_threads

limit_threads()

from ..sim import api  # noqa: E402,F401  (the import is the point)
from . import tasks  # noqa: E402,F401
from .fingerprint import source_digest  # noqa: E402

source_digest()   # the identity of the code this server imported, inherited by its workers

from ..sim.precompile import load_for_workers  # noqa: E402

load_for_workers()
