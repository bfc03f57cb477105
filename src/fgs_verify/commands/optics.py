"""``fgs-verify optics psf|budget|summary``: the GigaBIT optical performance model (GB-OTA)."""

from __future__ import annotations

import argparse
import math

from .common import add_model_argument, add_set_argument, emit, overrides_json, print_json


def _positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (v > 0.0 and math.isfinite(v)):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text}")
    return v


def _non_negative(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (v >= 0.0 and math.isfinite(v)):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text}")
    return v


def _elevation(text: str) -> float:
    v = _non_negative(text)
    if v > 90.0:
        raise argparse.ArgumentTypeError(f"elevation must be within 0-90 deg, got {text}")
    return v


def _common(p: argparse.ArgumentParser) -> None:
    add_model_argument(p)
    add_set_argument(p)
    p.add_argument("--aperture-m", type=_positive, metavar="D",
                   help="override the aperture diameter in m (e.g. 1.30, the collaboration's "
                        "alternative to the paper's 1.35 m)")
    p.add_argument("--json", action="store_true", help="print the figures as JSON")


def register(sub) -> None:
    p = sub.add_parser(
        "optics", help="optical performance: PSF FWHM/Strehl, jitter budget, FOV, throughput",
        description="Optical performance model of a telescope (the telescope: section of a "
                    "model file) for the GB-OTA requirements.")
    osub = p.add_subparsers(dest="optics_command", metavar="ACTION", required=True)

    psf = osub.add_parser(
        "psf", help="PSF FWHM and Strehl at a wavelength or over a band",
        description="Polychromatic PSF of the annular pupil with the static WFE budget and a "
                    "per-axis Gaussian LOS jitter (exact OTF-domain convolution). FWHM is "
                    "measured on the PSF profile; Strehl is the peak ratio, printed beside the "
                    "extended Marechal cross-check. Angles in arcsec.")
    _common(psf)
    where = psf.add_mutually_exclusive_group(required=True)
    where.add_argument("--wavelength-nm", type=_positive, metavar="L",
                       help="a single wavelength, nm")
    where.add_argument("--band-nm", type=_positive, nargs=2, metavar=("LO", "HI"),
                       help="a band from LO to HI nm (sampled at telescope.psf."
                            "wavelength_samples wavelengths)")
    psf.add_argument("--jitter-rms-arcsec", type=_non_negative, default=0.0, metavar="S",
                     help="LOS jitter, RMS per axis, arcsec (default 0; GB-FGS-010 allows 0.03)")
    psf.add_argument("--statistic", choices=("worst", "band_average"), default="worst",
                     help="over a band: worst wavelength (largest FWHM, lowest Strehl) or the "
                          "flux-weighted band PSF (default: worst)")
    psf.add_argument("--elevation-deg", type=_elevation, metavar="E",
                     help="telescope elevation in deg (0-90) for the gravity-sag WFE "
                          "placeholder (default: its reference elevation, no sag)")
    psf.add_argument("--plot", metavar="DIR", help="write the PSF figure (PNG and SVG) to DIR")
    psf.set_defaults(func=_psf)

    bud = osub.add_parser(
        "budget", help="largest LOS jitter per GB-OTA-050 band vs the GB-FGS-010 allocation",
        description="For each FWHM benchmark band: the diffraction-only FWHM, the largest "
                    "per-axis LOS jitter (arcsec RMS) for which the FWHM limit holds, and the "
                    "same for the Strehl limit read with jitter; conflicts with the GB-FGS-010 "
                    "allocation are listed. Exit code 0 even when conflicts exist.")
    _common(bud)
    bud.add_argument("--allocation-arcsec", type=_non_negative, default=0.03, metavar="S",
                     help="GB-FGS-010 LOS allocation, arcsec RMS per axis (default 0.03)")
    bud.add_argument("--statistic", choices=("worst", "band_average"), default="worst",
                     help="FWHM over a band: worst wavelength or band PSF (default: worst)")
    bud.add_argument("--plot", metavar="DIR", help="write the budget figure (PNG, SVG) to DIR")
    bud.set_defaults(func=_budget)

    summ = osub.add_parser(
        "summary", help="FOV, plate scale, coverage, throughput, elevation sweep, assumptions",
        description="GB-OTA-020 FOV (deg^2), plate scale (arcsec/px), GB-OTA-030 coverage (nm), "
                    "GB-OTA-070 minimum throughput with and without detector QE, the PSF at the "
                    "ends and middle of the elevation range, and the Phase-A assumptions.")
    _common(summ)
    summ.add_argument("--jitter-rms-arcsec", type=_non_negative, default=0.03, metavar="S",
                      help="LOS jitter for the elevation sweep, arcsec RMS per axis "
                           "(default 0.03)")
    summ.set_defaults(func=_summary)


