"""The result cache, each rule checked by counting the simulations that really ran.

The counter wraps ``fgs_verify.sim.api.run_plan`` (the serial executor runs in this
process), independently of the runner's own bookkeeping (``CampaignLog``), and both must
agree. Results read back from the cache must equal a run without cache.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from fgs_verify.campaign.cache import ResultCache
from fgs_verify.campaign.record import decode
from fgs_verify.cli import main
from fgs_verify.api import load_project, run_verification
from fgs_verify.verify.runner import CampaignLog

from campaign_builders import edit, small_project, strip_volatile


class RunCounter:
    """Seeds passed to the real ``run_plan``, in call order."""

    def __init__(self, monkeypatch):
        import fgs_verify.sim.api as api

        self.seeds: list[int] = []
        real = api.run_plan

        def counting(plan, seed, **kw):
            self.seeds.append(int(seed))
            return real(plan, seed, **kw)

        monkeypatch.setattr(api, "run_plan", counting)

    def take(self) -> list[int]:
        out, self.seeds = self.seeds, []
        return out


def verify(root: Path, cache: ResultCache | None) -> tuple[dict, CampaignLog]:
    log = CampaignLog()
    doc = run_verification(load_project(root), cache=cache, log=log)
    return json.loads(json.dumps(doc)), log


@pytest.fixture
def counter(monkeypatch) -> RunCounter:
    return RunCounter(monkeypatch)


def case(doc, cid):
    return next(c for c in doc["cases"] if c["id"] == cid)


def test_rerun_with_nothing_changed_reuses_every_run(tmp_path, counter):
    root = small_project(tmp_path / "p")
    cache = ResultCache(tmp_path / "cache")
    first, log1 = verify(root, cache)
    assert sorted(counter.take()) == [1, 2, 3, 4]        # one scenario shared by two cases
    assert (log1.simulated, log1.reused) == (4, 0)
    again, log2 = verify(root, cache)
    assert counter.take() == [] and (log2.simulated, log2.reused) == (0, 4)
    fresh, _ = verify(root, None)                        # no cache at all
    counter.take()
    assert strip_volatile(again) == strip_volatile(first) == strip_volatile(fresh)
    assert again["scenarios"][0]["evidence"]["signals"]  # the evidence came back too


def test_raising_runs_from_20_to_45_simulates_only_the_25_new_seeds(tmp_path, counter):
    root = small_project(tmp_path / "p", runs=20)
    cache = ResultCache(tmp_path / "cache")
    verify(root, cache)
    assert sorted(counter.take()) == list(range(1, 21))
    for name in ("VC-FGS-010-01", "VC-FGS-020-01"):
        edit(root / "verification" / f"{name}.yaml", "runs: 20", "runs: 45")
    grown, log = verify(root, cache)
    assert sorted(counter.take()) == list(range(21, 46))
    assert (log.simulated, log.reused) == (25, 20)
    fresh, _ = verify(root, None)
    assert strip_volatile(grown) == strip_volatile(fresh)
    assert case(grown, "VC-FGS-010-01")["seeds"] == list(range(1, 46))


def test_threshold_edit_reevaluates_without_simulating(tmp_path, counter):
    root = small_project(tmp_path / "p")
    cache = ResultCache(tmp_path / "cache")
    before, _ = verify(root, cache)
    counter.take()
    assert case(before, "VC-FGS-010-01")["verdict"] == "pass"
    edit(root / "requirements" / "GB-FGS-010.yaml", "threshold: 0.3 arcsec",
         "threshold: 0.001 arcsec")
    after, log = verify(root, cache)
    assert counter.take() == [] and log.reused == 4
    c = case(after, "VC-FGS-010-01")
    assert c["verdict"] == "fail" and c["value"] == case(before, "VC-FGS-010-01")["value"]
    assert c["threshold"] == pytest.approx(1.0)          # 0.001 arcsec in mas


def test_editing_one_model_resimulates_only_the_cases_that_use_it(tmp_path, counter):
    root = small_project(tmp_path / "p", second_model=True)
    cache = ResultCache(tmp_path / "cache")
    before, log = verify(root, cache)
    assert len(counter.take()) == 8 and log.simulated == 8        # two models, 4 seeds each
    edit(root / "models" / "other.yaml", "arw_deg_per_sqrt_h: ", "arw_deg_per_sqrt_h: 4.0e-3 #")
    after, log = verify(root, cache)
    assert sorted(counter.take()) == [1, 2, 3, 4] and (log.simulated, log.reused) == (4, 4)
    assert case(after, "VC-FGS-010-01") == case(before, "VC-FGS-010-01")
    assert case(after, "VC-FGS-010-02")["value"] != case(before, "VC-FGS-010-02")["value"]


def test_comments_and_key_order_invalidate_nothing(tmp_path, counter):
    root = small_project(tmp_path / "p")
    cache = ResultCache(tmp_path / "cache")
    before, _ = verify(root, cache)
    counter.take()
    model = root / "models" / "superbit.yaml"
    lines = model.read_text(encoding="utf-8").splitlines()
    i, j = (next(k for k, ln in enumerate(lines) if ln.startswith(key))
            for key in ("schema_version:", "name:"))
    lines[i], lines[j] = lines[j], lines[i]                       # reordered keys
    model.write_text("# a new comment\n" + "\n".join(lines) + "\n", encoding="utf-8")
    edit(root / "verification" / "VC-FGS-010-01.yaml", "metric:", "# why\nmetric:")
    edit(root / "requirements" / "GB-FGS-010.yaml", "method:", "method:  ")
    after, log = verify(root, cache)
    assert counter.take() == [] and log.reused == 4
    def results(doc):   # the case records without the file digests (bytes did change)
        return [{k: v for k, v in c.items() if k not in ("sha256", "model_sha256")}
                for c in doc["cases"]]

    assert results(after) == results(before)


def test_a_new_first_seed_gets_its_evidence_resimulated(tmp_path, counter):
    root = small_project(tmp_path / "p")
    cache = ResultCache(tmp_path / "cache")
    verify(root, cache)
    counter.take()
    for name in ("VC-FGS-010-01", "VC-FGS-020-01"):
        edit(root / "verification" / f"{name}.yaml", "seed: 1}", "seed: 2}")
    shifted, log = verify(root, cache)
    # seed 5 is new; seed 2 was cached without the evidence series a first seed carries
    assert sorted(counter.take()) == [2, 5] and log.reused == 2
    fresh, _ = verify(root, None)
    assert strip_volatile(shifted) == strip_volatile(fresh)


@pytest.mark.parametrize("damage", ["truncate", "flip"])
def test_a_corrupt_entry_is_detected_recomputed_and_reported(tmp_path, counter, capsys, damage):
    root = small_project(tmp_path / "p")
    cache = ResultCache(tmp_path / "cache")
    clean, _ = verify(root, cache)
    counter.take()
    victim = sorted((tmp_path / "cache" / "runs").glob("*/*.json"))[0]
    data = bytearray(victim.read_bytes())
    if damage == "truncate":
        victim.write_bytes(bytes(data[: len(data) // 2]))
    else:                                   # same length, one digit changed in the body
        k = data.index(b'"metrics":') + 30
        data[k] = ord("7") if data[k] != ord("7") else ord("3")
        victim.write_bytes(bytes(data))
    capsys.readouterr()
    healed, log = verify(root, cache)
    assert len(counter.take()) == 1 and log.simulated == 1 and len(log.corrupt) == 1
    err = capsys.readouterr().err
    assert str(victim) in err and "recomputed" in err
    notes = healed["provenance"].pop("cache_notes")
    assert len(notes) == 1 and victim.name in notes[0]
    assert strip_volatile(healed) == strip_volatile(clean)
    decode(victim.read_bytes(), "sha256:" + victim.stem)          # rewritten, valid


def _cli_run(root: Path, out: Path, *args: str) -> int:
    return main(["--project", str(root), "run", "--out", str(out), "--format", "json",
                 "--no-progress", *args])


def test_no_cache_option_and_cache_info_clear(tmp_path, counter, capsys, monkeypatch):
    root = small_project(tmp_path / "p")
    assert _cli_run(root, tmp_path / "a", "--no-cache") == 0
    assert len(counter.take()) == 4 and not (root / ".fgs-verify").exists()
    assert _cli_run(root, tmp_path / "b") == 0                     # default location
    assert len(counter.take()) == 4
    capsys.readouterr()
    assert main(["--project", str(root), "cache", "info", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["entries"] == 4 and info["size_bytes"] > 0
    assert Path(info["location"]) == root / ".fgs-verify" / "cache"
    assert (root / ".fgs-verify" / "cache" / "CACHEDIR.TAG").is_file()
    monkeypatch.setenv("FGS_VERIFY_CACHE_DIR", str(tmp_path / "elsewhere"))
    assert _cli_run(root, tmp_path / "c") == 0
    assert len(counter.take()) == 4                                # a new, empty cache
    assert main(["--project", str(root), "cache", "clear"]) == 0
    assert "removed 4 entries" in capsys.readouterr().out
    monkeypatch.delenv("FGS_VERIFY_CACHE_DIR")
    assert main(["--project", str(root), "cache", "info"]) == 0
    assert "entries   4 runs" in capsys.readouterr().out         # the default one is intact


def test_concurrent_runs_sharing_a_cache_do_not_corrupt_it(tmp_path):
    root = small_project(tmp_path / "p", runs=12)
    cache_dir = tmp_path / "shared-cache"
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    procs = [subprocess.Popen([sys.executable, "-m", "fgs_verify", "--project", str(root),
                               "run", "--out", str(tmp_path / name), "--format", "json",
                               "--no-progress", "--cache-dir", str(cache_dir)],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
             for name in ("one", "two")]
    for p in procs:
        _, err = p.communicate(timeout=300)
        assert p.returncode == 0, err.decode()
    docs = [strip_volatile(json.loads((tmp_path / n / "results.json").read_text()))
            for n in ("one", "two")]
    assert docs[0] == docs[1]
    entries = sorted((cache_dir / "runs").glob("*/*.json"))
    assert len(entries) == 12
    for e in entries:
        decode(e.read_bytes(), "sha256:" + e.stem)                 # each one whole and valid
    assert not list(cache_dir.rglob(".tmp-*"))                     # no temporary left over
