"""'Sensitive to', computed: one-at-a-time one-sigma steps of the uncertain parameters.

Oracles: a parameter the loop cannot read (the gyro's noise with FSC-only sensors) has
sensitivity exactly 0; the value equals an independent finite difference through the
loader's ``--set`` and ``simulate_scenario``; the one-seed ranking of two parameters is the
ranking of a several-seed finite difference; the runs are cached by run key.
"""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from fgs_verify.campaign.cache import ResultCache
from fgs_verify.credibility.sensitivity import (
    Q_HI,
    Q_LO,
    SEED,
    SENSITIVE_RELATIVE_CHANGE,
    model_sensitivity,
    reference_scenario,
)
from fgs_verify.credibility.table import _pedigree_factor
from fgs_verify.sim.api import simulate_scenario
from fgs_verify.spec import load_model
from fgs_verify.spec.overrides import parse_set

UNCERTAINTY = {"parameters": [
    {"path": "sensors.gyro.arw_deg_per_sqrt_h", "log_normal": {"sd_factor": 1.5},
     "source": "test"},
    {"path": "sensors.fsc.cameras.0.centroid_noise_arcsec", "log_normal": {"sd_factor": 1.5},
     "source": "test"},
]}


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    """SuperBIT with a two-parameter uncertainty section (a model file of its own)."""
    src = load_model("superbit")
    data = dict(src.document.data)
    data["uncertainty"] = UNCERTAINTY
    p = tmp_path_factory.mktemp("sens") / "sb.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    return load_model(p)


def _case(sensors: str, duration_s: float = 40.0) -> dict:
    return {"seeds": [0], "scenario": {"controller": "lqr", "sensors": sensors,
                                       "duration_s": duration_s}}


def test_a_parameter_the_loop_cannot_read_has_zero_sensitivity(model):
    sens = model_sensitivity(model, reference_scenario(_case("fsc"), model.spec))
    by = {r["path"]: r for r in sens["parameters"]}
    assert by["sensors.gyro.arw_deg_per_sqrt_h"]["sensitivity"] == 0.0
    assert not by["sensors.gyro.arw_deg_per_sqrt_h"]["sensitive"]
    assert by["sensors.fsc.cameras.0.centroid_noise_arcsec"]["sensitivity"] > 0.0
    fused = model_sensitivity(model, reference_scenario(_case("fsc+gyro"), model.spec))
    arw = {r["path"]: r for r in fused["parameters"]}["sensors.gyro.arw_deg_per_sqrt_h"]
    assert arw["sensitivity"] >= SENSITIVE_RELATIVE_CHANGE and arw["sensitive"]


def test_the_sensitivity_is_the_finite_difference_of_independent_runs(model):
    sc = reference_scenario(_case("fsc+gyro"), model.spec)
    sens = model_sensitivity(model, sc)
    p = model.spec.uncertainty.parameters[1]
    nominal = model.spec.sensors.fsc.cameras[0].centroid_noise_arcsec
    step = 0.5 * (p.value_at(Q_HI, nominal) - p.value_at(Q_LO, nominal))
    # log-normal with factor 1.5: (1.5 - 1/1.5) / 2 of the nominal
    assert step == pytest.approx(nominal * (1.5 - 1 / 1.5) / 2, rel=1e-12)
    stepped = load_model(model.path, overrides=[parse_set(f"{p.path}={nominal + step!r}")])
    kw = dict(controller=sc.controller, sensors=sc.sensors, duration_s=sc.duration_s,
              seed=SEED, store_signals=False)
    a = simulate_scenario(model, **kw).metrics
    b = simulate_scenario(stepped, **kw).metrics
    expect = max(abs(b[f"residual_std_mas_{x}"] - a[f"residual_std_mas_{x}"])
                 / a[f"residual_std_mas_{x}"] for x in "xy")
    got = {r["path"]: r for r in sens["parameters"]}[p.path]
    assert got["step"] == pytest.approx(step, rel=1e-12)
    assert got["sensitivity"] == pytest.approx(expect, rel=1e-12)


def test_the_one_seed_ranking_is_the_several_seed_ranking(model):
    sc = reference_scenario(_case("fsc+gyro"), model.spec)
    sens = model_sensitivity(model, sc)
    one = [r["path"] for r in sens["parameters"]]              # most sensitive first
    means = {}
    for p in model.spec.uncertainty.parameters:
        nominal = float(eval(f"model.spec.{p.path.replace('.0.', '[0].')}"))
        step = 0.5 * (p.value_at(Q_HI, nominal) - p.value_at(Q_LO, nominal))
        stepped = load_model(model.path, overrides=[parse_set(f"{p.path}={nominal + step!r}")])
        rel = []
        for seed in (11, 12, 13):
            kw = dict(controller=sc.controller, sensors=sc.sensors, duration_s=sc.duration_s,
                      seed=seed, store_signals=False)
            a = simulate_scenario(model, **kw).metrics
            b = simulate_scenario(stepped, **kw).metrics
            rel.append(max(abs(b[f"residual_std_mas_{x}"] - a[f"residual_std_mas_{x}"])
                           / a[f"residual_std_mas_{x}"] for x in "xy"))
        means[p.path] = float(np.mean(rel))
    assert one == sorted(means, key=lambda k: -means[k])


def test_the_runs_are_cached_by_run_key(model, tmp_path):
    sc = reference_scenario(_case("fsc"), model.spec)
    cache = ResultCache(tmp_path / "cache")
    first = model_sensitivity(model, sc, cache=cache)
    assert cache.info().entries == 1 + len(UNCERTAINTY["parameters"])
    assert model_sensitivity(model, sc, cache=cache) == first
    assert cache.info().entries == 1 + len(UNCERTAINTY["parameters"])


def test_the_reference_scenario_caps_the_window_and_skips_optics(model):
    settle = model.spec.control.settle_s
    sc = reference_scenario(_case("fsc", duration_s=1000.0), model.spec)
    assert sc.duration_s == settle + 100.0
    assert reference_scenario({"seeds": [], "scenario": {}}, model.spec) is None


def _m(name, sens=None, sections=("fsm",), **counts):
    base = dict.fromkeys(("paper", "datasheet", "assumption", "identified",
                          "identified_synthetic"), 0)
    base.update(counts)
    out = {"name": name, "sections": list(sections), "parameters": {**base,
                                                                  "total": sum(base.values())}}
    if sens is not None:
        out["sensitive_parameters"] = {**sens, "total": sum(sens.values()), "assessed": 12}
        out["sensitivity_scenario"] = "s"
    return out


def test_the_pedigree_factor_counts_the_sensitive_parameters_once():
    sens = {"paper": 0, "datasheet": 1, "assumption": 1, "identified": 0,
            "identified_synthetic": 0}
    f = _pedigree_factor([_m("g", sens, assumption=90), _m("g", sens, assumption=90)])
    assert f["score"] == 2                          # 1 good of 2 sensitive, counted once
    assert "sensitive to 2 of 12" in f["reason"] and "90" not in f["reason"]
    ident = {**sens, "assumption": 0, "identified": 1}
    assert _pedigree_factor([_m("g", ident)])["score"] == 4
    g = _pedigree_factor([_m("g", None, assumption=3, paper=1)])
    assert g["score"] == 1 and "no uncertainty section" in g["reason"]