def _telescope(args):
    from ..errors import BuildError
    from ..optics.performance import with_aperture
    from .common import load_cli_model

    loaded = load_cli_model(args)
    tel = loaded.spec.telescope
    if tel is None:
        raise BuildError(f"{loaded.path}: the model has no 'telescope:' section (optical design)")
    if args.aperture_m is not None:
        tel = with_aperture(tel, args.aperture_m)
    return loaded, tel


def _psf(args: argparse.Namespace) -> int:
    from ..optics.summary import psf_summary

    loaded, tel = _telescope(args)
    band = (args.wavelength_nm, args.wavelength_nm) if args.wavelength_nm else tuple(args.band_nm)
    if band[0] > band[1]:
        band = (band[1], band[0])
    data = {"model": loaded.spec.name, "overrides": overrides_json(args),
            **psf_summary(tel, band, args.jitter_rms_arcsec, args.statistic, args.elevation_deg)}
    if args.plot:
        from ..optics.plots import plot_psf

        limit = next((b.fwhm_max_arcsec for b in tel.fwhm_benchmarks
                      if b.band_nm[0] <= band[0] and band[1] <= b.band_nm[1]), None)
        data["plots"] = [str(p) for p in plot_psf(
            tel, band, args.jitter_rms_arcsec, args.plot, model_name=loaded.spec.name,
            elevation_deg=args.elevation_deg, limit_arcsec=limit)]
    return emit(args, data, format_psf)


def format_psf(d: dict) -> str:
    lo, hi = d["band_nm"]
    where = f"{lo:g} nm" if lo == hi else f"{lo:g}-{hi:g} nm ({d['statistic']})"
    lines = [
        f"model {d['model']}  PSF at {where}",
        f"  aperture_m                 {d['aperture_m']:g}",
        f"  obscuration                {d['obscuration']:.4g} (linear; given as "
        f"{d['obscuration_reading']})",
        f"  wfe_rms_nm                 {d['wfe_rms_nm']:g} (correlation length "
        f"{d['wfe_correlation_length_m']:g} m)",
        f"  jitter_rms_arcsec          {d['jitter_rms_arcsec']:g} per axis",
        f"  fwhm_arcsec                {d['fwhm_arcsec']:.5f}",
        f"  fwhm_static_arcsec         {d['fwhm_static_arcsec']:.5f} (no jitter)",
        f"  fwhm_diffraction_arcsec    {d['fwhm_diffraction_arcsec']:.5f} (no WFE, no jitter)",
        f"  fwhm_worst_arcsec          {d['fwhm_worst_arcsec']:.5f} (worst wavelength)",
        f"  fwhm_band_average_arcsec   {d['fwhm_band_average_arcsec']:.5f} (band PSF)",
        f"  strehl                     {d['strehl']:.4f} (WFE + jitter)",
        f"  strehl_static              {d['strehl_static']:.4f} (WFE only)",
        f"  strehl_extended_marechal   {d['strehl_extended_marechal']:.4f} (cross-check, "
        f"{lo:g} nm)",
    ]
    for p in d.get("plots", []):
        lines.append(f"  wrote {p}")
    return "\n".join(lines)


