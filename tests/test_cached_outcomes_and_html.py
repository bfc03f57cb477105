"""What an unchanged rerun reads instead of computing (issue 24): the outcomes of the runs
without a simulation (``verify/static_cache.py``) and report.html (``report/reuse.py``).
Each served result must equal the computed one, and any change of what it was made from
must compute it again."""

from __future__ import annotations

from pathlib import Path

from fgs_verify.api import load_project, run_verification
from fgs_verify.campaign.cache import ResultCache
from fgs_verify.report.writer import render_all
from fgs_verify.verify import runner

from campaign_builders import small_project
from results_docs import case_record, minimal_results


def _optics(root: Path, cache: ResultCache, monkeypatch) -> tuple[dict, int]:
    """(the optics case's record, how many optics evaluations the run made)."""
    calls = []
    real = runner._evaluate
    monkeypatch.setattr(runner, "_evaluate", lambda m, inp: calls.append(m.name) or real(m, inp))
    res = run_verification(load_project(root), only=["GB-OTA-020"], cache=cache)
    monkeypatch.setattr(runner, "_evaluate", real)
    return next(c for c in res["cases"] if c["id"] == "VC-OTA-020-01"), len(calls)


def test_an_optics_outcome_is_served_until_its_model_changes(tmp_path, monkeypatch):
    root = small_project(tmp_path / "p", runs=2)
    cache = ResultCache(tmp_path / "cache")
    first, n = _optics(root, cache, monkeypatch)
    assert n == 1 and first["verdict"] in ("pass", "fail") and first["value"] > 0
    again, n = _optics(root, ResultCache(tmp_path / "cache"), monkeypatch)
    assert n == 0 and again == first                       # served, the same record
    model = root / "models" / "superbit.yaml"
    model.write_text(model.read_text(encoding="utf-8").replace(
        "pixel_pitch_um: 3.76", "pixel_pitch_um: 4.5"), encoding="utf-8")
    changed, n = _optics(root, ResultCache(tmp_path / "cache"), monkeypatch)
    assert n == 1 and changed["value"] > first["value"]    # larger pixels, larger field
    ratio = changed["value"] / first["value"]
    assert abs(ratio - (4.5 / 3.76) ** 2) < 1e-9           # field area ~ pitch^2


def test_a_damaged_optics_entry_is_evaluated_again(tmp_path, monkeypatch):
    root = small_project(tmp_path / "p", runs=2)
    first, _ = _optics(root, ResultCache(tmp_path / "cache"), monkeypatch)
    entries = list((tmp_path / "cache" / "static").rglob("*.json"))
    assert len(entries) == 1
    entries[0].write_text('{"key": "sha256:0", "outcome": [1.0, "ok", ""]}', encoding="utf-8")
    again, n = _optics(root, ResultCache(tmp_path / "cache"), monkeypatch)
    assert n == 1 and again == first
    without, n = _optics(root, None, monkeypatch)          # --no-cache: always evaluated
    assert n == 1 and without == first


def _doc() -> dict:
    return minimal_results([case_record(id="VC-1", value=1.0, verdict="pass",
                                        scenario={"model": "m"})])


def test_report_html_is_reused_only_while_its_inputs_and_bytes_are_unchanged(tmp_path,
                                                                             monkeypatch):
    import fgs_verify.report.html as html_mod

    doc, cache = _doc(), tmp_path / "figs"
    first = render_all(doc, ["html"], figure_cache_dir=cache)["report.html"]
    calls = []
    real = html_mod.render_html
    monkeypatch.setattr(html_mod, "render_html", lambda *a, **k: calls.append(1) or real(*a, **k))
    assert render_all(doc, ["html"], figure_cache_dir=cache)["report.html"] == first
    assert calls == []                                      # served from the cache
    (page,) = cache.glob("report-*.html")
    page.write_bytes(first + b"<p>not ours</p>")           # damaged: its digest no longer fits
    assert render_all(doc, ["html"], figure_cache_dir=cache)["report.html"] == first
    assert calls == [1]
    changed = _doc()
    changed["cases"][0]["value"] = 2.0                      # another result: another page
    out = render_all(changed, ["html"], figure_cache_dir=cache)["report.html"]
    assert calls == [1, 1] and out != first
