"""``fgs-verify flight synth`` and ``fgs-verify flight analyze``: flight-like telemetry."""

from __future__ import annotations

import argparse
import sys

from .common import print_json


def register(sub) -> None:
    p = sub.add_parser(
        "flight", help="synthesise or analyse FGS flight telemetry (FSC1/FSC2 + gyro)",
        description="Flight telemetry in the 'fgs-verify telemetry v1' format (CSV with a "
                    "commented header, or NPZ): one row per sensor sample with columns "
                    "sensor,t_s,x,y; FSC centroids in px, gyro rates in arcsec/s projected to "
                    "the FSC axes. See fgs_verify.disturbance.telemetry for the full format.")
    fsub = p.add_subparsers(dest="flight_command", metavar="ACTION", required=True)

    s = fsub.add_parser(
        "synth", help="write a synthetic FGS-off flight-like telemetry file",
        description="Generate seeded synthetic telemetry with the FGS off (like the paper's "
                    "840 s dataset): balloon jitter from the model's 'disturbance' section, "
                    "measured by the FSCs and the gyro of its 'sensors' section. The header "
                    "says 'synthetic: true' and records the injected truth (meta truth_*).")
    s.add_argument("--out", required=True, metavar="FILE",
                   help="output file; .csv or .npz selects the format")
    s.add_argument("--duration", type=float, default=840.0, metavar="S",
                   help="length of the record in seconds (default: 840, the paper's FGS-off "
                        "dataset)")
    s.add_argument("--seed", type=int, default=0, metavar="N",
                   help="non-negative integer seed; same seed, same file (default: 0)")
    s.add_argument("--model", default="superbit", metavar="NAME",
                   help="model name in <project>/models/ or a YAML path (default: superbit)")
    s.add_argument("--elevation", type=float, default=None, metavar="DEG",
                   help="telescope elevation in degrees for the gondola->focal-plane "
                        "projection (default: the model's default_elevation_deg)")
    s.set_defaults(func=_synth)

    a = fsub.add_parser(
        "analyze", help="analyse a telemetry file like the paper's flight-data section",
        description="Per sensor: samples, duration (s), mean sampling rate (Hz), per-axis std "
                    "of the centroid (arcsec; the gyro rate is integrated and detrended); FFT "
                    "amplitude spectrum peaks per axis (Hz, strongest first, from the mean of "
                    "the FSCs); FSC-gyro lag (s, positive = FSC behind) from cross-correlation. "
                    "NaN samples are dropped and each drop is reported.")
    a.add_argument("file", metavar="FILE", help="telemetry file (.csv or .npz)")
    a.add_argument("--json", action="store_true", help="print the results as JSON on stdout")
    a.add_argument("--plot", metavar="DIR", default=None,
                   help="write figures (PNG and SVG) into DIR: centroid scatter with the "
                        "1/10-px grid, FSC1/FSC2/gyro time series, amplitude spectrum")
    a.add_argument("--min-peak-hz", type=float, default=0.05, metavar="HZ",
                   help="ignore spectral peaks below this frequency in Hz (drift leakage; "
                        "default: 0.05)")
    a.add_argument("--max-peak-hz", type=float, default=2.0, metavar="HZ",
                   help="ignore spectral peaks above this frequency in Hz (default: 2.0)")
    a.add_argument("--lag-band", type=float, nargs=2, default=(0.5, 5.0),
                   metavar=("LO_HZ", "HI_HZ"),
                   help="band-pass in Hz applied to FSC and gyro before the lag "
                        "cross-correlation (default: 0.5 5.0)")
    a.set_defaults(func=_analyze)


def _synth(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..disturbance.synthetic import synthesize_flight
    from ..disturbance.telemetry import write_telemetry
    from ..errors import BuildError
    from .common import load_cli_model

    if args.seed < 0:
        raise BuildError(f"--seed must be a non-negative integer, got {args.seed}")
    out = Path(args.out)
    if out.suffix.lower() not in (".csv", ".npz"):
        raise BuildError(f"--out {out}: use a .csv or .npz file name")
    if args.elevation is not None and not 0.0 <= args.elevation <= 90.0:
        raise BuildError(f"--elevation must be within 0..90 deg, got {args.elevation}")
    model = load_cli_model(args).spec
    tel = synthesize_flight(model, duration_s=args.duration, seed=args.seed,
                            elevation_deg=args.elevation)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_telemetry(tel, out)
    counts = ", ".join(f"{s.name} {s.samples}" for s in tel.sensors)
    print(f"wrote {out} (synthetic, FGS off, model {model.name}, seed {args.seed}, "
          f"{args.duration:g} s: {counts} samples)")
    return 0


def _analyze(args: argparse.Namespace) -> int:
    from ..disturbance.analysis import analyze_telemetry
    from ..disturbance.telemetry import read_telemetry

    lo, hi = args.lag_band
    if not 0.0 < lo < hi:
        from ..errors import BuildError

        raise BuildError(f"--lag-band needs 0 < LO_HZ < HI_HZ, got {lo:g} {hi:g}")
    if not 0.0 <= args.min_peak_hz < args.max_peak_hz:
        from ..errors import BuildError

        raise BuildError(f"need 0 <= --min-peak-hz < --max-peak-hz, got {args.min_peak_hz:g} "
                         f"and {args.max_peak_hz:g}")
    load = read_telemetry(args.file)
    for r in load.repairs:
        print(f"fgs-verify: repair: {r}", file=sys.stderr)
    result = analyze_telemetry(load.telemetry, min_peak_hz=args.min_peak_hz,
                               max_peak_hz=args.max_peak_hz, lag_band_hz=tuple(args.lag_band))
    figures = []
    if args.plot:
        from ..disturbance.plots import write_figures

        figures = [str(p) for p in write_figures(load.telemetry, result, args.plot)]
    if args.json:
        d = result.to_dict()
        d["file"] = str(args.file)
        d["repairs"] = list(load.repairs)
        d["figures"] = figures
        print_json(d)
    else:
        print(format_analysis(result, args.file))
        for f in figures:
            print(f"  figure {f}")
    return 0


def format_analysis(result, path) -> str:
    """Human-readable rendering of a :class:`FlightAnalysis`."""
    kind = "SYNTHETIC" if result.synthetic else "flight"
    lines = [f"{path}: {kind} telemetry, {result.duration_s:.1f} s"]
    for name, s in result.sensors.items():
        lines.append(f"  {name:<6} {s.kind:<4} {s.samples:>8d} samples  {s.duration_s:8.1f} s  "
                     f"{s.mean_rate_hz:7.2f} Hz  std x {s.std_arcsec[0]:.4f}\"  "
                     f"y {s.std_arcsec[1]:.4f}\"")
    for ax in ("x", "y"):
        pk = ", ".join(f"{p.frequency_hz:.4f} Hz ({p.amplitude_arcsec:.4f}\")"
                       for p in result.peaks[ax])
        lines.append(f"  peaks {ax} (FSC mean, strongest first): {pk or 'none'}")
    if result.fsc_gyro_lag_s is None:
        lines.append("  FSC-gyro lag: " + (result.fsc_gyro_lag_note or "no gyro in the file"))
    else:
        lines.append(f"  FSC-gyro lag: {result.fsc_gyro_lag_s * 1e3:.1f} ms (FSC behind gyro; "
                     f"x {result.fsc_gyro_lag_axis_s['x'] * 1e3:.1f} ms, "
                     f"y {result.fsc_gyro_lag_axis_s['y'] * 1e3:.1f} ms, "
                     f"correlation {result.fsc_gyro_correlation:.3f})")
    return "\n".join(lines)
