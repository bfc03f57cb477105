"""The PSD cross-check of a statistical RPE case can disagree with its Monte Carlo (issue 22).

Its spectrum comes from runs with fresh seeds (not the Monte Carlo's) and from Welch
segments shorter than the run. Oracles: scipy.signal.welch (the numpy Welch), the closed
form of white noise's windowed variance, Parseval (why a segment spanning the run cannot
disagree), and a mock simulator whose Monte Carlo and PSD runs differ on purpose.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fgs_verify.api import load_project, run_verification
from fgs_verify.pointing.psd import (cross_check, expected_windowed_variance, segment_samples,
                                     segments_psd, welch_psd)
from fgs_verify.pointing.windows import WindowSpec, window_moments
from fgs_verify.verify.statistical import PSD_RUNS, PSD_SEED_OFFSET, psd_seeds

from test_verify_statistical import pointing_case, pointing_requirement
from verify_builders import empty_project, write

RATE = 20.0            # Hz: small series, the same sums
WINDOW_S = 310.0


@settings(max_examples=10, deadline=None)
@given(st.integers(64, 4000), st.integers(8, 64), st.integers(0, 2**31 - 1))
def test_segments_psd_equals_scipy_welch(n, nperseg, seed):
    from scipy.signal import welch

    a = np.random.default_rng(seed).normal(size=(n, 2)).cumsum(axis=0)
    nperseg = min(nperseg, n)
    f_ref, s_ref = welch(a, fs=RATE, nperseg=nperseg, axis=0, detrend="constant",
                         scaling="density")
    f, s = segments_psd(a, RATE, nperseg)
    assert np.array_equal(f, f_ref)
    assert np.allclose(s, s_ref, rtol=1e-10, atol=1e-12 * float(np.max(s_ref)))


def test_the_segment_is_always_shorter_than_the_run():
    assert segment_samples(310_001, 1000.0, 310.0) == 77_500          # a quarter of the run
    assert segment_samples(310_001, 1000.0, 5.0) == 8 * 5_001         # 8 windows fit
    for n in (40, 1000, 310_001):
        assert segment_samples(n, 1000.0, 1e6) < n


def test_psd_seeds_are_fresh_and_deterministic():
    mc = list(range(1000, 1045))
    got = psd_seeds(1000, mc)
    assert got == [1000 + PSD_SEED_OFFSET, 1001 + PSD_SEED_OFFSET] and len(got) == PSD_RUNS
    taken = [*mc, 1000 + PSD_SEED_OFFSET]
    assert psd_seeds(1000, taken) == [1001 + PSD_SEED_OFFSET, 1002 + PSD_SEED_OFFSET]
    assert not set(psd_seeds(1000, taken)) & set(taken)


def _runs(kind: str, seeds, n: int) -> list[np.ndarray]:
    out = []
    for s in seeds:
        w = np.random.default_rng(s).normal(size=(n, 2))
        out.append(w.cumsum(axis=0) * 0.05 if kind == "walk" else w)
    return out


def _psd_path(runs):
    n = runs[0].shape[0]
    f, s = welch_psd(runs, RATE, nperseg=segment_samples(n, RATE, WINDOW_S))
    return f, s


def test_stationary_white_noise_agrees_with_its_closed_form_and_the_monte_carlo():
    n = round(WINDOW_S * RATE) + 1                     # one window = the whole run
    mc = _runs("white", range(40), n)
    std = [window_moments(r, RATE, WindowSpec(WINDOW_S)).std for r in mc]
    f, s = _psd_path(_runs("white", range(10**6, 10**6 + 8), n))   # 8 fresh runs: ~0.7 % sd
    closed = 1.0 - 1.0 / n                             # E[population var] of unit white noise
    pred = expected_windowed_variance(f, s, n / RATE, periodogram=True)
    np.testing.assert_allclose(pred, closed, rtol=0.03)
    check = cross_check(std, f, s, WINDOW_S, rate_hz=RATE)
    assert not check["warning"]
    for ax in ("x", "y"):
        assert check["axes"][ax]["ratio"] == pytest.approx(1.0, abs=0.05)
        assert check["axes"][ax]["monte_carlo"] ** 2 == pytest.approx(closed, rel=0.03)


def test_a_random_walk_makes_the_short_segment_psd_disagree():
    """Non-stationary: a random walk's 310 s windowed variance grows with the window; the
    quarter-run segments see about a quarter of it."""
    n = round(WINDOW_S * RATE) + 1
    mc = _runs("walk", range(40), n)
    std = [window_moments(r, RATE, WindowSpec(WINDOW_S)).std for r in mc]
    f, s = _psd_path(_runs("walk", range(10**6, 10**6 + PSD_RUNS), n))
    check = cross_check(std, f, s, WINDOW_S, rate_hz=RATE)
    assert check["warning"] and check["axes"]["radial"]["ratio"] > 1.5


def test_a_segment_spanning_the_run_only_restates_that_runs_variance():
    """The old reading (the first Monte Carlo run's own one-segment PSD): Parseval, up to
    the Hann taper, so it follows whatever that run holds and cannot disagree with it."""
    n = round(WINDOW_S * RATE) + 1
    for scale in (1.0, 3.0):
        run = _runs("white", [5], n)[0] * scale
        std = window_moments(run, RATE, WindowSpec(WINDOW_S)).std
        f1, s1 = welch_psd([run], RATE, nperseg=n)
        old = cross_check(std, f1, s1, WINDOW_S, rate_hz=RATE)
        assert old["axes"]["radial"]["ratio"] == pytest.approx(1.0, abs=0.03)


# --- through the runner: the PSD runs are other runs -----------------------------------------

@dataclass(frozen=True)
class _Signal:
    values: np.ndarray
    unit: str = "arcsec"


@dataclass(frozen=True)
class _Result:
    metrics: dict
    base_rate_hz: float
    settle_s: float
    time_s: np.ndarray
    signals: dict = field(default_factory=dict)
    model: str = "mock"
    controller: str = "lqr"
    sensors: str = "fsc+gyro"
    seed: int = 0


class SeriesSimulator:
    """A residual series per seed: white noise of ``sd(seed)`` arcsec, plus a random walk
    when ``walk(seed)``; the kernel's exposure metrics are its own statistics."""

    def __init__(self, sd=lambda seed: 0.02, walk=lambda seed: False):
        self.sd, self.walk = sd, walk
        self.seeds: list[tuple[int, bool]] = []

    def executor(self):
        from fgs_verify.campaign.mock import MockExecutor

        return MockExecutor(self, name="series")

    def __call__(self, model, scenario, seed, store_signals):
        self.seeds.append((seed, store_signals))
        rate = 50.0
        n = round(scenario.duration_s * rate) + 1
        g = np.random.default_rng(seed)
        e = g.normal(0.0, self.sd(seed), size=(n, 2))
        if self.walk(seed):
            e += g.normal(0.0, 0.01, size=(n, 2)).cumsum(axis=0)
        k0 = int(np.ceil(scenario.settle_s * rate - 1e-9))
        std = e[k0:].std(axis=0) * 1000.0
        m = {"residual_std_mas_x": std[0], "residual_std_mas_y": std[1],
             "residual_mean_mas_x": 0.0, "residual_mean_mas_y": 0.0,
             "exposure_window_s": scenario.duration_s - scenario.settle_s}
        t = np.arange(n) / rate
        sig = {"residual_arcsec": _Signal(e)} if store_signals else {}
        return _Result(m, rate, scenario.settle_s, t if store_signals else np.zeros(0), sig,
                       seed=seed)


def _project(tmp_path):
    proj = empty_project(tmp_path / "proj")
    write(proj / "requirements" / "GB-FGS-010.yaml",
          pointing_requirement("GB-FGS-010", window=60.0, threshold="1 arcsec"))
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          pointing_case("VC-FGS-010-01", "[GB-FGS-010]", runs="12", duration=62.0, settle=2.0))
    project = load_project(proj)
    assert not project.errors, [i.format() for i in project.errors]
    return project


