"""Derived figures of a model file, as printed by ``fgs-verify model show``."""

from __future__ import annotations

import numpy as np

from .model_assumptions import model_choices, model_record
from .optics.los import build_los_model
from .plant.fsm import build_fsm
from .plant.step_response import step_figures
from .spec.loader import LoadedModel


def model_warnings(loaded: LoadedModel) -> list[str]:
    """Traceability warnings about paper inconsistencies the model's settings resolve."""
    return model_record(loaded.spec)["warnings"]


def summarize_model(loaded: LoadedModel) -> dict:
    """Jacobian (m/rad, arcsec/rad), step figures, bandwidth and nonlinearity of a model."""
    spec = loaded.spec
    los = build_los_model(spec.los)
    jac_m = los.jacobian_m_per_rad()
    jac_as = los.jacobian_arcsec_per_rad()
    fsm = build_fsm(spec.fsm, (float(jac_as[0, 0]), float(jac_as[1, 1])))
    fig_x = step_figures(fsm, 0)
    nl = los.nonlinearity(fsm.command_limit_rad)
    return {
        "name": spec.name,
        "path": loaded.path,
        "los_jacobian_m_per_rad": jac_m.tolist(),
        "los_jacobian_arcsec_per_rad": jac_as.tolist(),
        "plate_scale_arcsec_per_m": los.plate_scale_arcsec_per_m,
        "plate_scale_reading": spec.los.plate_scale.reading,
        "natural_frequency_rad_s": list(fsm.omega_rad_s),
        "command_limit_mrad": spec.fsm.command_limit_mrad,
        "range_reading": spec.fsm.range_reading,
        "settling_time_ms": {"2%": fig_x.settling_time_2pct_s * 1e3,
                             "5%": fig_x.settling_time_5pct_s * 1e3},
        "overshoot_pct": fig_x.overshoot_pct,
        "rise_time_ms": fig_x.rise_time_s * 1e3,
        "peak_time_ms": fig_x.peak_time_s * 1e3,
        "bandwidth_hz": fig_x.bandwidth_hz,
        "nonlinearity_max_um": nl.max_um,
        "nonlinearity_axis_um": {"x": nl.max_axis_um[0], "y": nl.max_axis_um[1]},
        "nonlinearity_full_scale_fraction": {"x": nl.full_scale_fraction[0],
                                             "y": nl.full_scale_fraction[1]},
        "nonlinearity_at_rad": list(nl.at_rad),
        "jacobian_offdiag_max_m_per_rad": float(np.max(np.abs(jac_m - np.diag(np.diag(jac_m))))),
        "warnings": model_warnings(loaded),
        "choices": [c.as_dict() for c in model_choices(spec)],
    }
