"""Each distinct figure drawn once, rasterised for its use, and optionally cached by content.

The view asks for figures through a :class:`FigureBook`: ``book.add(kind, payload)``
returns the figure's key (None when there is nothing to draw). Equal ``(kind, payload)``
give one key, so a figure shown under three requirements is drawn once and embedded once.
:func:`render_figures` then draws (or loads from a cache folder) every figure of the book.

One drawing per figure (a matplotlib ``Figure`` at its design size) serves both uses:

* ``print``: the figure as SVG (vector; its text set by Typst in the DejaVu fonts that ship
  with matplotlib, :func:`font_dirs`, so the PDF looks the same on every machine), shown in
  the PDF at its design size (:attr:`FigureRequest.size_in`, known before
  it is drawn); ids and metadata are fixed, so the same payload gives the same bytes;
* ``screen``: that SVG rasterised at :data:`DPI` by Typst (resvg; matplotlib does not draw
  the figure a second time), the painted area plus :data:`PAD_IN` on a palette of
  :data:`SCREEN_COLOURS` colours, shown at the design size in CSS pixels (96 per inch),
  i.e. 1.56 image pixels per CSS pixel, so the figure stays sharp on high-density screens.

Cache: the key is the sha256 of the kind, the payload (canonical JSON), the style version of
:mod:`.plots`, the matplotlib and Pillow versions and the raster settings (:data:`RASTER`);
one file per key and use, ``<key>.print.svg`` / ``<key>.screen.png``, written atomically, each
behind a digest of its key, use and bytes (:mod:`.figure_seal`: a swapped or damaged file is
said once and drawn again). A file that is not a complete SVG / PNG is ignored (the figure is
drawn again and the file replaced); a cache folder that cannot be written only costs speed,
never the report.
"""

from __future__ import annotations

import base64
import hashlib
import io
import json
import os
import struct
import tempfile
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from ..file_modes import follow_umask
from . import plots
from .figure_seal import say_untrusted, seal, unseal

#: Screen raster resolution, dots per inch of the design size.
DPI = 150
#: White margin kept around the painted area, inches.
PAD_IN = 0.06
#: Palette size of the screen rasters.
SCREEN_COLOURS = 64
#: zlib level of the screen rasters (9 is 3x slower for 8 % fewer bytes).
SCREEN_ZLIB_LEVEL = 6
#: CSS pixels per inch (the CSS reference pixel).
CSS_PX_PER_IN = 96
MEDIA = ("screen", "print")
#: How each use is made (part of the cache key).
RASTER = (f"print: svg, whole canvas; screen: the svg by typst/resvg, painted area, "
          f"zlib {SCREEN_ZLIB_LEVEL}")
#: File suffix of each use in the cache folder.
SUFFIX = {"print": "svg", "screen": "png"}

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_PNG_END = b"\x00\x00\x00\x00IEND\xaeB`\x82"
_SVG_END = b"</svg>\n"


@dataclass(frozen=True)
class FigureRequest:
    """A figure the report shows: its content key, kind and the payload it is drawn from."""

    key: str
    kind: str
    payload: dict

    @property
    def size_in(self) -> tuple[float, float]:
        """Design size (width, height), inches: the size the PDF shows the figure at."""
        return plots.design_size_in(self.kind, self.payload)


@dataclass(frozen=True)
class RenderedFigure:
    """One figure's renderings (``None`` for a use that was not asked for): ``print_svg``
    the SVG of the PDF, ``screen_png`` the HTML's raster; ``width_px``/``height_px``: the
    screen raster's size (0 without one)."""

    key: str
    width_px: int
    height_px: int
    print_svg: bytes | None = None
    screen_png: bytes | None = None

    @property
    def anchor(self) -> str:
        """The HTML id of the figure's one embedded copy."""
        return "fig-" + self.key[:16]

    @property
    def css_width(self) -> float:
        return round(self.width_px * CSS_PX_PER_IN / DPI, 1)

    @property
    def css_height(self) -> float:
        return round(self.height_px * CSS_PX_PER_IN / DPI, 1)

    def uri(self, medium: str = "screen") -> str:
        """``data:`` URI of the screen raster (the HTML's only medium)."""
        if medium != "screen" or self.screen_png is None:
            raise ValueError(f"figure {self.key[:12]} was not rendered for {medium}")
        return "data:image/png;base64," + base64.b64encode(self.screen_png).decode("ascii")


