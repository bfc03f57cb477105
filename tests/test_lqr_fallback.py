"""The LQR design's fallback when python-control's balanced DARE solve fails (issue 22: a
robust design point of the shipped GigaBIT model at plain FSM parameters): the unbalanced
solution must verifiably solve the Riccati equation, stabilise the loop and agree with
python-control's gain at a neighbouring point where that one works."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fgs_verify.control import lqr

ROOT = Path(__file__).resolve().parents[1]
FAILING = {("fsm", "natural_frequency_rad_s", "x"): 624.7508795160388,
           ("fsm", "natural_frequency_rad_s", "y"): 686.5305753253447,
           ("fsm", "damping_ratio", "x"): 0.510258705760009,
           ("fsm", "damping_ratio", "y"): 0.8276636276266433}


def _design_inputs(values: dict, monkeypatch) -> tuple[np.ndarray, ...]:
    """(a, b, q, r) the shipped GigaBIT LQR design is asked to solve with ``values`` set."""
    from fgs_verify.sim import api as simapi
    from fgs_verify.sim.scenario import Scenario
    from fgs_verify.spec.overrides import Override, apply_overrides
    from fgs_verify.spec.model import ModelSpec
    from fgs_verify.spec.validation import validate_document
    from fgs_verify.spec.yaml_source import load_yaml

    doc = apply_overrides(load_yaml(ROOT / "models" / "gigabit.yaml"),
                          [Override(k, v, ".".join(k) + f"={v!r}") for k, v in values.items()])
    model = validate_document(doc, ModelSpec)
    got = {}

    def capture(a, b, q, r, *, use_cache=True):
        got.update(a=a, b=b, q=q, r=r)
        raise _Captured

    monkeypatch.setattr(lqr, "dlqr_gain", capture)
    with pytest.raises(_Captured):
        simapi.prepare_scenario(model, Scenario(controller="lqr", sensors="fsc+gyro",
                                                duration_s=20.0), use_cache=False)
    return got["a"], got["b"], got["q"], got["r"]


class _Captured(Exception):
    pass


def _dare_residual(a, b, q, r, k):
    import scipy.linalg
    p = scipy.linalg.solve_discrete_are(a, b, q, r, balanced=False)
    return a.T @ p @ a - p - a.T @ p @ b @ k + q, p


def test_the_fallback_solves_the_riccati_equation_where_python_control_fails(monkeypatch):
    import control as ct

    a, b, q, r = _design_inputs(FAILING, monkeypatch)
    monkeypatch.undo()
    try:
        ct.dlqr(a, b, q, r)
        balanced_failed = False
    except (ValueError, ArithmeticError, np.linalg.LinAlgError):
        balanced_failed = True
    k = lqr.dlqr_gain(a, b, q, r, use_cache=False)      # no BuildError
    res, p = _dare_residual(a, b, q, r, k)
    assert np.abs(res).max() <= lqr.DARE_RESIDUAL_TOL * np.abs(p).max()
    assert np.abs(np.linalg.eigvals(a - b @ k)).max() < 1.0
    # a neighbour python-control solves: the gains are continuous in the plant
    near = {key: v * (1 + 1e-6) for key, v in FAILING.items()}
    a2, b2, q2, r2 = _design_inputs(near, monkeypatch)
    k_ct = np.asarray(ct.dlqr(a2, b2, q2, r2)[0])
    np.testing.assert_allclose(k, k_ct, rtol=1e-4, atol=1e-5 * np.abs(k_ct).max())
    if not balanced_failed:
        pytest.skip("python-control's balanced solve no longer fails here; the fallback "
                    "was checked directly")


def test_the_fallback_equals_python_control_where_both_work(monkeypatch):
    import control as ct

    a, b, q, r = _design_inputs({key: round(v, 2) for key, v in FAILING.items()}, monkeypatch)
    k = lqr.unbalanced_dlqr_gain(a, b, q, r)
    np.testing.assert_allclose(k, np.asarray(ct.dlqr(a, b, q, r)[0]), rtol=1e-6,
                               atol=1e-12 * np.abs(k).max())


def test_a_fallback_that_does_not_stabilise_is_refused():
    # an unstabilisable pair: an unstable mode that the input cannot reach
    a = np.diag([1.5, 0.5])
    b = np.array([[0.0], [1.0]])
    assert lqr.unbalanced_dlqr_gain(a, b, np.eye(2), np.eye(1)) is None
