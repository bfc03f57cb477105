"""Robust verification's numerical parts against closed forms and brute force (issue 22):
distributions (scipy.stats as the oracle), designs, Sobol indices (Ishigami), the worst-case
search (a known minimum), the probability of compliance (a brute-force sweep), and the
model's ``uncertainty:`` section (located errors, nominal runs untouched)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from scipy import stats

from fgs_verify.campaign.fingerprint import digest, model_simulation_content
from fgs_verify.errors import SpecError
from fgs_verify.robust.compliance import compliance
from fgs_verify.robust.design import ParameterSpace, unit_design
from fgs_verify.robust.sensitivity import (deciding_parameters, saltelli_design,
                                           sobol_indices)
from fgs_verify.robust.worst_case import worst_case
from fgs_verify.spec import load_model
from fgs_verify.spec.overrides import apply_overrides
from fgs_verify.spec.uncertainty import UncertainParameter
from fgs_verify.spec.validation import validate_document
from fgs_verify.spec.model import ModelSpec

U = np.array([1e-6, 0.01, 0.2, 0.5, 0.77, 0.99, 1 - 1e-6])


def _param(**dist) -> UncertainParameter:
    return UncertainParameter(path="fsm.damping_ratio.x", source="test", **dist)


@pytest.mark.parametrize("dist, oracle", [
    ({"normal": {"sd": 0.5}}, lambda u: stats.norm.ppf(u, loc=2.0, scale=0.5)),
    ({"normal": {"sd_relative": 0.1}}, lambda u: stats.norm.ppf(u, loc=2.0, scale=0.2)),
    ({"normal": {"sd": 0.5, "min": 1.5, "max": 3.0}},
     lambda u: stats.truncnorm.ppf(u, -1.0, 2.0, loc=2.0, scale=0.5)),
    ({"uniform": {"min": 1.0, "max": 4.0}}, lambda u: stats.uniform.ppf(u, 1.0, 3.0)),
    ({"uniform": {"relative": 0.25}}, lambda u: stats.uniform.ppf(u, 1.5, 1.0)),
    ({"log_normal": {"sd_factor": 1.5}},
     lambda u: stats.lognorm.ppf(u, s=math.log(1.5), scale=2.0)),
    ({"identified": {"interval": [1.8, 2.4], "level": 0.95}},
     lambda u: stats.norm.ppf(u, loc=2.1, scale=0.3 / stats.norm.ppf(0.975))),
])
def test_each_distribution_is_its_inverse_cdf(dist, oracle):
    p = _param(**dist)
    got = np.array([p.value_at(float(u), 2.0) for u in U])
    np.testing.assert_allclose(got, oracle(U), rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("dist", [{"normal": {"sd": 0.0}}, {"normal": {"sd_relative": 0.0}},
                                  {"log_normal": {"sd_factor": 1.0}},
                                  {"uniform": {"relative": 0.0}},
                                  {"identified": {"interval": [0.7, 0.7]}}])
def test_a_zero_width_distribution_gives_the_nominal_value_exactly(dist):
    p = _param(**dist)
    assert p.is_degenerate(0.7)
    assert all(p.value_at(float(u), 0.7) == 0.7 for u in U)


@pytest.mark.parametrize("kind", ["sobol", "lhs"])
def test_designs_fill_the_open_cube_reproducibly(kind):
    u = unit_design(kind, 64, 3, seed=7)
    assert u.shape == (64, 3) and np.all((u > 0) & (u < 1))
    np.testing.assert_array_equal(u, unit_design(kind, 64, 3, seed=7))
    assert not np.array_equal(u, unit_design(kind, 64, 3, seed=8))
    # one point per 1/64 stratum of every coordinate (LHS by construction, Sobol at 2^k)
    for j in range(3):
        assert sorted(np.floor(u[:, j] * 64).astype(int)) == list(range(64))


def _ishigami(x: np.ndarray, a: float = 7.0, b: float = 0.1) -> np.ndarray:
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


def test_sobol_indices_of_the_ishigami_function_match_the_closed_form():
    """S1 = 0.3139, 0.4424, 0; ST = 0.5576, 0.4424, 0.2437 (a = 7, b = 0.1)."""
    u = saltelli_design(3, 1024, seed=3)
    y = _ishigami(-math.pi + 2 * math.pi * u)
    ind = sobol_indices(y, ["x1", "x2", "x3"], seed=3, num_resamples=300)
    for got, conf, want in zip(ind.first, ind.first_conf, (0.3139, 0.4424, 0.0), strict=True):
        assert abs(got - want) <= max(conf, 0.01), (got, conf, want)
    for got, conf, want in zip(ind.total, ind.total_conf, (0.5576, 0.4424, 0.2437),
                               strict=True):
        assert abs(got - want) <= max(conf, 0.01), (got, conf, want)
    assert ind.ranking() == ["x1", "x2", "x3"]
    assert deciding_parameters(ind) == ["x1", "x2"]


def test_an_output_without_variance_has_no_indices():
    ind = sobol_indices(np.ones(8 * 5), ["a", "b", "c"], seed=1)
    assert ind.variance == 0.0 and ind.total == (0.0, 0.0, 0.0)
    assert deciding_parameters(ind) == []
    with pytest.raises(ValueError, match="multiple of d"):
        sobol_indices(np.ones(11), ["a", "b", "c"], seed=1)


def test_the_worst_case_search_finds_the_analytic_worst_point():
    """A margin with a shallow local minimum at (0.8, 0.2) and the global one, -0.10, at
    (0.3, 0.75); the design's worst points start near the local one."""
    def margin(u):
        g = (u[0] - 0.3) ** 2 + 2 * (u[1] - 0.75) ** 2 - 0.10
        local = 0.5 * ((u[0] - 0.8) ** 2 + (u[1] - 0.2) ** 2) - 0.04
        return min(g, local)

    start = unit_design("sobol", 16, 2, seed=1)
    m0 = np.array([margin(x) for x in start])
    wc = worst_case(margin, 2, budget=400, start=start, start_margins=m0, seed=2)
    assert wc.evaluations <= 400
    assert wc.margin == pytest.approx(-0.10, abs=2e-4)
    np.testing.assert_allclose(wc.u, (0.3, 0.75), atol=0.02)


