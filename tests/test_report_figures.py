"""Report figures: each distinct figure drawn and embedded once, a case shared by two
requirements shown once and referenced, the PDF's figures vector (SVG) and the HTML's
rasters sized for the screen, a content-addressed figure cache, a small self-contained
HTML."""

from __future__ import annotations

import io
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fgs_verify.report import figures, plots, render_all
from fgs_verify.report.view import build_view
from fgs_verify.trace.spectra import spectra_by_id, with_spectra
from fgs_verify.api import load_project, run_verification

from verify_builders import (FakeResult, FakeSignal, FakeSimulator, copy_shipped_project,
                             empty_project, requirement, sim_case, write)

EMBEDDED = re.compile(r'<image id="([^"]+)" href="data:image/png;base64,')
USE = re.compile(r'<use href="#([^"]+)"')


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """VC-FGS-010-01 verifies both requirements (its figures are shown twice); the two cases
    run different scenarios (two time-series figures)."""
    root = empty_project(tmp_path_factory.mktemp("figs"))
    write(root / "requirements" / "GB-FGS-010.yaml", requirement("GB-FGS-010"))
    write(root / "requirements" / "GB-FGS-020.yaml",
          requirement("GB-FGS-020", threshold="40 mas"))
    write(root / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010, GB-FGS-020]", runs=3))
    write(root / "verification" / "VC-FGS-020-01.yaml",
          sim_case("VC-FGS-020-01", "[GB-FGS-020]", sensors="ideal", runs=2))
    sim = FakeSimulator(std_mas=lambda kw, s: 12.0 + s if kw["sensors"] == "ideal" else 45.0 + s)
    return run_verification(load_project(root), executor=sim.executor())


def _expected(res: dict) -> tuple[int, int]:
    """(distinct figures, places showing a figure), counted from the results document: a
    case shows its figures once, under the first requirement it verifies."""
    spectra = spectra_by_id(res)   # the PSD figure draws the case's shared spectrum
    cases = {c["id"]: with_spectra(c, spectra) for c in res["cases"]}
    scen = {s["id"]: s for s in res["scenarios"]}

    def drawing(kind, c):
        """A per-case figure's identity: what it draws (two cases with equal evidence share
        one drawing), not the case's id."""
        payload = getattr(plots, f"{kind}_payload")(c)
        return (kind, json.dumps(payload, sort_keys=True))

    def shown(c):
        runs = [r for r in c["runs"] if r["value"] is not None]
        out = [drawing("runs", c)] if len(runs) >= 2 else []
        if len({r["elevation_deg"] for r in runs if r["elevation_deg"] is not None}) >= 2:
            out.append(drawing("elevation", c))
        if (c.get("evidence") or {}).get("x"):
            out.append(drawing("curve", c))
        # a statistical case's CDF and PSD cross-check (payloads as the view builds them)
        out += [drawing(k, c) for k, f in (("cdf", plots.cdf_payload),
                                           ("psd", plots.psd_payload)) if f(c) is not None]
        sid = (c["scenario_ids"] or [None])[0]
        if sid and (scen[sid].get("evidence") or {}).get("signals"):
            out.append(("series", sid))
        return out

    margins = [("margins", "")] if any(c["margin_pct"] is not None for c in cases.values()) \
        else []
    first = list(dict.fromkeys(cid for r in res["requirements"] for cid in r["cases"]))
    places = margins + [f for cid in first for f in shown(cases[cid])]
    return len(set(places)), len(places)