def _cross(res):
    (case,) = res["cases"]
    (check,) = case["cross_check"]
    return check


def test_the_psd_comes_from_fresh_runs_and_agrees_on_a_stationary_series(tmp_path):
    sim = SeriesSimulator()
    check = _cross(run_verification(_project(tmp_path), executor=sim.executor()))
    mc = sorted(s for s, _ in sim.seeds if s < PSD_SEED_OFFSET)
    fresh = sorted(s for s, _ in sim.seeds if s >= PSD_SEED_OFFSET)
    assert mc == list(range(1, 13)) and fresh == [1 + PSD_SEED_OFFSET, 2 + PSD_SEED_OFFSET]
    assert all(stored for s, stored in sim.seeds if s in fresh)
    assert check["psd_runs"] == 2 and check["psd_independent"] is True
    assert check["segment_s"] == pytest.approx(15.0, abs=0.05)   # a quarter of the 60 s run
    assert not check["warning"], check["message"]
    assert check["axes"]["radial"]["ratio"] == pytest.approx(1.0, abs=0.1)
    assert "fresh run(s)" in check["message"]


def test_the_cross_check_disagrees_when_the_psd_runs_have_another_spectrum(tmp_path):
    sim = SeriesSimulator(sd=lambda seed: 0.04 if seed >= PSD_SEED_OFFSET else 0.02)
    check = _cross(run_verification(_project(tmp_path), executor=sim.executor()))
    assert check["warning"]
    assert check["axes"]["x"]["ratio"] == pytest.approx(0.5, rel=0.1)


def test_the_cross_check_disagrees_on_a_non_stationary_monte_carlo(tmp_path):
    sim = SeriesSimulator(walk=lambda seed: True)
    check = _cross(run_verification(_project(tmp_path), executor=sim.executor()))
    assert check["warning"] and check["axes"]["radial"]["ratio"] > 1.25, check["axes"]


def test_max_runs_caps_the_psd_runs_too(tmp_path):
    sim = SeriesSimulator()
    res = run_verification(_project(tmp_path), executor=sim.executor(), max_runs=1)
    assert sorted(s for s, _ in sim.seeds) == [1, 1 + PSD_SEED_OFFSET]
    assert res["cases"][0]["cross_check"][0]["psd_runs"] == 1
