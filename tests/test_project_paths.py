"""``--project DIR`` is self-contained (every default path is inside DIR) and what fgs-verify
writes follows the umask (mkstemp's 0600 would hide reports from a CI uploader)."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest

from fgs_verify.cli import main
from fgs_verify.file_modes import current_umask, new_file_mode


@pytest.fixture
def umask():
    """Set the process umask for one test (restored after)."""
    saved = os.umask(0o022)
    os.umask(saved)

    def set_mask(mask: int) -> int:
        os.umask(mask)
        return mask

    yield set_mask
    os.umask(saved)


def _modes(root: Path) -> dict[str, int]:
    return {str(p.relative_to(root)): stat.S_IMODE(p.stat().st_mode)
            for p in root.rglob("*") if p.is_file()}


def test_current_umask_reads_what_os_umask_set(umask):
    for mask in (0o022, 0o027, 0o002):
        umask(mask)
        assert current_umask() == mask
        assert new_file_mode() == 0o666 & ~mask


@pytest.mark.parametrize("mask", [0o022, 0o027])
def test_init_writes_files_with_the_mode_open_gives(tmp_path, umask, mask):
    umask(mask)
    (tmp_path / "ref").write_text("x")          # what open() gives under this umask
    expected = stat.S_IMODE((tmp_path / "ref").stat().st_mode)
    assert expected == 0o666 & ~mask
    assert main(["init", str(tmp_path / "p")]) == 0
    modes = _modes(tmp_path / "p")
    assert len(modes) > 30
    assert {k: v for k, v in modes.items() if v != expected} == {}


def test_project_defaults_stay_inside_the_project(tmp_path, monkeypatch, umask, capsys):
    """run, status, the cache and init without DIR, from a folder that is not the project."""
    umask(0o022)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("FGS_VERIFY_CACHE_DIR", raising=False)
    (tmp_path / "myproj").mkdir()
    assert main(["--project", "myproj", "init"]) == 0     # DIR defaults to --project
    assert (tmp_path / "myproj" / "models" / "gigabit.yaml").is_file()
    rc = main(["--project", "myproj", "run", "--only", "GB-OTA-020", "--no-progress",
               "--format", "json", "csv", "junit"])
    assert rc == 0
    assert not (tmp_path / "reports").exists() and not (tmp_path / ".fgs-verify").exists()
    results = tmp_path / "myproj" / "reports" / "results.json"
    assert json.loads(results.read_text())["requirements"][0]["id"] == "GB-OTA-020"
    report_modes = _modes(tmp_path / "myproj" / "reports")
    assert set(report_modes) == {"results.json", "traceability.csv", "junit.xml"}
    assert set(report_modes.values()) == {0o644}
    # status finds <project>/reports/results.json, from outside and from inside the project
    # (exit 1: the requirements --only left out are "never run"; 2 would be "not found")
    capsys.readouterr()
    for cwd, argv in ((tmp_path, ["--project", "myproj", "status"]),
                      (tmp_path / "myproj", ["status"]),
                      (tmp_path / "myproj", ["status", "reports/results.json"])):
        monkeypatch.chdir(cwd)
        assert main(argv) == 1
        assert "requirements 1 current, 7 never run" in capsys.readouterr().out


def test_saved_simulation_and_cache_records_follow_the_umask(tmp_path, monkeypatch, umask):
    umask(0o027)
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "--model", "superbit", "--sensors", "ideal", "--duration", "3",
                 "--settle", "1", "--save", "run.npz", "--json"]) == 0
    assert stat.S_IMODE((tmp_path / "run.npz").stat().st_mode) == 0o640
    from fgs_verify.campaign.cache import ResultCache
    from fgs_verify.campaign.record import RunRecord

    cache = ResultCache(tmp_path / "cache")
    cache.put("ab" * 32, RunRecord(seed=1, metrics={"x": 1.0}))
    assert set(_modes(tmp_path / "cache").values()) == {0o640}
