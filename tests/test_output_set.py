"""The report set: renderer warnings become notes, the five files are replaced as one set,
and the output folder is checked before anything runs."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

import fgs_verify
from fgs_verify.report import pdf as pdf_module
from fgs_verify.report import writer
from fgs_verify.report.notes import capture_renderer_warnings

HARFBUZZ = ("HarfBuzz-Subset will be required by future versions of WeasyPrint. Please "
            "install this library with your package manager.")


def _warn_from(filename: str, message: str, category=DeprecationWarning) -> None:
    """Raise a warning whose origin is ``filename`` (as a library module would)."""
    code = compile(f"import warnings\nwarnings.warn({message!r}, {category.__name__})\n",
                   filename, "exec")
    exec(code, {"DeprecationWarning": DeprecationWarning, "UserWarning": UserWarning})


def test_third_party_warning_becomes_a_note_once():
    notes: list[str] = []
    fake = "/opt/site-packages/weasyprint/text/ffi.py"
    with capture_renderer_warnings(notes):
        _warn_from(fake, HARFBUZZ)
        _warn_from(fake, HARFBUZZ)
    assert notes == [f"DeprecationWarning from text: {HARFBUZZ}"]


def test_own_warnings_still_raise_under_the_test_filter():
    own = str(Path(fgs_verify.__file__).parent / "report" / "_fake_module.py")
    with pytest.raises(UserWarning, match="our own"):
        with capture_renderer_warnings([]):
            _warn_from(own, "our own warning", UserWarning)


@pytest.fixture
def drawing_warns(monkeypatch):
    """The figures' library warns while drawing (as matplotlib may about a font)."""
    from fgs_verify.report import figures

    real = figures.draw

    def warning_draw(req):
        _warn_from("/usr/lib/python3/site-packages/matplotlib/font_manager.py", HARFBUZZ)
        return real(req)

    monkeypatch.setattr(figures, "draw", warning_draw)


def _results(tmp_path: Path) -> dict:
    from fgs_verify.api import load_project, run_verification
    from verify_builders import FakeSimulator, empty_project, requirement, sim_case, write

    root = empty_project(tmp_path / "proj")
    write(root / "requirements" / "GB-FGS-010.yaml", requirement("GB-FGS-010"))
    write(root / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]", runs=2))
    return run_verification(load_project(root), executor=FakeSimulator().executor())


def test_pdf_is_written_and_the_note_reported(drawing_warns, tmp_path):
    res = _results(tmp_path)
    paths, rendered = writer.publish_reports(res, tmp_path / "out")
    notes = rendered.notes
    names = sorted(p.name for p in paths)
    assert names == sorted(writer.OUTPUTS.values())
    pdf = (tmp_path / "out" / "report.pdf").read_bytes()
    assert pdf.startswith(b"%PDF-")
    assert any("HarfBuzz-Subset" in n for n in notes)
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert any("HarfBuzz-Subset" in n for n in doc["provenance"]["render_notes"])


