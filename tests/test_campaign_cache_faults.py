"""A result cache that cannot be used costs speed only (issue 25 fault 4): the run completes
with the verdicts' exit code and says once ``cache not writable: running without it
(REASON)``; an entry that is a folder is a corrupt entry, recomputed."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

import pytest

from fgs_verify.campaign import cache as cache_mod
from fgs_verify.campaign.cache import ResultCache
from fgs_verify.campaign.record import decode
from fgs_verify.cli import main

from campaign_builders import small_project

NOTE = "cache not writable: running without it"


@pytest.fixture(scope="module")
def project(tmp_path_factory) -> Path:
    return small_project(tmp_path_factory.mktemp("cachefaults") / "p")


def _run(project: Path, out: Path, cache_dir: Path, capsys) -> tuple[int, str]:
    capsys.readouterr()
    rc = main(["--project", str(project), "run", "--out", str(out), "--format", "json",
               "--no-progress", "--cache-dir", str(cache_dir)])
    return rc, capsys.readouterr().err


def _entries(cache_dir: Path) -> list[Path]:
    return sorted((cache_dir / "runs").glob("*/*.json"))


def test_a_cache_path_that_is_a_file_runs_without_it_said_once(project, tmp_path, capsys):
    cache_dir = tmp_path / "cache"
    cache_dir.write_text("not a folder\n")
    rc, err = _run(project, tmp_path / "out", cache_dir, capsys)
    assert rc == 0 and (tmp_path / "out" / "results.json").is_file()
    assert err.count(NOTE) == 1
    assert f"{NOTE} (the cache path {cache_dir} is a file, not a folder)" in err
    assert "unreadable" not in err                      # not one line per entry
    assert cache_dir.read_text() == "not a folder\n"


def test_a_read_only_cache_folder_runs_without_it_said_once(project, tmp_path, capsys,
                                                            monkeypatch):
    cache_dir = tmp_path / "cache"
    cache_dir.mkdir()
    real = tempfile.mkstemp

    def read_only(*args, dir=None, **kw):       # EACCES as a non-root user gets (root does not)
        if dir is not None and Path(dir).is_relative_to(cache_dir):
            raise PermissionError(13, "Permission denied", str(Path(dir) / ".tmp-x"))
        return real(*args, dir=dir, **kw)

    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    rc, err = _run(project, tmp_path / "out", cache_dir, capsys)
    assert rc == 0 and (tmp_path / "out" / "results.json").is_file()
    assert err.count(NOTE) == 1 and f"{NOTE} (Permission denied: {cache_dir})" in err
    assert not _entries(cache_dir)


def test_an_entry_that_is_a_folder_is_recomputed_and_rewritten(project, tmp_path, capsys):
    cache_dir = tmp_path / "cache"
    assert _run(project, tmp_path / "a", cache_dir, capsys)[0] == 0
    victim = _entries(cache_dir)[0]
    victim.unlink()
    victim.mkdir()
    (victim / "inside").write_text("x")
    rc, err = _run(project, tmp_path / "b", cache_dir, capsys)
    assert rc == 0 and f"cache entry {victim}: a folder, not a run record" in err
    assert NOTE not in err
    decode(victim.read_bytes(), "sha256:" + victim.stem)        # a valid record again


def test_an_entry_folder_that_cannot_be_removed_costs_the_cache_only(project, tmp_path, capsys,
                                                                     monkeypatch):
    cache_dir = tmp_path / "cache"
    assert _run(project, tmp_path / "a", cache_dir, capsys)[0] == 0
    victim = _entries(cache_dir)[0]
    victim.unlink()
    victim.mkdir()
    monkeypatch.setattr(shutil, "rmtree", lambda *a, **k: None)
    rc, err = _run(project, tmp_path / "b", cache_dir, capsys)
    assert rc == 0 and err.count(NOTE) == 1 and str(victim) in err.split(NOTE)[1]


@pytest.mark.parametrize("times", [1, 1000])
def test_runs_removed_by_a_concurrent_clear_mid_run(project, tmp_path, capsys, monkeypatch,
                                                    times):
    cache_dir = tmp_path / "cache"
    real = ResultCache._write
    left = [times]

    def racing(path, data):
        if "runs" in path.parts and left[0] > 0:    # `cache clear` between mkdir and write
            left[0] -= 1
            ResultCache(cache_dir).clear()
        return real(path, data)

    monkeypatch.setattr(cache_mod.ResultCache, "_write", staticmethod(racing))
    rc, err = _run(project, tmp_path / "out", cache_dir, capsys)
    assert rc == 0 and (tmp_path / "out" / "results.json").is_file()
    if times == 1:                                      # made again: every run stored
        assert NOTE not in err and len(_entries(cache_dir)) == 4
    else:
        assert err.count(NOTE) == 1 and "No such file or directory" in err


def test_the_note_goes_to_the_warn_callback_once(tmp_path):
    lines: list[str] = []
    path = tmp_path / "cache"
    path.write_text("")
    cache = ResultCache(path, warn=lines.append)
    for i in range(3):
        assert cache.get(f"{i:064x}") is None
    assert lines == [f"{NOTE} (the cache path {path} is a file, not a folder)"]
    assert cache.unusable and cache.corrupt == []
