"""The report's second process (it draws half of the figures): same outputs as rendering in
one process, byte for byte (the PDF included), its warnings raised here, and a worker that
dies only costs speed."""

from __future__ import annotations

import os
import warnings

import pytest

from fgs_verify.report import figures, writer
from fgs_verify.report.render_worker import ENV, RenderWorker, render_worker_for
from fgs_verify.report.view import build_view


@pytest.fixture(scope="module")
def shipped_results(tmp_path_factory) -> dict:
    """The shipped project's results with a fake simulator (real optics cases): 16 figures."""
    from verify_builders import FakeSimulator, copy_shipped_project

    from fgs_verify.api import load_project, run_verification

    root = copy_shipped_project(tmp_path_factory.mktemp("worker") / "proj")
    return run_verification(load_project(root), executor=FakeSimulator().executor())


@pytest.fixture
def worker(monkeypatch):
    monkeypatch.setenv(ENV, "1")
    if (os.cpu_count() or 1) < 2:
        pytest.skip("one CPU: no render worker")
    w = RenderWorker.start()
    assert w is not None
    yield w
    w.close()


def test_reports_made_with_the_worker_equal_those_made_in_one_process(shipped_results, worker):
    alone = writer.render_reports(shipped_results)
    shared = writer.render_reports(shipped_results, worker=worker)
    assert alone.notes == shared.notes and alone.missing == shared.missing
    for name, data in alone.files.items():
        assert shared.files[name] == data, name


def test_figures_are_shared_and_drawn_identically(shipped_results, worker):
    requests = build_view(shipped_results, None).figures
    assert len(requests) >= figures.SHARE_MIN_FIGURES
    here, there = figures.share(requests)
    assert here and there and sorted(r.key for r in here + there) == sorted(
        r.key for r in requests)
    assert figures.render_figures(requests, worker=worker) == figures.render_figures(requests)


def test_warnings_in_the_worker_are_raised_here(worker):
    with pytest.warns(UserWarning, match="raised in the worker"):
        assert worker.call(warnings.warn, "raised in the worker", UserWarning) is None


def test_a_worker_that_dies_costs_speed_only(shipped_results, worker):
    assert worker.call(os._exit, 1) is None          # the process is gone
    assert worker.call(os.getpid) is None            # and stays gone: callers do the work
    requests = build_view(shipped_results, None).figures[:5]
    assert figures.render_figures(requests, ["print"], worker=worker) == \
        figures.render_figures(requests, ["print"])
    out = writer.render_reports(shipped_results, ["html", "pdf"], worker=worker)
    assert out.files["report.pdf"].startswith(b"%PDF-") and not out.missing


def test_an_unused_worker_is_stopped_without_waiting_for_its_imports(monkeypatch):
    monkeypatch.setenv(ENV, "1")
    if (os.cpu_count() or 1) < 2:
        pytest.skip("one CPU: no render worker")
    w = RenderWorker.start()
    procs = list(w._pool._processes.values())
    w.close()
    assert procs and all(not p.is_alive() for p in procs)
    assert w.call(os.getpid) is None   # closed: callers do the work themselves


def test_no_worker_on_request_or_without_html_and_pdf(monkeypatch):
    monkeypatch.setenv(ENV, "0")
    assert RenderWorker.start() is None
    monkeypatch.setenv(ENV, "1")
    with render_worker_for(["json", "junit", "csv"]) as slot:
        assert slot.worker is None
    with render_worker_for(["html"], now=False) as slot:
        assert slot.worker is None     # on demand only: nothing simulated, nothing started
        slot.start()
        started = slot.worker
        slot.start()
        assert started is not None and slot.worker is started   # once


def test_a_drawing_error_here_is_raised_and_the_worker_stays_usable(shipped_results, worker,
                                                                   monkeypatch):
    real, drawn = figures.draw, []

    def draw_two(req):
        if len(drawn) == 2:
            raise RuntimeError("drawing failed")
        drawn.append(req.key)
        return real(req)

    monkeypatch.setattr(figures, "draw", draw_two)
    with pytest.raises(RuntimeError, match="drawing failed"):
        writer.render_reports(shipped_results, ["html", "pdf"], worker=worker)
    assert worker.call(os.getpid) not in (None, os.getpid())   # free again, not waiting
