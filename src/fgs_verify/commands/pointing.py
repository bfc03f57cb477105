"""``fgs-verify pointing analyze FILE``: ECSS pointing error indices of a saved simulation or
of FSC telemetry."""

from __future__ import annotations

import argparse
import contextlib
import sys

from .common import print_json

DEFAULT_INDICES = ("APE", "MPE", "RPE")
INDEX_CHOICES = ("APE", "MPE", "RPE", "PDE", "AKE", "MKE", "RKE", "KDE")
#: Axes reported (both-max is for requirement criteria; its summary follows from x and y).
REPORT_AXES = ("x", "y", "radial")


def register(sub) -> None:
    p = sub.add_parser(
        "pointing", help="pointing error indices (ECSS APE/MPE/RPE/PDE) of a time series",
        description="Pointing error engineering in ECSS-E-ST-60-10C terms on an error time "
                    "series.")
    psub = p.add_subparsers(dest="pointing_command", metavar="ACTION", required=True)
    a = psub.add_parser(
        "analyze", help="windowed pointing error indices of a saved simulation or telemetry",
        description="Compute ECSS pointing error indices per window and summarise them "
                    "(n_windows, mean, p50, p95, p99, max; arcsec in JSON, mas in the "
                    "table) per axis x, y and radial. APE = |e| per sample; MPE = |mean of "
                    "e over the window|; RPE = RMS of e about its window mean (windowed "
                    "std; radial = sqrt(sx^2 + sy^2)); PDE = |difference of two window "
                    "means --separation-s apart|; AKE/MKE/RKE/KDE = the same on the "
                    "knowledge error (simulation files only). A window of S seconds covers "
                    "the closed interval [t, t + S] (round(S*rate)+1 samples); only "
                    "windows inside the data count. FILE is a simulation saved with "
                    "'fgs-verify simulate ... --save FILE.npz' (the exposure window "
                    "t >= settle; error = true residual about the target) or a telemetry "
                    "v1 file (.csv/.npz; one FSC's centroid in arcsec via the file's plate "
                    "scale, relative to its mean over the file since telemetry records no "
                    "target; windows in time on the irregular frame times, samples "
                    "weighted equally).")
    a.add_argument("file", metavar="FILE",
                   help="saved simulation (.npz from simulate --save) or telemetry (.csv, "
                        ".npz)")
    a.add_argument("--window-s", type=float, default=None, metavar="S",
                   help="window length in seconds (default: the whole series, one window)")
    a.add_argument("--index", nargs="+", choices=INDEX_CHOICES, default=None,
                   metavar="INDEX",
                   help="indices to compute, any of " + ", ".join(INDEX_CHOICES)
                        + f" (default: {' '.join(DEFAULT_INDICES)}); give FILE first or end "
                          "the list with --")
    a.add_argument("--placement", choices=("disjoint", "sliding"), default="disjoint",
                   help="disjoint: windows tile the data with step S (default); sliding: "
                        "a window starts every --step-s")
    a.add_argument("--step-s", type=float, default=None, metavar="S",
                   help="sliding-window step in seconds (default: one sample, i.e. every "
                        "window inside the data)")
    a.add_argument("--separation-s", type=float, default=None, metavar="S",
                   help="PDE/KDE: start-to-start separation of the two windows in seconds "
                        "(default: the window length, adjacent windows)")
    a.add_argument("--sensor", default=None, metavar="NAME",
                   help="telemetry: which FSC (default: the first FSC in the file)")
    a.add_argument("--json", action="store_true",
                   help="print the results as JSON (values in arcsec)")
    a.add_argument("--plot", metavar="DIR", default=None,
                   help="write per index the per-window statistic vs window start and its "
                        "empirical CDF (PNG and SVG) to DIR")
    a.set_defaults(func=_analyze)


def load_series(path: str, *, sensor: str | None, knowledge: bool):
    """``({"performance": ErrorSeries, "knowledge": ErrorSeries | None}, repairs)`` of a
    saved simulation or a telemetry file (its reader's located errors on bad input)."""
    from ..errors import BuildError
    from ..pointing.series import from_telemetry, is_saved_simulation, read_simulation

    if is_saved_simulation(path):
        if sensor is not None:
            raise BuildError(f"--sensor applies to telemetry; {path} is a saved simulation")
        know = read_simulation(path, error="knowledge") if knowledge else None
        return {"performance": read_simulation(path), "knowledge": know}, []
    from ..disturbance.telemetry import read_telemetry

    load = read_telemetry(path)
    with located(path):
        perf = from_telemetry(load.telemetry, sensor=sensor)
    return {"performance": perf, "knowledge": None}, list(load.repairs)


@contextlib.contextmanager
def located(path: str):
    """Prefix the file name to a :class:`PointingError` raised inside (exit 2)."""
    from ..pointing.windows import PointingError

    try:
        yield
    except PointingError as exc:
        raise PointingError(f"{path}: {exc}") from None


def _analyze(args: argparse.Namespace) -> int:
    from ..pointing.analyze import analyze_series
    from ..pointing.indices import is_knowledge

    indices = tuple(args.index or DEFAULT_INDICES)
    series, repairs = load_series(args.file, sensor=args.sensor,
                                  knowledge=any(is_knowledge(i) for i in indices))
    for r in repairs:
        print(f"fgs-verify: repair: {r}", file=sys.stderr)
    with located(args.file):
        result = analyze_series(series, window_s=args.window_s, indices=indices,
                                placement=args.placement, step_s=args.step_s,
                                separation_s=args.separation_s, axes=REPORT_AXES,
                                plot_dir=args.plot)
    result = {"file": str(args.file), **result, "repairs": repairs}
    if args.json:
        print_json(result)
    else:
        print(format_analysis(result))
    return 0


def format_analysis(d: dict) -> str:
    """The text table of :func:`fgs_verify.pointing.analyze.analyze_series`'s result, mas."""
    from ..units import MAS_PER_ARCSEC

    lines = [f"{d['file']}: {d['source']}, {d['label']}",
             f"  error: {d['error']} ({d['reference']})",
             f"  {d['samples']} samples over {d['duration_s']:.6g} s ({d['sampling']}); "
             f"{d['windows']}"]
    head = (f"  {'index':<6}{'axis':<8}{'windows':>9}{'mean':>10}{'p50':>10}{'p95':>10}"
            f"{'p99':>10}{'max':>10}   [mas]")
    lines.append(head)
    for name, per_axis in d["indices"].items():
        for axis, s in per_axis.items():
            vals = "".join(f"{s[k] * MAS_PER_ARCSEC:10.4g}"
                           for k in ("mean", "p50", "p95", "p99", "max"))
            lines.append(f"  {name:<6}{axis:<8}{s['n_windows']:>9d}{vals}")
    lines.extend(f"  note: {n}" for n in d["notes"])
    lines.extend(f"  figure {f}" for f in d["figures"])
    return "\n".join(lines)
