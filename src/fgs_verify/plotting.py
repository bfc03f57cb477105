"""One pyplot set-up and one way to save a figure, for every room that draws (outside the
report, whose figures are content-addressed rasters of their own).

::

    plt = pyplot()                                   # matplotlib, Agg backend, on first use
    fig, ax = plt.subplots(); ...
    save_figure(fig, Path("figs"), "residual")       # figs/residual.png + .svg, then closed
    png_bytes(fig)                                   # PNG bytes (trade figures), then closed

Files are written at :data:`FILE_DPI` with a tight bounding box; a folder that cannot be
written is a :class:`~fgs_verify.errors.BuildError` (exit 2) naming it.
"""

from __future__ import annotations

import io
from pathlib import Path

#: Resolution of PNG figure files, dots per inch (SVGs are vector).
FILE_DPI = 120


def pyplot():
    """``matplotlib.pyplot`` on the non-interactive Agg backend (imported on first use)."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, out_dir: str | Path, stem: str, *, dpi: int = FILE_DPI,
                formats: tuple[str, ...] = ("png", "svg"), close: bool = True) -> list[Path]:
    """Write ``fig`` as ``out_dir/stem.<format>`` for each format (folder created); returns
    the paths. ``close``: release the figure afterwards."""
    from .errors import BuildError

    folder = Path(out_dir)
    out = []
    try:
        folder.mkdir(parents=True, exist_ok=True)
        for ext in formats:
            p = folder / f"{stem}.{ext}"
            fig.savefig(p, dpi=dpi, bbox_inches="tight")
            out.append(p)
    except OSError as exc:
        raise BuildError(f"{folder}: cannot write the figures there "
                         f"({exc.strerror or exc}); give a writable folder") from None
    finally:
        if close:
            pyplot().close(fig)
    return out


def png_bytes(fig, *, dpi: int = FILE_DPI, close: bool = True) -> bytes:
    """``fig`` as PNG bytes (tight bounding box); ``close``: release the figure."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    if close:
        pyplot().close(fig)
    return buf.getvalue()
