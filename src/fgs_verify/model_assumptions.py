"""The modelling choices and Phase-A assumptions a model file carries, for the report.

Where the paper is ambiguous or inconsistent (domain-notes §10) each reading is a named
setting in the model YAML; :func:`model_choices` lists the setting, the value in force and
the alternative, so the verification report can state the assumptions behind each verdict.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from .spec.model import ModelSpec


@dataclass(frozen=True)
class ModelChoice:
    """One named reading of an ambiguous point: the YAML setting, its value, the alternative."""

    setting: str
    value: str
    alternatives: str
    issue: str

    def as_dict(self) -> dict[str, str]:
        return asdict(self)


def model_choices(spec: ModelSpec) -> list[ModelChoice]:
    """Every named reading the model resolves, in the order of the model file (a section a
    model was built without, e.g. in a test, contributes nothing)."""
    out: list[ModelChoice] = []
    fsm, los = spec.fsm, spec.los
    scale = fsm.natural_frequency_scale
    out.append(ModelChoice(
        "fsm.natural_frequency_scale", f"{scale.direction} {scale.factor:g}",
        "multiply (paper's literal x1.5, faster) | divide (the 'slower response' the same "
        "sentence claims)", "the paper scales omega by 1.5 and calls the result slower"))
    out.append(ModelChoice(
        "fsm.range_reading", f"{fsm.range_reading} (±{fsm.command_limit_mrad:g} mrad)",
        "plus_minus (Table: ±2 mrad) | total_throw (text: '2 mrad throw', ±1 mrad)",
        "FSM range: Table vs text"))
    out.append(ModelChoice(
        "los.plate_scale.reading", los.plate_scale.reading,
        "paper_table (13141/0.337915 = 38 888 \"/m, f_eff 5.304 m) | focal_length "
        f"({los.plate_scale.focal_length_m:g} m)",
        "the paper's two forms of J imply f = 5.304 m, the collaboration uses 5.5 m"))
    dist = getattr(spec, "disturbance", None)
    if dist is not None:
        out.append(ModelChoice(
            "disturbance.rms_normalisation", dist.rms_normalisation,
            "expected (0.2\"/0.4\" in expectation; seeds scatter) | exact (every realisation "
            "rescaled)", "how the paper's single 300 s input jitter level carries to Monte Carlo"))
        out.append(ModelChoice(
            "disturbance.focal_plane_axes", dist.focal_plane_axes,
            "x_el_y_xel (y = cross-elevation, 'aligned with yaw') | x_xel_y_el",
            "which focal-plane axis carries the yaw pendulation"))
        out.extend(_varied_disturbance_choices(dist))
    control = getattr(spec, "control", None)
    if control is not None:
        out.append(ModelChoice(
            "control.p.law", control.p.law,
            "accumulate (integrates the residual seen downstream of the FSM) | direct "
            "(phi = K e literally, leaves 1/(1+K) of the jitter)",
            "the paper's P law on a residual measurement"))
        out.append(ModelChoice(
            "control.estimator.gyro_weighting", control.estimator.gyro_weighting,
            "exact (gyro noise over the frame delay with its cross-covariance) | inflate "
            "(R~ = sigma^2 + N^2 dt, the literal reading)",
            "Romualdez's pseudo-measurement weighting (thesis not available)"))
    tel = getattr(spec, "telescope", None)
    if tel is not None:
        out.append(ModelChoice(
            "telescope.central_obscuration.reading",
            f"{tel.central_obscuration.reading} (eps = {tel.obscuration_ratio:.3f})",
            "linear (d/D) | area (fraction of the pupil area)",
            "GigaBIT's obscuration is not given; the collaboration quotes 0.3 unqualified"))
    return out


def _varied_disturbance_choices(dist) -> list[ModelChoice]:
    """The readings behind the disturbance scenario set (issue 22), when the model has one."""
    if not dist.extra_lines and not dist.transients and dist.amplitude_scale == 1.0:
        return []
    entries = [*dist.extra_lines, *dist.transients]
    active = [e.name for e in entries if e.active]
    out = [ModelChoice(
        "disturbance.extra_lines / transients",
        f"{len(active)} of {len(entries)} active ({', '.join(active) or 'none'}): A-DIST-01",
        "absent | present at amplitude 0 (the same bits and run keys as absent; a robust "
        "case's uncertainty moves the amplitude) | active",
        "a varied disturbance needs a nominal 'absent' value that a distribution can move"),
        ModelChoice(
        "disturbance.amplitude_scale, extra_lines[].rms_arcsec",
        f"scale {dist.amplitude_scale:g}; extra lines in absolute arcsec: A-DIST-02",
        "extra line outside the calibration (adds power) | inside it (would take power from "
        "the modelled lines at a fixed target); scale on the target std of both axes",
        "'an extra line' and 'twice as strong' against a spectrum calibrated to 0.2\"/0.4\"")]
    if dist.transients:
        out.append(ModelChoice(
            "disturbance.transients[].kind", ", ".join(sorted({t.kind for t in
                                                               dist.transients})) +
            ": A-DIST-03",
            "pendulation_kick (damped sinusoid at the kicked line's f, tau = Q/(pi f) unless "
            "decay_s) | gust (1-cosine displacement pulse of duration_s)",
            "the paper names no transient; issue 22 asks for a gust / pendulation kick"))
    return out


def model_assumptions(spec: ModelSpec) -> list[dict[str, str]]:
    """The telescope section's Phase-A assumptions (id, text, source)."""
    tel = getattr(spec, "telescope", None)
    return [a.model_dump() for a in tel.assumptions] if tel is not None else []


def model_record(spec: ModelSpec) -> dict:
    """JSON-ready summary of a model's readings, assumptions and warnings."""
    from .control.lqr import SIGN_NOTE

    warnings = [SIGN_NOTE]
    scale = spec.fsm.natural_frequency_scale
    if scale.factor != 1.0:
        warnings.append(
            f"FSM natural frequency scaled ({scale.direction} {scale.factor:g}); the paper's "
            "'x1.5 ... slightly slower' contradicts itself")
    return {"name": spec.name,
            "choices": [c.as_dict() for c in model_choices(spec)],
            "assumptions": model_assumptions(spec),
            "warnings": warnings}