class FigureBook:
    """The distinct figures a report asks for, in order of first use."""

    def __init__(self) -> None:
        self._requests: dict[str, FigureRequest] = {}

    def add(self, kind: str, payload: dict | None) -> str | None:
        """Key of the figure ``kind`` drawn from ``payload`` (None: nothing to draw)."""
        if payload is None:
            return None
        if kind not in plots.KINDS:
            raise KeyError(f"unknown figure kind {kind!r}; known: {sorted(plots.KINDS)}")
        key = figure_key(kind, payload)
        self._requests.setdefault(key, FigureRequest(key, kind, payload))
        return key

    @property
    def requests(self) -> list[FigureRequest]:
        return list(self._requests.values())


def _jsonable(value):
    if hasattr(value, "item"):   # numpy scalars
        return value.item()
    if hasattr(value, "tolist"):  # numpy arrays
        return value.tolist()
    raise TypeError(f"figure payloads hold JSON values only, got {type(value).__name__}")


@lru_cache(maxsize=1)
def _library_versions() -> str:
    from importlib.metadata import version

    return (f"matplotlib {version('matplotlib')}; pillow {version('pillow')}; "
            f"typst {version('typst')}")


def figure_key(kind: str, payload: dict) -> str:
    """sha256 (hex) identifying the picture of ``kind`` drawn from ``payload``."""
    doc = {"kind": kind, "payload": payload, "style": plots.STYLE_VERSION,
           "libraries": _library_versions(), "dpi": DPI, "pad_in": PAD_IN,
           "screen_colours": SCREEN_COLOURS, "raster": RASTER}
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"), default=_jsonable)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def png_size(data: bytes) -> tuple[int, int]:
    """(width, height) in pixels from a PNG's header."""
    return struct.unpack(">II", data[16:24])


def _complete(data: bytes, medium: str) -> bool:
    if medium == "print":
        return data.startswith(b"<?xml") and data.endswith(_SVG_END)
    return data.startswith(_PNG_SIGNATURE) and data.endswith(_PNG_END) and len(data) > 57


# --- drawing and rasterising --------------------------------------------------------------

#: Typst source that rasterises SVGs: one page per figure, the page the SVG's size.
_RASTER_TYP = """#set page(width: auto, height: auto, margin: 0pt, fill: white)
#for k in json(bytes(sys.inputs.keys)) { page(image(bytes(sys.inputs.at(k)), format: "svg")) }
"""


@lru_cache(maxsize=1)
def font_dirs() -> tuple[str, ...]:
    """The folders of the fonts the figures' SVG names (matplotlib's own DejaVu fonts: the
    same files wherever this matplotlib version is installed; never the system's)."""
    import matplotlib

    return (str(Path(matplotlib.get_data_path()) / "fonts" / "ttf"),)


def crop_painted(rgb):
    """What is painted of an ``(H, W, 3)`` uint8 RGB raster on white, plus :data:`PAD_IN`
    (the whole raster when nothing is painted)."""
    import numpy as np

    painted = (rgb != 255).any(axis=2)
    rows = np.flatnonzero(painted.any(axis=1))
    cols = np.flatnonzero(painted.any(axis=0))
    if rows.size == 0:
        return rgb
    pad = round(PAD_IN * DPI)
    return rgb[max(0, rows[0] - pad):rows[-1] + 1 + pad, max(0, cols[0] - pad):cols[-1] + 1 + pad]


