"""Figures handed to the PDF renderer while it lays the document out: a reader waits for
each figure and never hangs when the writer stops; a PDF is never made without a figure."""

from __future__ import annotations

import subprocess
import sys
import threading
import time

import pytest

from fgs_verify.report import figures
from fgs_verify.report.figure_source import (FigureExchange, FigureFolder, FigureMemory,
                                             FigureUnavailable, figure_url, key_of)

PNG = b"\x89PNG\r\n\x1a\n" + b"\x00" * 40 + b"\x00\x00\x00\x00IEND\xaeB`\x82"


def _later(delay_s: float, fn, *args) -> threading.Thread:
    t = threading.Thread(target=lambda: (time.sleep(delay_s), fn(*args)))
    t.start()
    return t


def test_urls_name_the_figure_key():
    assert key_of(figure_url("ab12")) == "ab12"
    assert key_of("data:image/png;base64,AAAA") is None


def test_a_read_waits_for_the_figure_and_gets_all_of_it():
    with FigureExchange() as ex:
        reader = ex.reader()
        t = _later(0.15, ex.put, "k1", PNG)
        t0 = time.monotonic()
        assert reader.print_png("k1") == PNG
        assert time.monotonic() - t0 >= 0.1
        t.join()
        assert sorted(p.name for p in ex.path.iterdir()) == ["k1.png"]   # no part left


@pytest.mark.parametrize("stop", ["abort", "remove"])
def test_a_writer_that_stops_ends_the_wait_at_once(stop):
    ex = FigureExchange()
    reader = ex.reader()
    t = _later(0.1, ex.abort if stop == "abort" else ex.close)
    t0 = time.monotonic()
    with pytest.raises(FigureUnavailable, match="writer stopped"):
        reader.print_png("never")
    assert time.monotonic() - t0 < 5.0
    t.join()
    ex.close()


def test_an_error_in_the_writing_block_aborts_the_reader():
    caught = []

    def read(reader):
        try:
            reader.print_png("never")
        except FigureUnavailable as exc:
            caught.append(exc)

    with pytest.raises(RuntimeError, match="drawing failed"):
        with FigureExchange() as ex:
            t = threading.Thread(target=read, args=(ex.reader(),))
            t.start()
            time.sleep(0.05)
            raise RuntimeError("drawing failed")
    t.join(timeout=5.0)
    assert caught and not ex.path.exists()


def test_a_writer_process_that_is_gone_ends_the_wait(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    reader = FigureFolder(str(tmp_path), writer_pid=int(dead.stdout))
    with pytest.raises(FigureUnavailable, match="writer is gone"):
        reader.print_png("never")


def test_a_figure_that_never_comes_times_out(tmp_path):
    with pytest.raises(FigureUnavailable, match=r"did not arrive in 0\.05 s"):
        FigureFolder(str(tmp_path), wait_s=0.05).print_png("never")


def test_memory_names_a_figure_that_was_not_drawn():
    assert FigureMemory({"a": PNG}).print_png("a") == PNG
    with pytest.raises(FigureUnavailable, match="was not drawn"):
        FigureMemory({}).print_png("b" * 64)


def test_a_pdf_is_never_made_without_its_figure():
    from fgs_verify.report.pdf import pdf_backend_notes, render_pdf

    pdf_backend_notes()   # imports WeasyPrint, its import-time warnings kept as notes
    html = (f'<html><body><p>x</p><svg width="1in" height="1in" viewBox="0 0 10 10">'
            f'<image href="{figure_url("f" * 64)}" width="10" height="10"/></svg></body></html>')
    with pytest.raises(FigureUnavailable, match="was not drawn"):
        render_pdf(html, FigureMemory({}))


def test_print_rasters_are_all_handed_over_before_any_screen_raster(monkeypatch):
    book = figures.FigureBook()
    for i in range(4):
        book.add("curve", {"id": f"C{i}", "metric": "m", "unit": "-", "statistic": "value",
                           "value": 1.0, "threshold": 0.5, "operator": ">", "x": [1, 2, 3],
                           "y": [1, i, 2], "y_ref": None, "ref_label": "r", "x_label": "x",
                           "title": "t"})
    events = []
    real = figures.encode
    monkeypatch.setattr(figures, "encode",
                        lambda raster, m: events.append(m) or real(raster, m))
    handed = []
    out = figures.draw_batch(book.requests, ("screen", "print"),
                             on_print=lambda k, png: (handed.append(k), events.append("out")))
    assert handed == [r.key for r in book.requests]
    assert events == ["print", "out"] * 4 + ["screen"] * 4
    assert all(out[k].print_png and out[k].screen_png for k in handed)
    assert out == figures.draw_batch(book.requests, ("screen", "print"))
