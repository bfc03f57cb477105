"""Local executors and progress: task order, callbacks, a dying worker's tasks resubmitted,
the missing-Dask message, bar and line progress."""

from __future__ import annotations

import io
import os
import time
from pathlib import Path

import pytest

from fgs_verify.campaign.executors import open_executor
from fgs_verify.campaign.progress import Progress
from fgs_verify.cli import main


def square_slowly(x: int) -> int:
    import time

    time.sleep(0.01 * (x % 3))          # finish out of order
    return x * x


def die_once(arg: tuple[str, int]) -> tuple[int, int]:
    """Kill this worker process the first time task 3 runs (a marker file remembers)."""
    marker, x = arg
    if x == 3 and not os.path.exists(marker):
        Path(marker).write_text("died")
        os._exit(1)
    return x, os.getpid()


@pytest.mark.parametrize("kind", ["serial", "processes"])
def test_map_keeps_task_order_and_reports_each_task_once(kind):
    done = []
    with open_executor(kind, jobs=None if kind == "serial" else 2) as ex:
        out = ex.map(square_slowly, list(range(12)), on_done=lambda i, r: done.append((i, r)))
    assert out == [x * x for x in range(12)]
    assert sorted(done) == [(i, i * i) for i in range(12)]


def test_a_dead_worker_process_has_its_tasks_run_again(tmp_path):
    marker = str(tmp_path / "marker")
    with open_executor("processes", jobs=2) as ex:
        out = ex.map(die_once, [(marker, x) for x in range(8)])
    assert [x for x, _ in out] == list(range(8))
    assert Path(marker).read_text() == "died"          # a worker really died on the way


def test_missing_dask_is_a_one_line_install_hint(monkeypatch, capsys, tmp_path):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "distributed" else real(name, *a))
    from campaign_builders import small_project

    root = small_project(tmp_path / "p")
    assert main(["--project", str(root), "run", "--out", str(tmp_path / "o"),
                 "--executor", "dask"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == ('fgs-verify: error: --executor dask needs Dask: '
                       'pip install "fgs-verify[dask]"')
    assert not (tmp_path / "o" / "results.json").exists()


def test_progress_lines_for_ci_and_a_bar_for_terminals():
    buf = io.StringIO()
    p = Progress("lines", file=buf)
    p.stage("8 runs in 1 scenario")
    p.start(8)
    for _ in range(8):
        p.advance()
    p.finish()
    lines = buf.getvalue().splitlines()
    assert lines[0] == "fgs-verify: 8 runs in 1 scenario"
    assert [ln.split()[2] for ln in lines[1:]] == ["2/8", "4/8", "6/8"]   # quarters, once
    bar = io.StringIO()
    p = Progress("bar", file=bar)
    p.start(5)
    p.advance(2)
    time.sleep(0.15)                    # past tqdm's redraw interval
    p.advance(3)
    p.finish()
    assert "5/5" in bar.getvalue() and "run/s" in bar.getvalue()   # done, total, rate
    quiet = io.StringIO()
    p = Progress(None, file=quiet)
    p.stage("nothing")
    p.start(3)
    p.advance(3)
    p.finish()
    assert quiet.getvalue() == ""