def rasterise_svgs(svgs: Sequence[bytes], crop: bool = True) -> list:
    """The screen rasters of ``svgs`` (figures of :func:`to_svg`), ``(H, W, 3)`` uint8 RGB at
    :data:`DPI`, each cropped to what is painted (:func:`crop_painted`; ``crop`` False: the
    whole canvas): all of them in one
    Typst compile (resvg, in Rust: a fraction of a second where matplotlib's Agg would draw
    every figure a second time)."""
    import tempfile as _tempfile

    import numpy as np
    import typst
    from PIL import Image

    if not svgs:
        return []
    keys = [f"f{i}" for i in range(len(svgs))]
    inputs = {"keys": json.dumps(keys), **{k: svg.decode("utf-8") for k, svg in zip(keys, svgs,
                                                                                   strict=True)}}
    with _tempfile.TemporaryDirectory(prefix="fgs-verify-raster-") as tmp:
        src = Path(tmp) / "raster.typ"
        src.write_text(_RASTER_TYP, encoding="utf-8")
        pages = typst.compile(str(src), root=tmp, sys_inputs=inputs, format="png",
                              ppi=float(DPI), ignore_system_fonts=True,
                              font_paths=list(font_dirs()))
    if isinstance(pages, bytes):   # one page
        pages = [pages]
    rgbs = [np.asarray(Image.open(io.BytesIO(png)).convert("RGB")) for png in pages]
    return [crop_painted(rgb) for rgb in rgbs] if crop else rgbs


def rasterise(fig):
    """The screen raster of a matplotlib ``fig``: its SVG rasterised (:func:`rasterise_svgs`),
    the same pixels the report shows."""
    return rasterise_svgs([to_svg(fig)])[0]


def encode_screen(raster) -> bytes:
    """Palette PNG bytes of a screen raster."""
    import numpy as np
    from PIL import Image

    image = Image.fromarray(np.ascontiguousarray(raster), "RGB")
    buf = io.BytesIO()
    image.quantize(SCREEN_COLOURS, method=Image.Quantize.FASTOCTREE,
                   dither=Image.Dither.NONE).save(buf, format="PNG",
                                                  compress_level=SCREEN_ZLIB_LEVEL)
    return buf.getvalue()


def to_svg(fig) -> bytes:
    """The SVG of ``fig`` at its design size: no date, element ids from a fixed salt (call
    inside ``matplotlib.rc_context(plots.STYLE)``): the same figure gives the same bytes."""
    buf = io.BytesIO()
    fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": "fgs-verify"})
    return buf.getvalue()


def preload() -> None:
    """Import matplotlib, its SVG backend, Pillow and Typst and load the report's font
    (~0.5 s), e.g. in a worker process before it draws (it changes rcParams while it runs:
    not on a thread of a process that draws)."""
    import matplotlib
    import PIL.Image  # noqa: F401
    import typst  # noqa: F401
    from matplotlib.figure import Figure

    with matplotlib.rc_context(plots.STYLE):
        fig = Figure(figsize=(1.0, 1.0))
        fig.text(0.5, 0.5, "0")
        to_svg(fig)


def draw(request: FigureRequest):
    """The matplotlib figure of ``request`` (call inside ``matplotlib.rc_context(STYLE)``)."""
    return plots.KINDS[request.kind].draw(request.payload)


# --- the cache -----------------------------------------------------------------------------

def _cache_path(cache_dir: Path, key: str, medium: str) -> Path:
    return cache_dir / f"{key}.{medium}.{SUFFIX[medium]}"


def _load(cache_dir: Path | None, key: str, medium: str) -> bytes | None:
    if cache_dir is None:
        return None
    path = _cache_path(cache_dir, key, medium)
    try:
        raw = path.read_bytes()
    except OSError:
        return None
    data = unseal(path, key, medium, raw)       # digest-checked, like the run records
    return data if data is not None and _complete(data, medium) else None


def _store(cache_dir: Path | None, key: str, medium: str, data: bytes) -> None:
    if cache_dir is None:
        return
    try:
        cache_dir.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{key[:12]}-", dir=cache_dir)
        follow_umask(fd)
        try:
            with os.fdopen(fd, "wb") as fh:
                fh.write(seal(key, medium, data))
            os.replace(tmp, _cache_path(cache_dir, key, medium))
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError:
        pass   # a cache that cannot be written costs speed only