def test_a_case_of_two_requirements_is_shown_once_and_referenced(results, monkeypatch):
    distinct, places = _expected(results)
    drawn = []
    real_draw = figures.draw
    monkeypatch.setattr(figures, "draw", lambda req: drawn.append(req.key) or real_draw(req))
    html = render_all(results, ["html", "pdf"])["report.html"].decode()
    assert len(drawn) == len(set(drawn)) == distinct     # html and pdf share the drawings
    embedded = EMBEDDED.findall(html)
    assert len(embedded) == len(set(embedded)) == distinct
    assert html.count("data:image/png;base64,") == distinct
    uses = USE.findall(html)
    assert len(uses) == places - distinct and set(uses) <= set(embedded)
    blocks = dict(re.findall(r'<div class="case c-\w+" id="(GB-FGS-0[12]0)--VC-FGS-010-01">'
                             r'(.*?)</div>', html, flags=re.S))
    full, ref = blocks["GB-FGS-010"], blocks["GB-FGS-020"]
    assert EMBEDDED.findall(full) and "Assumptions the verdict rests on" in full
    # the second place: no figure, no scenario; its own check and a link to the full block
    assert not re.search(r'<image |<use ', ref) and "Assumptions" not in ref
    assert 'href="#GB-FGS-010--VC-FGS-010-01"' in ref
    assert "GB-FGS-020#" in ref and "GB-FGS-010#" not in ref
    assert "<b>Measured:</b>" in ref


def test_pdf_figures_are_vector_and_shown_at_their_design_size(results):
    import pypdf

    view = build_view(results)
    pdf = render_all(results, ["pdf"])["report.pdf"]
    assert pdf.startswith(b"%PDF-") and pdf.rstrip().endswith(b"%%EOF")
    reader = pypdf.PdfReader(io.BytesIO(pdf))
    images = sum(len(page.images) for page in reader.pages)
    assert images == 0                     # every plot is drawn as vectors, no raster
    text = "".join(page.extract_text() for page in reader.pages)
    numbers = [int(n) for n in re.findall(r"Figure\s(\d+):", text)]   # captions
    assert numbers == list(range(1, _expected(results)[1] + 1))
    rendered = figures.render_figures(view.figures, ["print"])
    for req in view.figures:               # the SVG's size is the design size, in points
        svg = rendered[req.key].print_svg.decode()
        w_pt, h_pt = (float(x) for x in re.search(
            r'<svg[^>]* width="([\d.]+)pt" height="([\d.]+)pt"', svg).groups())
        assert (w_pt / 72, h_pt / 72) == pytest.approx(req.size_in, abs=0.01)


def _decode(data: bytes) -> Image.Image:
    im = Image.open(io.BytesIO(data))
    im.load()
    return im


def test_screen_rasters_are_the_painted_area_on_a_palette(results):
    import matplotlib

    view = build_view(results)
    rendered = figures.render_figures(view.figures, ["screen"])
    for req in view.figures:
        r = rendered[req.key]
        scr = _decode(r.screen_png)
        with matplotlib.rc_context(plots.STYLE):
            fig = figures.draw(req)
            assert tuple(fig.get_size_inches()) == pytest.approx(req.size_in)
            full = figures.rasterise(fig)
        assert scr.size == (r.width_px, r.height_px) == (full.shape[1], full.shape[0])
        assert scr.width < req.size_in[0] * figures.DPI
        assert scr.mode == "P" and len(scr.getcolors(256)) <= figures.SCREEN_COLOURS
        assert r.css_width == pytest.approx(r.width_px * 96 / figures.DPI, abs=0.05)
        # The palette keeps the picture: small error against the full-colour raster.
        err = np.abs(np.asarray(full, dtype=float) - np.asarray(scr.convert("RGB"), float))
        assert err.mean() < 2.0 and np.quantile(err, 0.999) < 40


def test_crop_leaves_a_white_margin_and_cuts_nothing(results):
    import matplotlib

    view = build_view(results)
    with matplotlib.rc_context(plots.STYLE):
        for req in view.figures:
            fig = figures.draw(req)
            rgb = figures.rasterise(fig)
            w_in, h_in = fig.get_size_inches()
            assert rgb.shape[1] < w_in * figures.DPI and rgb.shape[0] <= h_in * figures.DPI
            ring = np.concatenate([rgb[0], rgb[-1], rgb[:, 0], rgb[:, -1]])
            assert (ring == 255).all()
            pad = round(figures.PAD_IN * figures.DPI)
            inner = rgb[pad + 1:-pad - 1, pad + 1:-pad - 1]
            assert (inner != 255).any(axis=2).any(axis=0)[[0, -1]].any()  # paint at the pad


