"""``fgs-verify model show NAME``: the plant and LOS figures of a model file."""

from __future__ import annotations

import argparse

from .common import add_model_argument, emit


def register(sub) -> None:
    p = sub.add_parser("model", help="inspect a model configuration (models/*.yaml)",
                       description="Inspect a model configuration.")
    msub = p.add_subparsers(dest="model_command", metavar="ACTION", required=True)
    show = msub.add_parser(
        "show", help="print the LOS Jacobian, FSM step figures and nonlinearity",
        description="Validate a model file and print its derived figures: the LOS sensitivity "
                    "matrix J from the ray trace (m/rad and sky arcsec/rad), the FSM step "
                    "response (2 % and 5 % settling time in ms, overshoot in %, rise time), "
                    "the -3 dB bandwidth in Hz, and the largest deviation of the nonlinear "
                    "centroid map from J over the FSM range (µm).")
    add_model_argument(show, positional=True)
    show.add_argument("--json", action="store_true", help="print the figures as JSON")
    show.set_defaults(func=_show)


def _show(args: argparse.Namespace) -> int:
    from ..model_summary import summarize_model
    from .common import load_cli_model

    loaded = load_cli_model(args)
    summary = summarize_model(loaded)
    return emit(args, summary, format_summary)


def format_summary(s: dict) -> str:
    """Human-readable rendering of :func:`summarize_model`'s dictionary."""
    jm, ja = s["los_jacobian_m_per_rad"], s["los_jacobian_arcsec_per_rad"]
    st = s["settling_time_ms"]
    lines = [
        f"model {s['name']}  ({s['path']})",
        f"  LOS Jacobian J [m/rad]        [[{jm[0][0]:.6f}, {jm[0][1]:.2e}], "
        f"[{jm[1][0]:.2e}, {jm[1][1]:.6f}]]",
        f"  LOS Jacobian J [arcsec/rad]   [[{ja[0][0]:.1f}, {ja[0][1]:.2e}], "
        f"[{ja[1][0]:.2e}, {ja[1][1]:.1f}]]",
        f"  plate scale                   {s['plate_scale_arcsec_per_m']:.1f} arcsec/m "
        f"(reading: {s['plate_scale_reading']})",
        f"  FSM natural frequency         x {s['natural_frequency_rad_s'][0]:.1f} rad/s, "
        f"y {s['natural_frequency_rad_s'][1]:.1f} rad/s",
        f"  FSM command range             ±{s['command_limit_mrad']:g} mrad "
        f"(reading: {s['range_reading']})",
        f"  step settling time            {st['2%']:.3f} ms (2 %), {st['5%']:.3f} ms (5 %)",
        f"  step overshoot                {s['overshoot_pct']:.2f} %",
        f"  step rise time (10-90 %)      {s['rise_time_ms']:.3f} ms",
        f"  -3 dB bandwidth               {s['bandwidth_hz']:.1f} Hz",
        f"  nonlinearity over ±{s['command_limit_mrad']:g} mrad   "
        f"{s['nonlinearity_max_um']:.3f} µm max |c - J q| "
        f"(x {s['nonlinearity_axis_um']['x']:.3f} µm, y {s['nonlinearity_axis_um']['y']:.3f} µm)",
    ]
    if s.get("choices"):
        lines.append("  readings of ambiguous points (model settings):")
        for c in s["choices"]:
            lines.append(f"    {c['setting']:<40} {c['value']}")
    for w in s.get("warnings", []):
        lines.append(f"  warning: {w}")
    return "\n".join(lines)