def render_figures(requests: Iterable[FigureRequest], media: Sequence[str] = MEDIA,
                   cache_dir: str | Path | None = None,
                   worker=None) -> dict[str, RenderedFigure]:
    """``{key: RenderedFigure}`` with the renderings for ``media`` of every request.

    ``cache_dir``: a folder of rendered figures (None: no cache); figures found there are not
    drawn, figures drawn are stored there. ``worker``: a started
    :class:`~.render_worker.RenderWorker` that draws part of them (None: all here).
    """
    for m in media:
        if m not in MEDIA:
            raise ValueError(f"unknown medium {m!r}; expected one of {MEDIA}")
    folder = Path(cache_dir) if cache_dir is not None else None
    out: dict[str, RenderedFigure] = {}
    missing: dict[str, FigureRequest] = {}
    for req in requests:
        if req.key in out or req.key in missing:
            continue
        found = {m: _load(folder, req.key, m) for m in media}
        if media and all(found.values()):
            w, h = png_size(found["screen"]) if found.get("screen") else (0, 0)
            out[req.key] = RenderedFigure(req.key, w, h, found.get("print"),
                                          found.get("screen"))
        else:
            missing[req.key] = req
    if missing:
        drawn = _draw_missing(list(missing.values()), media, worker)
        for fig in drawn.values():
            for m in media:
                _store(folder, fig.key, m, fig.print_svg if m == "print" else fig.screen_png)
        out.update(drawn)
    say_untrusted(folder)
    return out


#: Relative drawing cost of a figure kind (the others: 1), for sharing them with a worker.
DRAW_COST = {"series": 3.0, "margins": 2.0}
#: Fewer figures than this to draw: all here (a worker's round trip would cost more).
SHARE_MIN_FIGURES = 4


def share(requests: Sequence[FigureRequest]) -> tuple[list[FigureRequest], list[FigureRequest]]:
    """(for this process, for the worker): the costliest first, each to the lighter side;
    each side keeps the requests' order."""
    order = sorted(range(len(requests)), key=lambda i: -DRAW_COST.get(requests[i].kind, 1.0))
    load, sides = [0.0, 0.0], ([], [])
    for i in order:
        side = 0 if load[0] <= load[1] else 1
        load[side] += DRAW_COST.get(requests[i].kind, 1.0)
        sides[side].append(i)
    here, there = (sorted(s) for s in sides)
    return [requests[i] for i in here], [requests[i] for i in there]


def _draw_missing(requests: list[FigureRequest], media: Sequence[str],
                  worker=None) -> dict[str, RenderedFigure]:
    """Draw ``requests``: about half in ``worker`` when there is one and enough to share,
    the rest here; what the worker fails to draw is drawn here too."""
    if worker is None or len(requests) < SHARE_MIN_FIGURES:
        return draw_batch(requests, media)
    here, there = share(requests)
    future = worker.submit(draw_batch, there, tuple(media))
    out = draw_batch(here, media)
    theirs = worker.result(future)
    if theirs is None:
        theirs = draw_batch(there, media)
    out.update(theirs)
    return {r.key: out[r.key] for r in requests}


def draw_batch(requests: Sequence[FigureRequest],
               media: Sequence[str]) -> dict[str, RenderedFigure]:
    """Draw each figure once, as SVG (matplotlib: the costly part); the PDF takes the SVGs,
    and the HTML's rasters are rasterised from them in one go (:func:`rasterise_svgs`) and
    quantised on a thread pool (Pillow's quantiser and zlib release the GIL)."""
    from concurrent.futures import ThreadPoolExecutor

    import matplotlib

    with matplotlib.rc_context(plots.STYLE):
        svgs = [to_svg(draw(req)) for req in requests]
    if "screen" not in media:
        return {req.key: RenderedFigure(req.key, 0, 0, svg, None)
                for req, svg in zip(requests, svgs, strict=True)}
    rasters = rasterise_svgs(svgs)
    with ThreadPoolExecutor(max_workers=2) as pool:
        pngs = list(pool.map(encode_screen, rasters))
    keep = "print" in media
    return {req.key: RenderedFigure(req.key, raster.shape[1], raster.shape[0],
                                    svg if keep else None, png)
            for req, svg, raster, png in zip(requests, svgs, rasters, pngs, strict=True)}