def test_every_figure_of_a_shipped_like_report_fits_its_design_canvas(shipped_like):
    """The PDF shows each SVG at its design canvas (nothing past it would be seen): every
    kind's margins keep the painting inside, with white at every edge."""
    import matplotlib

    res, _ = shipped_like
    view = build_view(res)
    with matplotlib.rc_context(plots.STYLE):
        svgs = [figures.to_svg(figures.draw(req)) for req in view.figures]
    assert {req.kind for req in view.figures} >= {"margins", "runs", "curve", "series"}
    for req, rgb in zip(view.figures, figures.rasterise_svgs(svgs, crop=False), strict=True):
        assert rgb.shape[:2] == (round(req.size_in[1] * figures.DPI),
                                 round(req.size_in[0] * figures.DPI)), req.kind
        ring = np.concatenate([rgb[0], rgb[-1], rgb[:, 0], rgb[:, -1]])
        assert (ring == 255).all(), f"{req.kind} figure reaches its canvas's edge"


def test_the_screen_raster_agrees_with_matplotlibs_own_rendering(results):
    """Two renderers of one figure (Typst/resvg of the SVG, matplotlib's Agg) give nearly the
    same pixels: the SVG carries the whole picture."""
    import matplotlib
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    view = build_view(results)
    with matplotlib.rc_context(plots.STYLE):
        for req in view.figures:
            fig = figures.draw(req)
            svg = figures.to_svg(fig)
            fig.set_dpi(figures.DPI)
            canvas = FigureCanvasAgg(fig)
            canvas.draw()
            agg = np.asarray(canvas.buffer_rgba())[:, :, :3].astype(float)
            ours = figures.rasterise_svgs([svg], crop=False)[0].astype(float)
            assert ours.shape == agg.shape
            # compared in 10 x 10 pixel blocks: the two place glyphs a subpixel apart
            h, w = (d // 10 * 10 for d in agg.shape[:2])
            blocks = [a[:h, :w].reshape(h // 10, 10, w // 10, 10, 3).mean(axis=(1, 3))
                      for a in (ours, agg)]
            diff = np.abs(blocks[0] - blocks[1])
            assert diff.mean() < 4.0 and np.quantile(diff, 0.99) < 60, (req.kind, diff.mean())
            ink = [255.0 - a.mean() for a in (ours, agg)]   # the same amount painted
            assert ink[0] == pytest.approx(ink[1], rel=0.15), req.kind


def test_the_same_figure_gives_the_same_svg_bytes(results):
    view = build_view(results)
    a = figures.draw_batch(view.figures, ["print"])
    b = figures.draw_batch(view.figures, ["print"])
    assert all(a[k].print_svg == b[k].print_svg for k in a)
    assert all(b"<dc:date>" not in f.print_svg for f in a.values())


# --- the figure cache ----------------------------------------------------------------------

def _book(results) -> figures.FigureBook:
    book = figures.FigureBook()
    for c in results["cases"]:
        book.add("runs", plots.runs_payload(c))
    return book


def test_figure_cache_returns_identical_bytes_without_drawing(results, tmp_path, monkeypatch):
    book = _book(results)
    first = figures.render_figures(book.requests, cache_dir=tmp_path / "cache")
    names = sorted(p.name for p in (tmp_path / "cache").iterdir())
    assert names == sorted(f"{k}.{m}" for k in first for m in ("print.svg", "screen.png"))
    fresh = render_all(results, ["html", "pdf"])
    assert render_all(results, ["html", "pdf"], figure_cache_dir=tmp_path / "whole") == fresh

    def no_drawing(req):
        raise AssertionError("a cached figure was drawn again")

    monkeypatch.setattr(figures, "draw", no_drawing)
    assert figures.render_figures(book.requests, cache_dir=tmp_path / "cache") == first
    assert render_all(results, ["html", "pdf"], figure_cache_dir=tmp_path / "whole") == fresh


def test_figure_key_follows_the_content(results, monkeypatch):
    case = next(c for c in results["cases"] if len(c["runs"]) >= 2)
    payload = plots.runs_payload(case)
    key = figures.figure_key("runs", payload)
    shuffled = dict(reversed(list(payload.items())))
    assert figures.figure_key("runs", shuffled) == key          # canonical: order-free
    changed = {**payload, "runs": [list(r) for r in payload["runs"]]}
    changed["runs"][1][2] = float(np.nextafter(changed["runs"][1][2], np.inf))   # 1 ulp
    assert figures.figure_key("runs", changed) != key
    assert figures.figure_key("elevation", payload) != key
    monkeypatch.setattr(plots, "STYLE_VERSION", plots.STYLE_VERSION + 1)
    assert figures.figure_key("runs", payload) != key


def test_a_damaged_cache_file_is_drawn_again(results, tmp_path):
    book = _book(results)
    cache = tmp_path / "cache"
    good = figures.render_figures(book.requests, ["print"], cache)
    key = book.requests[0].key
    path = cache / f"{key}.print.svg"
    path.write_bytes(path.read_bytes()[:100])          # a write cut short
    again = figures.render_figures(book.requests, ["print"], cache)
    stored = figures.unseal(path, key, "print", path.read_bytes())     # replaced, sealed
    assert again[key].print_svg == good[key].print_svg == stored


def test_a_cache_folder_that_cannot_be_written_costs_speed_only(results, tmp_path):
    blocked = tmp_path / "not-a-folder"
    blocked.write_text("a file where the cache folder should be")
    out = figures.render_figures(_book(results).requests, cache_dir=blocked)
    assert out and all(r.print_svg and r.screen_png for r in out.values())


def test_unknown_figure_kind_is_named():
    with pytest.raises(KeyError, match="unknown figure kind 'pie'"):
        figures.FigureBook().add("pie", {"x": 1})


# --- long series ---------------------------------------------------------------------------

def test_a_300k_sample_series_is_drawn_as_its_envelope():
    rng = np.random.default_rng(0)
    n = 300_000
    y = rng.normal(size=n)
    y[200_001] = 25.0
    payload = {"id": "S01", "label": "long", "seed": 1, "settle_s": 0.0,
               "signals": [{"name": "residual_x", "panel": "residual [mas]",
                            "t_s": (np.arange(n) * 1e-3).tolist(), "values": y.tolist()}]}
    import matplotlib

    with matplotlib.rc_context(plots.STYLE):
        fig = plots.draw_series(payload)
    (line,) = fig.axes[0].lines[:1]
    assert len(line.get_ydata()) <= plots.MAX_LINE_POINTS
    assert max(line.get_ydata()) == 25.0 and min(line.get_ydata()) == y.min()
    assert fig.axes[0].get_ylim()[1] > 25.0       # the spike is inside the axes


def test_matplotlib_is_imported_lazily_and_pyplot_never():
    code = ("import sys, json\n"
            "from fgs_verify.report import view, html, figures, plots\n"
            "assert 'matplotlib' not in sys.modules, 'imported with the report modules'\n"
            "book = figures.FigureBook()\n"
            "book.add('curve', {'id': 'C', 'metric': 'm', 'unit': '-', 'statistic': 'value',\n"
            "    'value': 1.0, 'threshold': 0.5, 'operator': '>', 'x': [1, 2], 'y': [1, 2],\n"
            "    'y_ref': None, 'ref_label': 'r', 'x_label': 'x', 'title': 't'})\n"
            "figures.render_figures(book.requests)\n"
            "figures.preload()\n"
            "assert 'matplotlib' in sys.modules and 'matplotlib.pyplot' not in sys.modules\n")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


# --- a project like the shipped one --------------------------------------------------------

class NoisySimulator(FakeSimulator):
    """The fake simulator with the evidence signals of a real run: residual, input and
    command, two axes, 1 kHz white noise (the least compressible picture)."""

    def __call__(self, model, scenario, seed, store_signals):
        out = super().__call__(model, scenario, seed, False)
        if not store_signals:
            return out
        n = int(scenario.duration_s * 1000)
        rng = np.random.default_rng(seed)
        sig = {name: FakeSignal(rng.normal(0.0, scale, (n, 2)), unit)
               for name, scale, unit in (("residual_arcsec", 0.04, "arcsec"),
                                         ("input_arcsec", 0.4, "arcsec"),
                                         ("command_mrad", 0.05, "mrad"))}
        return FakeResult(out.metrics, np.arange(n) / 1000.0, sig)


@pytest.fixture(scope="module")
def shipped_like(tmp_path_factory):
    """The shipped project run for real, two seeds per case (every figure kind a shipped
    report has, with real signals; the fake simulator cannot feed the windowed pointing
    products of the shipped statistical cases)."""
    root = copy_shipped_project(Path(tmp_path_factory.mktemp("shipped")))
    res = run_verification(load_project(root), max_runs=2)
    return res, render_all(res, ["html"])["report.html"].decode()


def test_html_of_a_shipped_like_project_is_small_and_self_contained(shipped_like):
    res, html = shipped_like
    assert len(html.encode()) < 1.5e6
    assert "<script" not in html and "<link" not in html
    assert not re.search(r'(src|href)="(?!#|data:image/png;base64,)', html)
    distinct, places = _expected(res)
    assert len(EMBEDDED.findall(html)) == html.count("data:image/png;base64,") == distinct
    assert len(USE.findall(html)) == places - distinct


def test_every_requirement_still_shows_verdict_value_threshold_margin_assumptions(shipped_like):
    res, html = shipped_like
    cases = {c["id"]: c for c in res["cases"]}
    for r in res["requirements"]:
        section = html.split(f'<section class="req" id="{r["id"]}">')[1].split("</section>")[0]
        for cid in r["cases"]:
            c = cases[cid]
            # the case's block runs to the next case's (it nests divs of its own)
            block = section.split(f'id="{r["id"]}--{cid}">')[1].split('<div class="case ')[0]
            assert f"badge v-{c['verdict']}" in block and "<b>Measured:</b>" in block
            first = next(q["id"] for q in res["requirements"] if cid in q["cases"])
            if first != r["id"]:   # shown in full once: here its own checks and a link
                assert f'href="#{first}--{cid}"' in block
                for ch in c["checks"]:
                    assert (f"{ch['requirement']}#{ch['criterion']}" in block) == (
                        ch["requirement"] == r["id"])
                continue
            assert "Assumptions the verdict rests on" in block
            for a in c["assumptions"]:
                assert a.replace("'", "&#39;").replace('"', "&#34;") in block
            for ch in c["checks"]:
                assert f"{ch['requirement']}#{ch['criterion']}" in block and "margin" in block
            runs = [x for x in c["runs"] if x["value"] is not None]
            if len(runs) >= 2 or (c.get("evidence") or {}).get("x"):
                assert re.search(r'<image id="|<use href="#', block), \
                    f"{cid} under {r['id']} lost its evidence figure"


def test_swapped_cached_figures_are_detected_redrawn_and_said_once(results, tmp_path, capsys):
    """Issue 25 fault 7: the figure cache is digest-checked, not trusted by file name."""
    book = _book(results)
    cache = tmp_path / "cache"
    first = figures.render_figures(book.requests, cache_dir=cache)
    a, b = sorted(first)[:2]
    for medium, suffix in (("screen", "png"), ("print", "svg")):      # swap both uses
        pa, pb = cache / f"{a}.{medium}.{suffix}", cache / f"{b}.{medium}.{suffix}"
        da, db = pa.read_bytes(), pb.read_bytes()
        pa.write_bytes(db)
        pb.write_bytes(da)
    capsys.readouterr()
    again = figures.render_figures(book.requests, cache_dir=cache)
    assert again[a] == first[a] and again[b] == first[b]       # the right pictures
    assert again[a].screen_png != first[b].screen_png
    err = capsys.readouterr().err
    assert err.count("figure cache") == 1
    assert f"figure cache {cache}: 4 cached figure file(s) not trusted" in err
    assert "its digest does not match (swapped or corrupted)" in err
    for key in (a, b):                                         # the files are right again
        raw = (cache / f"{key}.screen.png").read_bytes()
        assert figures.unseal(cache / "x", key, "screen", raw) == first[key].screen_png
    figures.render_figures(book.requests, cache_dir=cache)
    assert capsys.readouterr().err == ""                      # said once, not again
    html = render_all(results, ["html"], figure_cache_dir=cache)
    assert html == render_all(results, ["html"])               # embeds the right pictures