def test_compliance_of_a_one_parameter_case_agrees_with_a_brute_force_sweep():
    """Unit meets the bound when x + noise < 1.0, x ~ N(0.6, 0.2), noise ~ N(0, 0.15):
    brute force P = ∫ Φ((1 - x)/0.15) φ(x) dx on a fine grid; the robust estimate from
    400 samples (each with its own seed) must bracket it with its one-sided bounds."""
    p = UncertainParameter(path="fsm.damping_ratio.x", normal={"sd": 0.2}, source="t")
    x_grid = np.linspace(0.6 - 8 * 0.2, 0.6 + 8 * 0.2, 20001)
    w = stats.norm.pdf(x_grid, 0.6, 0.2)
    brute = float(np.trapezoid(stats.norm.cdf((1.0 - x_grid) / 0.15) * w, x_grid))
    u = unit_design("lhs", 400, 1, seed=11)
    xs = np.array([p.value_at(float(v), 0.6) for v in u[:, 0]])
    noise = np.array([np.random.default_rng(1000 + i).normal(0.0, 0.15) for i in range(400)])
    c = compliance(xs + noise < 1.0, probability=0.9, confidence=0.95)
    assert c.n == 400 and c.verdict.fraction_lower <= brute <= c.verdict.fraction_upper
    assert abs(c.k / c.n - brute) < 0.05


# --- the model's uncertainty section ------------------------------------------------------

def test_the_shipped_uncertainty_section_maps_to_overrides_that_validate(repo_root):
    model = load_model("gigabit", repo_root)
    space = ParameterSpace.of(model.spec)
    assert "sensors.gyro.arw_deg_per_sqrt_h" in space.names and space.dimension >= 8
    values = space.values(unit_design("sobol", 4, space.dimension, seed=5))
    doc = apply_overrides(model.document, space.overrides(values[1]))
    spec = validate_document(doc, ModelSpec)
    assert spec.sensors.gyro.arw_deg_per_sqrt_h == pytest.approx(values[1][4])


def test_nominal_overrides_leave_the_run_content_unchanged_bit_for_bit(repo_root):
    model = load_model("gigabit", repo_root)
    space = ParameterSpace.of(model.spec)
    spec = validate_document(apply_overrides(model.document, space.overrides(
        np.array(space.nominal))), ModelSpec)
    assert digest(model_simulation_content(spec)) == digest(model_simulation_content(model))
    # the uncertainty section itself is not part of a nominal run's content
    assert "uncertainty" not in model_simulation_content(model)


BAD_UNCERTAINTY = [
    ("fsm.dampin_ratio.x", "normal: {sd: 0.1}", "did you mean 'damping_ratio'"),
    ("control.default_controller", "normal: {sd: 0.1}", "not a number"),
    ("fsm.damping_ratio.x", "normal: {sd: 0.1}\n      uniform: {min: 0, max: 1}",
     "exactly one distribution"),
    ("fsm.damping_ratio.x", "normal: {sd: -0.1}", "must be within [0, 1e12]"),
    ("fsm.damping_ratio.x", "uniform: {min: 2, max: 1}", "empty range"),
    ("sensors.fsc.cameras.5.centroid_noise_arcsec", "normal: {sd: 0.1}", "has no value"),
]


@pytest.mark.parametrize("path, dist, needle", BAD_UNCERTAINTY)
def test_bad_uncertainty_entries_are_located(tmp_path, gigabit_path, path, dist, needle):
    text = gigabit_path.read_text(encoding="utf-8")
    start = text.index("\nuncertainty:\n")
    bad = text[:start] + (f"\nuncertainty:\n  parameters:\n    - path: {path}\n      {dist}\n"
                          "      source: test\n")
    f = tmp_path / "bad.yaml"
    f.write_text(bad, encoding="utf-8")
    with pytest.raises(SpecError) as info:
        load_model(str(f))
    msgs = [i.format() for i in info.value.issues]
    assert any(re.match(rf"{re.escape(str(f))}:\d+:\d+: error: .*{re.escape(needle)}", m)
               for m in msgs), msgs
