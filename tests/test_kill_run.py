"""A SIGKILLed ``fgs-verify run`` leaves nothing behind: no process of its tree (the fork
server, the resource tracker, pool workers, the report's worker), no pipe held open (a CI
wrapper reading the run's stdout / stderr sees them end), and after the next start no
temporary folder of the dead run.

Each test starts a real run on a copy of the shipped project (one requirement, two runs a
case, two worker processes, an empty cache so the pool is busy) in a new session — its
process group names its whole tree, whoever forked what — and kills it at one moment:
while the fork server imports the simulation, while the workers simulate (a process pool;
a Dask local cluster), while the report's figures are drawn.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
from proc_tree import PipeEnd, children, group_members, kill_group, wait_until
from verify_builders import copy_shipped_project

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="reads the process tree from /proc")

#: What "within a few seconds" allows, from the kill to the last process gone and both
#: pipes at their end (measured: < 0.5 s; generous for a loaded CI machine).
DEADLINE_S = 5.0
#: The longest a run may take to reach the moment it is killed at (a loaded machine).
REACH_S = 240.0


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    return copy_shipped_project(tmp_path_factory.mktemp("kill") / "project")


@pytest.fixture
def tmp_dir():
    """A fresh ``$TMPDIR`` for the run, short (multiprocessing's socket paths must fit)."""
    path = Path(tempfile.mkdtemp(prefix="fgs-kill-", dir="/tmp"))
    yield path
    shutil.rmtree(path, ignore_errors=True)


def _forkservers(pgid: int) -> list[int]:
    return [pid for pid, cmd in group_members(pgid).items()
            if "multiprocessing.forkserver" in cmd]


def _moment_reached(moment: str, pgid: int, err: PipeEnd) -> bool:
    servers = _forkservers(pgid)
    if moment == "fork server importing":
        return bool(servers)
    if moment in ("simulating", "simulating on Dask"):   # the campaign's workers forked
        return err.has("to simulate on ") and any(len(children(s)) >= 2 for s in servers)
    return err.has("simulated ")   # then the verdicts and the report's figures


def _start(project, tmp_dir, work, executor=("--jobs", "2")):
    env = {**os.environ, "TMPDIR": str(tmp_dir), "PYTHONWARNINGS": "ignore",
           "FGS_VERIFY_CACHE_DIR": str(work / "cache")}
    env.pop("FGS_VERIFY_RENDER_WORKER", None)   # the report's worker process too
    return subprocess.Popen(
        [sys.executable, "-m", "fgs_verify", "--project", str(project), "run",
         "--only", "GB-FGS-020", "--max-runs", "2", *executor,
         "--out", str(work / "out")],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, start_new_session=True)


DASK = pytest.param("simulating on Dask", marks=pytest.mark.skipif(
    importlib.util.find_spec("distributed") is None, reason="needs the dask extra"))


@pytest.mark.parametrize("moment", ["fork server importing", "simulating", "figures", DASK])
def test_a_killed_run_leaves_no_process_no_open_pipe_and_no_temp_folder(project, tmp_path,
                                                                        tmp_dir, moment):
    executor = ("--executor", "dask", "--jobs", "2") if "Dask" in moment else ("--jobs", "2")
    proc = _start(project, tmp_dir, tmp_path, executor)
    pgid = proc.pid
    out, err = PipeEnd(proc.stdout), PipeEnd(proc.stderr)
    try:
        assert wait_until(lambda: _moment_reached(moment, pgid, err) or proc.poll() is not None,
                          REACH_S), f"the run did not reach '{moment}'"
        if moment == "figures":
            time.sleep(0.3)
        tree = group_members(pgid)
        assert proc.poll() is None, f"the run ended before '{moment}': {''.join(err.lines)}"
        assert len(tree) >= 3, tree   # the run, the resource tracker, the fork server, ...
        killed_at = time.monotonic()
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()

        gone = wait_until(lambda: not group_members(pgid), DEADLINE_S)
        left = group_members(pgid)
        ended = wait_until(lambda: out.eof_at is not None and err.eof_at is not None, 1.0)
        assert gone, (f"killed at '{moment}', {len(left)} of the {len(tree)} processes of its "
                      f"tree outlived it: {sorted(left.values())}")
        assert ended, "the run's stdout / stderr did not reach their end: a reader would hang"
        assert max(out.eof_at, err.eof_at) - killed_at < DEADLINE_S
    finally:
        kill_group(pgid)
        proc.wait()
        for end in (out, err):
            end.close()

    assert any(tmp_dir.iterdir()), "the run had made no temporary folder: nothing was tested"
    nxt = subprocess.run([sys.executable, "-m", "fgs_verify", "--project", str(project),
                          "list"], env={**os.environ, "TMPDIR": str(tmp_dir)},
                         capture_output=True, timeout=120)
    assert nxt.returncode == 0, nxt.stderr.decode()
    assert sorted(p.name for p in tmp_dir.iterdir()) == [], \
        "the next start left temporary folders of the killed run"
