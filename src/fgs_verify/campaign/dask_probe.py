"""Is there a Dask scheduler at ``--scheduler ADDRESS``? Asked before anything is created.

A Dask scheduler's TCP listener sends its handshake as soon as a connection is accepted:
an 8-byte little-endian message length, the frame count and lengths, then a msgpack map
naming ``compression``, ``python`` and ``pickle-protocol``. :func:`probe_scheduler` opens
one connection, reads that greeting and closes, all within :data:`PROBE_TIMEOUT_S`:

* refused, unreachable, or a name that does not resolve: refused at once;
* a port that says nothing: asked ``HEAD / HTTP/1.0``; an HTTP answer is named (the
  dashboard's port, 8787 by default, instead of the scheduler's, 8786); silence is "nothing
  Dask-like answered";
* a greeting that is not Dask's (another protocol, a length no handshake has): refused.

Without this check ``distributed.Client`` read an HTTP answer as a message length and asked
for 3 EiB, or waited 20 s for a closed port. ``tls://`` addresses are only connected to (the
greeting is encrypted); other transports (``inproc://``, ``ucx://``) are left to Dask.
"""

from __future__ import annotations

import socket
import time

from .executors import ExecutorUnavailable

#: Longest the probe waits for a connection and a greeting, s.
PROBE_TIMEOUT_S = 5.0
#: Of that, how long a silent port is given before it is asked whether it speaks HTTP, s.
SILENCE_S = 1.5
#: Dask's default ports (for the message naming the usual mix-up).
SCHEDULER_PORT, DASHBOARD_PORT = 8786, 8787
_MARKERS = (b"compression", b"pickle-protocol", b"python")


def split_address(address: str) -> tuple[str, str, int]:
    """``(scheme, host, port)`` of ``tcp://host:port``, ``host:port``, ``host`` (port 8786),
    ``[::1]:8786``. Raises :class:`ExecutorUnavailable` on a malformed address."""
    scheme, _, rest = address.strip().rpartition("://")
    scheme = scheme or "tcp"
    rest = rest.rstrip("/")
    if rest.startswith("["):                       # [IPv6]:port
        host, _, tail = rest[1:].partition("]")
        port_text = tail.lstrip(":")
    elif rest.count(":") == 1:
        host, port_text = rest.split(":")
    else:
        host, port_text = rest, ""
    try:
        port = int(port_text) if port_text else SCHEDULER_PORT
    except ValueError:
        port = -1
    if not host or not 0 < port < 65536:
        raise ExecutorUnavailable(f"--scheduler {address!r} is not an address like "
                                  f"tcp://HOST:{SCHEDULER_PORT}")
    return scheme, host, port


def _greeting_problem(data: bytes) -> str | None:
    """Why ``data`` (the first bytes the port sent) is not a Dask handshake, or None."""
    if data.startswith(b"HTTP/"):
        return "it speaks HTTP"
    if len(data) >= 8:
        length = int.from_bytes(data[:8], "little")
        if 0 < length < 1 << 20 and any(m in data for m in _MARKERS):
            return None
    return f"its greeting is not Dask's ({data[:16]!r})"


def probe_scheduler(address: str, timeout_s: float = PROBE_TIMEOUT_S) -> None:
    """Return when a Dask scheduler answers at ``address``, else raise
    :class:`ExecutorUnavailable` naming what is there instead, within ``timeout_s``."""
    scheme, host, port = split_address(address)
    if scheme not in ("tcp", "tls"):
        return
    deadline = time.monotonic() + timeout_s
    where = f"the Dask scheduler at {address}"
    try:
        sock = socket.create_connection((host, port), timeout=timeout_s)
    except socket.gaierror as exc:
        raise ExecutorUnavailable(f"cannot reach {where}: {host!r} does not resolve "
                                  f"({exc.strerror or exc})") from None
    except TimeoutError:
        raise ExecutorUnavailable(f"cannot reach {where}: no answer within "
                                  f"{timeout_s:g} s") from None
    except OSError as exc:
        raise ExecutorUnavailable(f"cannot reach {where}: {exc.strerror or exc}") from None
    with sock:
        if scheme == "tls":
            return
        data = _read(sock, deadline, min(SILENCE_S, timeout_s / 2))
        if not data:          # a server that waits for the client to speak first
            try:
                sock.sendall(b"HEAD / HTTP/1.0\r\n\r\n")
            except OSError:
                pass
            data = _read(sock, deadline, max(deadline - time.monotonic(), 0.05))
            if not data:
                raise ExecutorUnavailable(f"{where}: the port accepts connections but "
                                          "nothing Dask-like answered (no greeting, no "
                                          f"answer to HTTP either, within {timeout_s:g} s; "
                                          "is it a scheduler's port, "
                                          f"{SCHEDULER_PORT} by default?)")
    problem = _greeting_problem(data)
    if problem is not None:
        hint = (f" (the dashboard's port? Dask serves it on {DASHBOARD_PORT} and the "
                f"scheduler on {SCHEDULER_PORT})" if "HTTP" in problem else "")
        raise ExecutorUnavailable(f"{where} is not a Dask scheduler: {problem}{hint}")


def _read(sock: socket.socket, deadline: float, wait_s: float) -> bytes:
    """The first bytes (a greeting, an HTTP status line, up to ~64 bytes) arriving within
    ``wait_s`` (and before ``deadline``)."""
    end = min(deadline, time.monotonic() + wait_s)
    out = b""
    while len(out) < 64 and not out.startswith(b"HTTP/") \
            and not any(m in out for m in _MARKERS) and time.monotonic() < end:
        sock.settimeout(max(end - time.monotonic(), 0.01))
        try:
            chunk = sock.recv(256)
        except TimeoutError:
            break
        except OSError:
            break
        if not chunk:
            break
        out += chunk
    return out
