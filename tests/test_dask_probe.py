"""``--scheduler`` is probed before anything is created (issue 25 fault 5): an HTTP port (a
Dask dashboard), a silent port and a refused one are refused within 5 s with exit 2 and no
``--out`` folder; a port that greets like a Dask scheduler passes. The servers are threads
here (no Dask cluster)."""

from __future__ import annotations

import http.server
import socket
import socketserver
import threading
import time
from pathlib import Path

import pytest

from fgs_verify.campaign.dask_probe import probe_scheduler, split_address
from fgs_verify.campaign.executors import ExecutorUnavailable
from fgs_verify.cli import main

from campaign_builders import small_project

#: The first bytes a distributed 2025 scheduler sends on accepting a connection.
DASK_GREETING = (b":\x00\x00\x00\x00\x00\x00\x00\x01\x00\x00\x00\x00\x00\x00\x00*\x00\x00\x00"
                 b"\x00\x00\x00\x00\x83\xabcompression\xc0\xa6python\x93\x03\x0b\x07"
                 b"\xafpickle-protocol\x05")


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args) -> None:
        pass


def _serve(server: socketserver.BaseServer):
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    return server


@pytest.fixture
def http_port():
    server = _serve(socketserver.ThreadingTCPServer(("127.0.0.1", 0), _Quiet))
    yield server.server_address[1]
    server.shutdown()
    server.server_close()


class _Greeter(socketserver.BaseRequestHandler):
    greeting = DASK_GREETING

    def handle(self) -> None:
        if self.greeting:
            self.request.sendall(self.greeting)
        self.request.settimeout(6)
        try:
            self.request.recv(64)
        except OSError:
            pass


def _tcp_server(greeting: bytes):
    handler = type("H", (_Greeter,), {"greeting": greeting})
    server = socketserver.ThreadingTCPServer(("127.0.0.1", 0), handler)
    server.daemon_threads = True
    return _serve(server)


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _refused(address: str) -> tuple[str, float]:
    start = time.monotonic()
    with pytest.raises(ExecutorUnavailable) as exc:
        probe_scheduler(address)
    return str(exc.value), time.monotonic() - start


def test_an_http_port_is_refused_naming_the_dashboard_mix_up(http_port):
    msg, took = _refused(f"tcp://127.0.0.1:{http_port}")
    assert took < 5
    assert msg == (f"the Dask scheduler at tcp://127.0.0.1:{http_port} is not a Dask scheduler: "
                   "it speaks HTTP (the dashboard's port? Dask serves it on 8787 and the "
                   "scheduler on 8786)")


def test_a_refused_port_fails_at_once():
    port = _closed_port()
    msg, took = _refused(f"127.0.0.1:{port}")
    assert took < 1 and msg.startswith(f"cannot reach the Dask scheduler at 127.0.0.1:{port}: ")
    assert "refused" in msg.lower()


def test_a_silent_port_is_refused_within_the_timeout():
    server = _tcp_server(b"")
    try:
        msg, took = _refused(f"tcp://127.0.0.1:{server.server_address[1]}")
    finally:
        server.shutdown()
        server.server_close()
    assert took < 5.5 and "nothing Dask-like answered (no greeting, no answer to HTTP" in msg


def test_another_protocol_is_refused_and_a_dask_greeting_passes():
    other = _tcp_server(b"SSH-2.0-OpenSSH_9.6\r\n")
    dask = _tcp_server(DASK_GREETING)
    try:
        msg, _ = _refused(f"tcp://127.0.0.1:{other.server_address[1]}")
        assert "its greeting is not Dask's (b'SSH-2.0-OpenSSH_')" in msg
        start = time.monotonic()
        probe_scheduler(f"tcp://127.0.0.1:{dask.server_address[1]}")     # no exception
        assert time.monotonic() - start < 1                                # no waiting
    finally:
        for s in (other, dask):
            s.shutdown()
            s.server_close()


@pytest.mark.parametrize("address, parts", [
    ("tcp://10.0.0.5:8786", ("tcp", "10.0.0.5", 8786)), ("host", ("tcp", "host", 8786)),
    ("[::1]:9000", ("tcp", "::1", 9000)), ("tls://h:1/", ("tls", "h", 1))])
def test_addresses(address, parts):
    assert split_address(address) == parts


@pytest.mark.parametrize("bad", ["tcp://:8786", "tcp://h:port", "h:70000"])
def test_malformed_addresses(bad):
    with pytest.raises(ExecutorUnavailable, match="is not an address like tcp://HOST:8786"):
        split_address(bad)


@pytest.mark.parametrize("target", ["http", "closed"])
def test_run_with_a_bad_scheduler_exits_2_fast_and_creates_no_out_folder(
        tmp_path, capsys, http_port, target):
    root = small_project(tmp_path / "p")
    port = http_port if target == "http" else _closed_port()
    out = tmp_path / "reports"
    start = time.monotonic()
    rc = main(["--project", str(root), "run", "--out", str(out), "--format", "json",
               "--no-progress", "--no-cache", "--scheduler", f"tcp://127.0.0.1:{port}"])
    took = time.monotonic() - start
    err = capsys.readouterr().err
    assert rc == 2 and took < 5
    assert err.startswith("fgs-verify: error: ") and len(err.strip().splitlines()) == 1
    assert "EiB" not in err and "Traceback" not in err
    assert not out.exists() and not Path(root / ".fgs-verify").exists()
