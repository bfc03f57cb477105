"""One temporary folder per fgs-verify process (``campaign.scratch``): everything the process
and its helpers put in ``$TMPDIR`` lands in it, it is gone after a normal exit (also when
multiprocessing, whose own finaliser removes its ``pymp-*`` inside it, was loaded first),
and a start-up sweep removes the folders of ended processes, never one of a process that
runs — which keeps working (its fork server's socket is in that folder). Every case runs
in child processes on a fresh, short ``$TMPDIR``."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

import pytest

from fgs_verify.campaign import scratch

pytestmark = pytest.mark.skipif(os.name != "posix", reason="flock and fork server")


@pytest.fixture
def tmp_dir():
    """A fresh ``$TMPDIR``, short (multiprocessing's socket paths must fit)."""
    path = Path(tempfile.mkdtemp(prefix="fgs-scratch-", dir="/tmp"))
    yield path
    shutil.rmtree(path, ignore_errors=True)


def _env(tmp_dir: Path) -> dict:
    return {**os.environ, "TMPDIR": str(tmp_dir)}


def _run(code: str, tmp_dir: Path, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], env=_env(tmp_dir),
                          capture_output=True, text=True, timeout=120, **kw)


def _cli(tmp_dir: Path, *argv: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "fgs_verify", *argv], env=_env(tmp_dir),
                          capture_output=True, text=True, timeout=120)


USE_POOL = """
    {first}
    import os, tempfile
    from fgs_verify.campaign import scratch
    from fgs_verify.campaign.executors import process_pool

    if __name__ == "__main__":
        with scratch.session() as folder:
            assert tempfile.gettempdir() == folder == os.environ["TMPDIR"], folder
            with process_pool(1, preload=()) as pool:
                child_tmp = pool.submit(tempfile.gettempdir).result()
            tempfile.mkdtemp(prefix="left-behind-")
            print(folder, child_tmp)
        assert tempfile.gettempdir() != folder   # restored after the block
"""


@pytest.mark.parametrize("first", ["", "import multiprocessing.util"])
def test_the_folder_holds_the_tree_s_temp_files_and_is_gone_after_exit(tmp_dir, first):
    done = _run(USE_POOL.format(first=first), tmp_dir)
    assert done.returncode == 0 and done.stderr == "", done.stderr
    folder, child_tmp = done.stdout.split()
    assert Path(folder).parent == tmp_dir
    assert Path(folder).name.startswith("fgs-verify-")
    assert child_tmp == folder                           # inherited by the pool's workers
    assert list(tmp_dir.iterdir()) == []                 # pymp-*, left-behind-* and all


HOLDER = """
    import sys
    from fgs_verify.campaign import scratch
    from fgs_verify.campaign.executors import process_pool

    def square(x):
        return x * x

    if __name__ == "__main__":
        with scratch.session() as folder:
            with process_pool(1, preload=()) as pool:
                assert pool.submit(square, 3).result() == 9
            print(folder, flush=True)
            sys.stdin.readline()   # another fgs-verify starts meanwhile
            with process_pool(1, preload=()) as pool:   # a new worker: the server's socket
                print(pool.submit(square, 4).result(), flush=True)
            sys.stdin.readline()
"""


def test_the_sweep_keeps_a_running_process_s_folder_and_removes_a_killed_one(tmp_dir,
                                                                              tmp_path):
    (tmp_path / "holder.py").write_text(textwrap.dedent(HOLDER))   # its workers import it
    holder = subprocess.Popen([sys.executable, str(tmp_path / "holder.py")], cwd=tmp_path,
                              env=_env(tmp_dir), stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True)
    try:
        folder = Path(holder.stdout.readline().strip())
        assert folder.name and (folder / scratch.LOCK_NAME).is_file(), holder.stderr.read()
        assert _cli(tmp_dir, "--version").returncode == 0
        other = _cli(tmp_dir, "list", "metrics")          # a second fgs-verify: it sweeps
        assert other.returncode == 0, other.stderr
        assert folder.is_dir()                             # the running one's folder kept
        holder.stdin.write("\n")
        holder.stdin.flush()
        assert holder.stdout.readline().strip() == "16"    # ... and it keeps working
        holder.send_signal(signal.SIGKILL)
        holder.wait()
        assert folder.is_dir()                             # a killed process removes nothing
        assert _cli(tmp_dir, "list", "metrics").returncode == 0
        assert list(tmp_dir.iterdir()) == []               # the next start did
    finally:
        holder.kill()
        holder.communicate()


def test_the_sweep_touches_only_fgs_verify_folders_of_ended_processes(tmp_dir, tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    dead_pid = int(dead.stdout)
    live_pid = os.getpid()
    ended = tmp_dir / f"fgs-verify-{dead_pid}-ab12"        # ended owner, lock free
    ended.mkdir()
    (ended / scratch.LOCK_NAME).touch()
    (ended / "pymp-xyz").mkdir()
    no_lock_dead = tmp_dir / f"fgs-verify-{dead_pid}-cd34"
    no_lock_dead.mkdir()
    staging_dead = tmp_dir / f".fgs-verify-{dead_pid}-ef56"
    staging_dead.mkdir()
    no_lock_live = tmp_dir / f"fgs-verify-{live_pid}-cd34"   # e.g. being made: pid decides
    no_lock_live.mkdir()
    staging_live = tmp_dir / f".fgs-verify-{live_pid}-ef56"
    staging_live.mkdir()
    others = [tmp_dir / n for n in ("pymp-abc", "fgs-verify-raster-abc", "fgs-verify-12-zz",
                                    f"fgs-verify-{dead_pid}-ab12x", "fgs-verify-figures-1")]
    for p in others:
        p.mkdir()
    target = tmp_path / "not-mine"
    target.mkdir()
    (target / "keep").touch()
    link = tmp_dir / f"fgs-verify-{dead_pid}-0000"
    link.symlink_to(target)
    afile = tmp_dir / f"fgs-verify-{dead_pid}-1111"
    afile.touch()

    removed = scratch.sweep(str(tmp_dir))
    assert sorted(removed) == sorted(str(p) for p in (ended, no_lock_dead, staging_dead))
    for p in (no_lock_live, staging_live, *others, afile):
        assert p.exists(), p
    assert link.is_symlink() and (target / "keep").exists()


def test_a_tmpdir_too_deep_for_sockets_is_left_as_it_is(tmp_dir):
    deep = tmp_dir / ("d" * (scratch.MAX_BASE_BYTES - len(str(tmp_dir))))
    deep.mkdir()
    done = _run(USE_POOL.format(first="").replace("assert tempfile", "pass  # "), deep)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split()[0] == "None"                # no folder: a pool still works


def test_two_concurrent_runs_share_a_tmpdir_and_leave_it_empty(tmp_dir, tmp_path):
    from campaign_builders import small_project

    root = small_project(tmp_path / "p", runs=4)
    procs = [subprocess.Popen([sys.executable, "-m", "fgs_verify", "--project", str(root),
                               "run", "--jobs", "2", "--format", "json", "--no-progress",
                               "--out", str(tmp_path / name),
                               "--cache-dir", str(tmp_path / f"cache-{name}")],
                              env={**_env(tmp_dir), "PYTHONWARNINGS": "ignore"},
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for name in ("one", "two")]
    for p in procs:
        _, err = p.communicate(timeout=600)
        assert p.returncode == 0, err
        assert "Traceback" not in err, err
    assert (tmp_path / "one" / "results.json").is_file()
    assert (tmp_path / "two" / "results.json").is_file()
    assert list(tmp_dir.iterdir()) == []
