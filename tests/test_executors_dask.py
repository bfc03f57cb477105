"""A real Dask cluster on 127.0.0.1 (a scheduler and two workers, as subprocesses started and
stopped here): campaigns through ``--scheduler`` and a LocalCluster give results identical
to a serial run, also when a worker is killed in the middle of the campaign."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed")

from fgs_verify.campaign.engine import ScenarioRequest, run_scenarios
from fgs_verify.sim.scenario import Scenario
from fgs_verify.campaign.executors import DaskExecutor
from fgs_verify.campaign.progress import Progress
from fgs_verify.cli import main

from campaign_builders import small_project, strip_volatile

#: Environment of the cluster processes: one thread each, no warnings as errors.
ENV = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
       "MKL_NUM_THREADS": "1", "NUMBA_NUM_THREADS": "1", "PYTHONWARNINGS": "ignore",
       "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}


def _dask(*args: str, log: Path) -> subprocess.Popen:
    with open(log, "wb") as fh:          # the child keeps its own copy of the handle
        return subprocess.Popen([sys.executable, "-m", "dask", *args], env=ENV,
                                stdout=subprocess.DEVNULL, stderr=fh)


class Cluster:
    """``dask scheduler`` on a free port (it writes its address to a scheduler file) and
    ``workers`` ``dask worker`` processes without nanny (killing one kills the worker)."""

    def __init__(self, tmp: Path, workers: int = 2):
        self.procs: list[subprocess.Popen] = []
        try:
            self._start(tmp, workers)
        except BaseException:
            self.stop()
            raise

    def _start(self, tmp: Path, workers: int) -> None:
        sched_file = tmp / "scheduler.json"
        self.procs += [
            _dask("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                  "--scheduler-file", str(sched_file), log=tmp / "scheduler.log")]
        deadline = time.monotonic() + 60
        while not sched_file.is_file() or not sched_file.read_text().strip():
            assert time.monotonic() < deadline, (tmp / "scheduler.log").read_text()
            time.sleep(0.1)
        time.sleep(0.1)
        self.address = json.loads(sched_file.read_text())["address"]
        self.workers = [_dask("worker", self.address, "--nthreads", "1", "--no-nanny",
                              "--no-dashboard", "--host", "127.0.0.1", "--name", f"w{i}",
                              log=tmp / f"worker{i}.log") for i in range(workers)]
        self.procs += self.workers
        from distributed import Client

        with Client(self.address, timeout="30s") as c:
            c.wait_for_workers(workers, timeout=90)

    def stop(self) -> None:
        """Kill every process (throwaway processes: no graceful retirement to wait for)."""
        for p in reversed(self.procs):
            if p.poll() is None:
                p.kill()
        for p in self.procs:
            p.wait()


@pytest.fixture
def cluster(tmp_path):
    where = tmp_path / "cluster"
    where.mkdir()
    c = Cluster(where)
    try:
        yield c
    finally:
        c.stop()


def _run(root: Path, out: Path, *args: str) -> dict:
    code = main(["--project", str(root), "run", "--out", str(out), "--format", "json",
                 "--no-cache", *args])
    assert code in (0, 1)
    return strip_volatile(json.loads((out / "results.json").read_text()))


def test_campaign_through_a_scheduler_equals_the_serial_run(cluster, tmp_path, capsys):
    root = small_project(tmp_path / "p", runs=8, second_model=True)
    serial = _run(root, tmp_path / "serial", "--executor", "serial")
    dask = _run(root, tmp_path / "dask", "--scheduler", cluster.address)
    assert dask == serial
    err = capsys.readouterr().err
    assert f"dask {cluster.address} (2 workers)" in err


def test_local_cluster_equals_the_serial_run(tmp_path):
    root = small_project(tmp_path / "p", runs=6)
    assert _run(root, tmp_path / "local", "--executor", "dask", "--jobs", "2") == _run(
        root, tmp_path / "serial", "--executor", "serial")


class KillAfterFirst(Progress):
    """Progress that kills a worker process as soon as the first task is done."""

    def __init__(self, victim: subprocess.Popen):
        super().__init__(None)
        self.victim, self.done_at_kill = victim, None

    def advance(self, n: int = 1) -> None:
        super().advance(n)
        if self.done_at_kill is None:
            self.done_at_kill = self._done
            self.victim.kill()
            self.victim.wait()


def test_a_worker_killed_mid_campaign_changes_nothing(cluster, superbit_path):
    from fgs_verify.spec import load_model

    model = load_model(superbit_path)
    sc = Scenario(controller="lqr", sensors="fsc+gyro", duration_s=20.0, settle_s=1.0)
    req = [ScenarioRequest(model, sc, list(range(100, 130)))]
    serial = run_scenarios(req)
    killer = KillAfterFirst(cluster.workers[0])
    with DaskExecutor(jobs=1, scheduler=cluster.address) as ex:
        got = run_scenarios(req, executor=ex, progress=killer, seeds_per_task=1)
        assert ex.workers == 1                                  # one is really gone
    assert killer.done_at_kill == 1 and got.simulated == 30     # killed with 29 to go
    assert cluster.workers[0].returncode is not None
    assert {s: dict(r.metrics) for s, r in got.outcomes[0].records.items()} == {
        s: dict(r.metrics) for s, r in serial.outcomes[0].records.items()}