def test_a_folder_in_place_of_a_report_moves_nothing(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.json").write_text("old")
    (out / "report.html").mkdir()
    with pytest.raises(writer.OutputError, match=r"report\.html exists and is not a file"):
        writer.write_atomically({"results.json": b"new", "report.html": b"x"}, out)
    assert (out / "results.json").read_text() == "old"
    assert sorted(p.name for p in out.iterdir()) == ["report.html", "results.json"]


def test_a_crash_between_renames_is_completed_by_the_next_write(tmp_path, monkeypatch):
    out = tmp_path / "out"
    writer.write_atomically({"a.txt": b"old a", "b.txt": b"old b"}, out)
    real_replace = os.replace
    calls = {"n": 0}

    def crash_after_first(src, dst):
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt("killed between renames")
        real_replace(src, dst)

    monkeypatch.setattr(writer.os, "replace", crash_after_first)
    with pytest.raises(KeyboardInterrupt):
        writer.write_atomically({"a.txt": b"new a", "b.txt": b"new b"}, out)
    monkeypatch.setattr(writer.os, "replace", real_replace)
    # the crash left a mixed set and a committed staging folder ...
    assert (out / "a.txt").read_bytes() == b"new a" and (out / "b.txt").read_bytes() == b"old b"
    assert len(list(out.glob(writer.STAGE_PREFIX + "*"))) == 1
    # ... which the next look at the folder completes
    lines = writer.recover(out)
    assert lines and "completed" in lines[0]
    assert (out / "b.txt").read_bytes() == b"new b"
    assert not list(out.glob(writer.STAGE_PREFIX + "*"))


def test_an_uncommitted_stage_is_removed_and_the_old_set_kept(tmp_path):
    out = tmp_path / "out"
    writer.write_atomically({"a.txt": b"old"}, out)
    stage = out / (writer.STAGE_PREFIX + "dead")
    stage.mkdir()
    (stage / "a.txt").write_bytes(b"half")
    writer.write_atomically({"c.txt": b"c"}, out)
    assert not stage.exists()
    assert (out / "a.txt").read_bytes() == b"old"


def _run(project: Path, *argv: str) -> int:
    from fgs_verify.cli import main

    return main(["--project", str(project), "run", *argv])


@pytest.fixture
def optics_project(tmp_path) -> Path:
    from verify_builders import copy_shipped_project

    return copy_shipped_project(tmp_path / "proj")


def test_out_checks_happen_before_any_case_runs(optics_project, tmp_path, capsys, monkeypatch):
    import fgs_verify.verify.runner as run_module

    def no_run(*a, **k):
        raise AssertionError("cases ran although the output folder is unusable")

    monkeypatch.setattr(run_module, "run_cases", no_run)
    out = tmp_path / "out"
    (out / "report.html").mkdir(parents=True)
    assert _run(optics_project, "--out", str(out)) == 2
    assert "report.html: error: exists and is not a file" in capsys.readouterr().err
    assert _run(optics_project, "--out", "") == 2
    assert "output folder is empty" in capsys.readouterr().err

    def read_only(*a, **k):
        raise PermissionError(13, "Read-only file system")

    monkeypatch.setattr("tempfile.mkstemp", read_only)
    assert _run(optics_project, "--out", str(tmp_path / "ro")) == 2
    assert "is not writable: Read-only file system" in capsys.readouterr().err


def test_without_typst_the_other_reports_are_written_and_the_run_says_why(
        optics_project, tmp_path, monkeypatch, capsys):
    import sys

    monkeypatch.setitem(sys.modules, "typst", None)   # "import typst" raises ImportError
    out = tmp_path / "out"
    rc = _run(optics_project, "--only", "GB-OTA-020", "--out", str(out))
    assert rc == 3
    err = capsys.readouterr().err
    assert "report.pdf not written: report.html and report.pdf need the 'typst' package" in err
    assert "pip install typst" in err and "Traceback" not in err
    assert sorted(p.name for p in out.iterdir()) == sorted(
        n for n in writer.OUTPUTS.values() if n not in ("report.pdf", "report.html"))


def test_a_rerun_with_identical_results_reuses_the_report(tmp_path, monkeypatch):
    """Same results at a later time: same HTML/PDF (first time shown), PDF not re-rendered;
    results.json keeps the new time; a changed value renders again."""
    res = _results(tmp_path)
    cache = tmp_path / "figcache"
    first = writer.render_reports(res, ["html", "pdf", "json"], figure_cache_dir=cache)
    calls = []
    real = pdf_module.render_pdf
    monkeypatch.setattr(pdf_module, "render_pdf",
                        lambda view, svgs: calls.append(1) or real(view, svgs))
    later = {**res, "generated_at": "2099-01-01T00:00:00Z"}
    again = writer.render_reports(later, ["html", "pdf", "json"], figure_cache_dir=cache)
    assert calls == []
    assert again.files["report.pdf"] == first.files["report.pdf"]
    assert again.files["report.html"] == first.files["report.html"]
    assert b"2099-01-01T00:00:00Z" in again.files["results.json"]
    changed = json.loads(json.dumps(later))
    changed["cases"][0]["value"] = 12345.0
    third = writer.render_reports(changed, ["html", "pdf"], figure_cache_dir=cache)
    assert calls == [1] and third.files["report.pdf"] != first.files["report.pdf"]
    assert b"2099-01-01T00:00:00Z" in third.files["report.html"]


def test_a_reused_pdf_alone_draws_no_figure(tmp_path, monkeypatch):
    """--format pdf with the PDF in the cache: nothing is drawn or rendered again."""
    from fgs_verify.report import figures

    res = _results(tmp_path)
    cache = tmp_path / "figcache"
    first = writer.render_reports(res, ["pdf"], figure_cache_dir=cache)
    monkeypatch.setattr(figures, "draw", lambda req: pytest.fail("a figure was drawn"))
    monkeypatch.setattr(pdf_module, "render_pdf",
                        lambda view, svgs: pytest.fail("the PDF was rendered"))
    again = writer.render_reports(res, ["pdf"], figure_cache_dir=cache)
    assert again.files["report.pdf"] == first.files["report.pdf"]
