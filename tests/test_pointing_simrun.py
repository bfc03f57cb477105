"""Indices of a simulated run: the kernel's exposure statistics as a fast path."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fgs_verify.pointing.indices import evaluate_index
from fgs_verify.pointing.series import from_result
from fgs_verify.pointing.simrun import sim_index_values
from fgs_verify.pointing.windows import PointingError, WindowSpec
from fgs_verify.sim.api import simulate_scenario
from fgs_verify.spec import load_model

ROOT = Path(__file__).resolve().parents[1]
KW = dict(controller="lqr", sensors="fsc+gyro", duration_s=20.0, settle_s=5.0, seed=2)


@pytest.fixture(scope="module")
def runs():
    model = load_model(ROOT / "models" / "superbit.yaml")
    return (simulate_scenario(model, store_signals=True, **KW),
            simulate_scenario(model, store_signals=False, **KW))


@pytest.mark.parametrize("index", ["RPE", "MPE"])
def test_exposure_window_fast_path_equals_the_computed_windows(runs, index):
    full, bare = runs
    spec = WindowSpec(15.0)                      # the exposure: [5, 20] s
    series = from_result(full)
    ref = evaluate_index(index, series.e_arcsec, series.rate_hz, spec)
    for r in (full, bare):                       # bare: no signals stored at all
        got = sim_index_values(r, index, spec)
        assert got.n_windows == 1 and got.start_s[0] == 5.0
        for axis in ("x", "y", "radial", "both-max"):
            np.testing.assert_allclose(got.values[axis], ref.values[axis], rtol=1e-9)


def test_other_windows_need_the_signals(runs):
    full, bare = runs
    iv = sim_index_values(full, "RPE", WindowSpec(5.0, "sliding", 1.0), axes=("both-max",))
    assert iv.n_windows == 11 and iv.start_s[0] == 5.0 and iv.start_s[-1] == 15.0
    with pytest.raises(PointingError, match="store_signals"):
        sim_index_values(bare, "RPE", WindowSpec(5.0))
    with pytest.raises(PointingError, match="store_signals"):
        sim_index_values(bare, "RKE", WindowSpec(15.0))      # no fast path for knowledge


def test_knowledge_index_uses_estimate_minus_residual(runs):
    full, _ = runs
    k0 = 5000
    est = np.asarray(full.signals["estimate_arcsec"].values)[k0:]
    res = np.asarray(full.signals["residual_arcsec"].values)[k0:]
    iv = sim_index_values(full, "AKE", None, axes=("x",))
    np.testing.assert_array_equal(iv.values["x"], np.abs(est - res)[:, 0])