def _budget(args: argparse.Namespace) -> int:
    from ..optics.budget import jitter_budget

    loaded, tel = _telescope(args)
    budget = jitter_budget(tel, args.allocation_arcsec, statistic=args.statistic)
    data = {"model": loaded.spec.name, "overrides": overrides_json(args),
            "aperture_m": tel.aperture_diameter_m,
            "obscuration": tel.obscuration_ratio, **budget.to_dict()}
    if args.plot:
        from ..optics.plots import plot_budget

        data["plots"] = [str(p) for p in plot_budget(budget, args.plot,
                                                     model_name=loaded.spec.name)]
    return emit(args, data, format_budget)


def format_budget(d: dict) -> str:
    lines = [f"model {d['model']}  jitter budget (D = {d['aperture_m']:g} m, eps = "
             f"{d['obscuration']:.3g}, {d['statistic']} wavelength; GB-FGS-010 allocation "
             f"{d['allocation_arcsec']:g}\" RMS per axis)",
             "  band_nm     limit\"   diffr.\"  static\"  max_jitter\"(FWHM)  FWHM@alloc\"  "
             "max_jitter\"(Strehl)  Strehl@alloc"]
    for b in d["bands"]:
        lo, hi = b["band_nm"]
        lines.append(
            f"  {lo:>4g}-{hi:<4g}  {b['limit_arcsec']:<7.4g}  {b['fwhm_diffraction_arcsec']:.4f}"
            f"   {b['fwhm_static_arcsec']:.4f}   {b['max_jitter_rms_arcsec']:<18.4f} "
            f"{b['fwhm_at_allocation_arcsec']:<12.4f} {b['max_jitter_rms_arcsec_strehl']:<20.4f}"
            f"{b['strehl_at_allocation']:.3f}")
    lines.append(f"  conflicts: {len(d['conflicts'])}")
    for c in d["conflicts"]:
        lines.append(f"  CONFLICT [{c['kind']}] {' x '.join(c['requirements'])}: {c['message']}")
    for p in d.get("plots", []):
        lines.append(f"  wrote {p}")
    return "\n".join(lines)


def _summary(args: argparse.Namespace) -> int:
    from ..optics.summary import telescope_summary

    loaded, tel = _telescope(args)
    data = {"model": loaded.spec.name, "overrides": overrides_json(args),
            **telescope_summary(tel, args.jitter_rms_arcsec)}
    if args.json:
        print_json(data)
        return 0
    qe = data["min_throughput_with_qe"]
    lines = [
        f"model {data['model']}  optics summary",
        f"  field_of_view_deg2         {data['field_of_view_deg2']:.4f} "
        f"({data['pixel_count'] / 1e6:.0f} Mpx at {data['plate_scale_arcsec_per_px']:.4f}\"/px)",
        f"  wavelength_coverage_nm     {data['wavelength_coverage_nm'][0]:.1f}-"
        f"{data['wavelength_coverage_nm'][1]:.1f} (response >= "
        f"{100 * data['coverage_min_relative_response']:g} % of its peak, detector QE "
        f"{'included' if data['coverage_includes_qe'] else 'not tabulated'}; within the tables)",
        f"  min_throughput             {data['min_throughput']:.4f} at "
        f"{data['min_throughput_wavelength_nm']:g} nm (mirrors x filter)",
        "  min_throughput_with_qe     " + (f"{qe:.4f} at "
                                           f"{data['min_throughput_with_qe_wavelength_nm']:g} nm"
                                           if qe is not None else "n/a (no detector_qe table)"),
        f"  elevation sweep (jitter {args.jitter_rms_arcsec:g}\"):",
    ]
    for e in data["elevation_sweep"]:
        lines.append(f"    E {e['elevation_deg']:>4g} deg  {e['band_nm'][0]:g}-{e['band_nm'][1]:g} "
                     f"nm  FWHM {e['fwhm_arcsec']:.4f}\" (limit {e['fwhm_limit_arcsec']:g}\")  "
                     f"Strehl static {e['strehl_static']:.3f}, with jitter "
                     f"{e['strehl_with_jitter']:.3f}")
    lines.append(f"  not covered: {data['not_covered']}")
    lines.append("  assumptions:")
    for a in data["assumptions"]:
        lines.append(f"    {a['id']}: {a['text']} [{a['source']}]")
    print("\n".join(lines))
    return 0
