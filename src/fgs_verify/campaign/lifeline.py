"""Helper processes that end with the fgs-verify process that started them, even when it is
killed (SIGKILL gives it no chance to stop them).

The process tree of a run with a process pool (Linux, the fork server)::

    fgs-verify (M) ── resource tracker (T)     exits when its pipe closes: every holder
                   │                            (M and the workers) gone
                   └─ fork server (F) ─┬─ pool workers, report worker, Dask processes (W)

Without help, W blocks for ever on its task queue (it holds both ends of that pipe itself),
F waits for its "alive" pipe, of which every W holds a copy, and T for W's copies of its
pipe: all three outlive a killed M and keep M's stdout / stderr open (a CI wrapper reading
them waits for ever). Here:

* F imports :data:`FORKSERVER_MODULE` first (``pools.mp_context`` puts it at the head
  of the fork server's preload list): a :func:`watch` thread ends F when M ends (also while
  F still imports the simulation), and an at-fork hook gives every child F forks
  ``PR_SET_PDEATHSIG(SIGKILL)``, so W is killed by the kernel the moment F ends (whatever W
  is doing: a compiled kernel holding the GIL included). PDEATHSIG fires when the *thread*
  that forked the child ends, not the process: F forks on its main thread, which lives as
  long as F; M's children are started from whichever thread needs a pool first (the report
  worker's start thread ends at once), so M's children are watched, never PDEATHSIG'ed.
* every pool worker also :func:`watch`\\ es M itself (``pools.process_pool``'s
  initializer): the guard where there is no fork server (spawn) or no PDEATHSIG.
* T then sees its pipe close and exits, as it does after a normal run.

:func:`watch` waits on a pidfd (Linux >= 5.3: readable once M has exited, zombie or not),
else polls every :data:`POLL_S`. A watched process is named by :func:`token` — its pid and
start time — so a pid reused after M's death is never mistaken for M.
"""

from __future__ import annotations

import os
import signal
import sys
import threading

#: The module the fork server imports first (see the module docstring).
FORKSERVER_MODULE = "fgs_verify.campaign._forkserver_lifeline"
#: Environment variable: the :func:`token` of the process that starts the fork server.
ENV = "FGS_VERIFY_LIFELINE"
#: Polling period where there is no pidfd (s).
POLL_S = 0.25
PR_SET_PDEATHSIG = 1

_state: dict = {"pidfd": None, "server": None, "forker": None}


def _start_time(pid: int) -> str | None:
    """The start time of ``pid`` (clock ticks after boot, ``/proc/PID/stat`` field 22), ""
    where there is no /proc, None when the process does not exist or is a zombie."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            fields = f.read().rsplit(b")", 1)[1].split()
    except FileNotFoundError:
        return None if os.path.isdir("/proc/self") else _exists(pid)
    except OSError:
        return None
    return None if fields[0] in (b"Z", b"X") else fields[19].decode()


def _exists(pid: int) -> str | None:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return None
    except PermissionError:
        pass
    return ""


def token(pid: int | None = None) -> str:
    """``"PID:START"`` naming process ``pid`` (default: this one) for :func:`watch`."""
    pid = os.getpid() if pid is None else pid
    return f"{pid}:{_start_time(pid) or ''}"


def alive(tok: str) -> bool:
    """Whether the process named by ``tok`` (:func:`token`) still runs (not a zombie)."""
    pid, _, start = tok.partition(":")
    now = _start_time(int(pid))
    return now is not None and (not start or not now or now == start)


def end_this_process() -> None:
    """SIGKILL this process (``os._exit`` where there is no SIGKILL): no clean-up runs, as
    for a process killed from outside."""
    kill = getattr(signal, "SIGKILL", None)
    if kill is not None:
        os.kill(os.getpid(), kill)
    os._exit(70)


def watch(tok: str) -> None:
    """End this process when the process named by ``tok`` ends (at once when it already
    has): a daemon thread waits for it. Watching oneself does nothing."""
    pid = int(tok.partition(":")[0] or os.getpid())
    if pid == os.getpid():
        return
    fd = None
    try:
        fd = os.pidfd_open(pid)
    except ProcessLookupError:
        end_this_process()
    except (AttributeError, OSError):   # no pidfd here: poll
        fd = None
    if not alive(tok):   # gone, a zombie, or its pid now names another process
        end_this_process()
    _state["pidfd"] = fd
    threading.Thread(target=_wait, args=(tok, fd), name="fgs-verify-lifeline",
                     daemon=True).start()


def _wait(tok: str, fd: int | None) -> None:
    import select

    if fd is not None:
        try:
            select.select([fd], [], [])
        except (OSError, ValueError):   # the fd closed under us (a fork child): poll
            fd = None
    if fd is None:
        import time

        while alive(tok):
            time.sleep(POLL_S)
    end_this_process()


def set_parent_death_signal(sig: int | None = None) -> bool:
    """``prctl(PR_SET_PDEATHSIG, sig)`` (default SIGKILL) on Linux: the kernel sends ``sig``
    to this process when the thread that forked it ends. False where unavailable."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        sig = signal.SIGKILL if sig is None else sig
        return libc.prctl(PR_SET_PDEATHSIG, int(sig), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def install_in_forkserver() -> None:
    """In the fork server (imported as :data:`FORKSERVER_MODULE`): watch the process that
    started it and make every child it forks die with it (see the module docstring)."""
    parent = os.getppid()
    tok = os.environ.get(ENV, "")
    if tok and tok.partition(":")[0] != str(parent):
        if not alive(tok):   # the starter ended before this ran (we were reparented)
            end_this_process()
        tok = ""   # inherited from further up: the parent started this server
    _state["server"] = os.getpid()
    import warnings

    # Python >= 3.12 warns at each fork of a process with threads; the one thread here waits
    # in select / sleep and holds nothing a forked child could need.
    warnings.filterwarnings("ignore", category=DeprecationWarning,
                            message=r"This process \(pid=\d+\) is multi-threaded")
    if hasattr(os, "register_at_fork"):
        os.register_at_fork(before=_before_fork, after_in_child=_after_fork_in_child)
    watch(tok or token(parent))


def _before_fork() -> None:
    _state["forker"] = os.getpid()


def _after_fork_in_child() -> None:
    """In a child the fork server just forked (the hook is inherited by the children's own
    forks, which it leaves alone): die with the fork server, at once if it already died."""
    if _state["forker"] != _state["server"]:
        return
    fd, _state["pidfd"] = _state["pidfd"], None
    if fd is not None:
        os.close(fd)
    set_parent_death_signal()
    if os.getppid() != _state["server"]:   # the server ended before the signal was set
        os._exit(70)
