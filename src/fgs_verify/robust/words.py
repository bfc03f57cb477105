"""The robust verdict in words: which assumptions decide it (for the report and ``run``).

:func:`deciding_line` names the one or two assumptions with the largest total Sobol
indices (:func:`~.sensitivity.deciding_parameters`): of the failure indicator when some
runs of the sensitivity design pass and some fail (what decides the verdict), else of the
metric (what moves the value, while the verdict stays the same over the stated ranges).
"""

from __future__ import annotations

#: Plain names of the assumptions of the shipped models (others are shown by their path).
LABELS = {
    "fsm.natural_frequency_rad_s": "FSM natural frequency",
    "fsm.damping_ratio": "FSM damping ratio",
    "sensors.gyro.arw_deg_per_sqrt_h": "gyro angle random walk",
    "sensors.gyro.bias_instability_deg_per_h": "gyro bias instability",
    "sensors.fsc.latency_s": "FSC latency",
    "sensors.fsc.cameras.*.centroid_noise_arcsec": "FSC centroid noise",
    "sensors.fsc.cameras.*.latency_s": "FSC camera latency",
    "disturbance.lines.0.frequency_hz": "pendulation frequency",
    "disturbance.target_rms_arcsec": "disturbance amplitude",
    "elevation_deg": "elevation",
}


def assumption_label(group: str) -> str:
    """``"FSC latency"`` for ``sensors.fsc.latency_s``; the path when it has no name."""
    return LABELS.get(group, group)


def _named(idx: dict, names: list[str]) -> str:
    parts = []
    for n in names:
        i = idx["names"].index(n)
        lo = max(0.0, idx["total"][i] - idx["total_conf"][i])
        hi = idx["total"][i] + idx["total_conf"][i]
        parts.append(f"{assumption_label(n)} ({n}; total Sobol index {idx['total'][i]:.2f}, "
                     f"{100 * idx['conf_level']:g} % interval [{lo:.2f}, {hi:.2f}])")
    return " and ".join(parts)


def deciding_line(sensitivity: dict | None) -> dict:
    """``{"assumptions": [group, ...], "of": "failure" | "metric" | None, "line": text}``."""
    from .sensitivity import SobolIndices, deciding_parameters

    if sensitivity is None:
        return {"assumptions": [], "of": None,
                "line": "no sensitivity design (sensitivity.base_samples: 0): what drives the "
                        "verdict was not computed"}
    fail, metric = sensitivity["failure"], sensitivity["metric"]

    def top(idx: dict) -> list[str]:
        keys = ("names", "first", "first_conf", "total", "total_conf", "variance",
                "conf_level")
        return deciding_parameters(SobolIndices(*(tuple(idx[k]) if isinstance(idx[k], list)
                                                  else idx[k] for k in keys)))

    n_runs, n_fail = sensitivity["runs"], sensitivity["failing_runs"]
    names = top(fail) if fail["variance"] > 0 else []
    if names:
        return {"assumptions": names, "of": "failure",
                "line": f"The verdict is decided by {_named(fail, names)}: of the "
                        f"{n_runs} sensitivity runs {n_fail} fail, and these assumptions "
                        "explain most of which ones do."}
    names = top(metric)
    state = ("every one fails" if n_fail == n_runs else "none fails")
    if not names:
        return {"assumptions": [], "of": None,
                "line": f"Of the {n_runs} sensitivity runs {state}, and the metric does not "
                        "vary with the stated uncertainties."}
    return {"assumptions": names, "of": "metric",
            "line": f"Of the {n_runs} sensitivity runs {state}: no stated uncertainty flips "
                    f"the verdict; the value is driven by {_named(metric, names)}."}


__all__ = ["LABELS", "assumption_label", "deciding_line"]
