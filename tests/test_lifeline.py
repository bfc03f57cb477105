"""Helper processes end with the process that started them (``campaign.lifeline``): a
watched process ends when the watched one does (pidfd and polling), a reused pid is never
taken for the watched process, a pool's whole tree (fork server, resource tracker, workers)
ends with its SIGKILLed parent — a worker stuck in C code holding the GIL included, which
only the kernel's parent-death signal can end — and the PR_SET_PDEATHSIG pitfall (the
signal follows the *thread* that forked) does not bite a pool first started on a thread
that has since ended. Each case runs in child processes it kills itself (Linux: /proc)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from proc_tree import group_members, kill_group, wait_until

from fgs_verify.campaign import lifeline

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="reads processes from /proc")


def _python(code: str, *args: str, **kw) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", textwrap.dedent(code), *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, **kw)


def _sleeper() -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])


WATCHER = """
    import os, sys, time
    from fgs_verify.campaign import lifeline
    if sys.argv[2] == "poll":
        del os.pidfd_open
    lifeline.watch(sys.argv[1])
    print("watching", flush=True)
    time.sleep(60)
"""


@pytest.mark.parametrize("how", ["pidfd", "poll"])
def test_a_watcher_ends_when_the_watched_process_ends(how):
    target = _sleeper()
    watcher = _python(WATCHER, lifeline.token(target.pid), how)
    try:
        assert watcher.stdout.readline() == b"watching\n"
        time.sleep(0.3)
        assert watcher.poll() is None                      # alive while the target runs
        target.kill()
        target.wait()
        assert watcher.wait(timeout=5) == -signal.SIGKILL  # ended by its lifeline
    finally:
        for p in (target, watcher):
            p.kill()
            p.communicate()


def test_a_reused_pid_is_not_the_watched_process():
    target = _sleeper()   # runs, but not with the start time the token names
    watcher = _python(WATCHER, f"{target.pid}:1", "pidfd")
    try:
        assert watcher.wait(timeout=10) == -signal.SIGKILL
        assert watcher.stdout.read() == b""               # ended before watching
    finally:
        for p in (target, watcher):
            p.kill()
            p.communicate()


def test_token_names_pid_and_start_time():
    tok = lifeline.token()
    pid, _, start = tok.partition(":")
    assert int(pid) == os.getpid() and start.isdigit()
    stat = Path(f"/proc/{os.getpid()}/stat").read_text().rsplit(")", 1)[1].split()
    assert start == stat[19]                               # proc(5): starttime, field 22
    assert lifeline.alive(tok) and not lifeline.alive(f"{pid}:{int(start) + 1}")


POOL_PARENT = """
    import os, re, sys, threading
    from fgs_verify.campaign.executors import process_pool

    def stuck():   # catastrophic backtracking: C code that never releases the GIL
        print("worker", os.getpid(), flush=True)
        return re.match(r"(a+)+$", "a" * 64 + "b")

    def pids():
        return os.getpid(), os.getppid()

    if __name__ == "__main__":
        holder = {}
        def first():   # the first pool (and so the fork server) from a short-lived thread
            holder["pool"] = process_pool(1, preload=())
            holder["pid"] = holder["pool"].submit(pids).result()
        t = threading.Thread(target=first)
        t.start()
        t.join()
        with process_pool(2, preload=()) as pool:   # the server outlived its thread
            assert pool.submit(pids).result()[1] == holder["pid"][1]
        holder["pool"].shutdown()
        pool = process_pool(1, preload=())
        pool.submit(stuck)
        print("started", flush=True)
        threading.Event().wait()
"""


def test_a_killed_parent_takes_its_pool_along_even_a_worker_holding_the_gil(tmp_path):
    (tmp_path / "parent.py").write_text(textwrap.dedent(POOL_PARENT))
    parent = subprocess.Popen([sys.executable, str(tmp_path / "parent.py")],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              start_new_session=True, cwd=tmp_path)
    try:
        lines = [parent.stdout.readline() for _ in range(2)]
        assert sorted(x.split()[0] for x in lines) == [b"started", b"worker"], \
            (lines, parent.stderr.read1())
        worker = int(next(x for x in lines if x.startswith(b"worker")).split()[1])
        tree = group_members(parent.pid)
        assert worker in tree and len(tree) >= 4            # parent, tracker, server, worker
        time.sleep(0.3)
        assert lifeline.alive(lifeline.token(worker))      # still stuck in the regex
        parent.kill()
        parent.wait()
        assert wait_until(lambda: not group_members(parent.pid), 5.0), \
            group_members(parent.pid)
        assert parent.stdout.read() == b""                 # nobody holds its pipes
    finally:
        kill_group(parent.pid)
        parent.communicate()


def test_the_fork_server_module_does_nothing_outside_a_fork_server():
    done = subprocess.run([sys.executable, "-c", textwrap.dedent("""
        import os
        import fgs_verify.campaign._forkserver_lifeline
        from fgs_verify.campaign import lifeline
        print(lifeline._state["server"], os.fork.__name__)
        """)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and done.stdout.split() == ["None", "fork"], done.stderr
