"""The min-max envelope keeps what a plotted line shows (hypothesis invariants)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from fgs_verify.decimate import envelope_indices

finite_or_nan = st.one_of(st.floats(-1e6, 1e6, allow_nan=False), st.just(float("nan")))
series = arrays(np.float64, st.integers(1, 3000), elements=finite_or_nan)


def _bins(n: int, max_points: int) -> list[range]:
    """The bins, computed independently: n_bins consecutive runs whose sizes differ by <= 1."""
    n_bins = (max_points - 2) // 2
    edges = [(k * n) // n_bins for k in range(n_bins + 1)]
    return [range(edges[k], edges[k + 1]) for k in range(n_bins)]


@settings(max_examples=150, deadline=None)
@given(y=series, max_points=st.integers(4, 400))
def test_envelope_keeps_every_bin_extreme_and_gap(y, max_points):
    keep = envelope_indices(y, max_points)
    n = y.size
    assert np.all(np.diff(keep) > 0) and keep[0] == 0 and keep[-1] == n - 1
    kept = set(keep.tolist())
    if n <= max_points:
        assert keep.tolist() == list(range(n))
        return
    bins = _bins(n, max_points)
    gaps = 0
    for b in bins:
        seg = y[b.start:b.stop]
        finite = ~np.isnan(seg)
        if finite.any():   # the bin's lowest and highest sample are drawn
            kept_vals = [y[i] for i in b if i in kept and not np.isnan(y[i])]
            assert min(kept_vals) == seg[finite].min() and max(kept_vals) == seg[finite].max()
        if not finite.all():   # a gap stays a gap
            assert any(np.isnan(y[i]) for i in b if i in kept)
            gaps += 1
    assert keep.size <= 2 * len(bins) + 2 + gaps
    # Nothing invented: the envelope is a subsequence of the samples.
    assert set(keep.tolist()) <= set(range(n))
    if (~np.isnan(y)).any():
        assert np.nanmin(y[keep]) == np.nanmin(y) and np.nanmax(y[keep]) == np.nanmax(y)


def test_envelope_of_a_long_noisy_series_is_short_and_keeps_its_spikes():
    rng = np.random.default_rng(3)
    y = rng.normal(size=300_000)
    y[123_456] = 40.0     # a single-sample spike a stride would most likely miss
    keep = envelope_indices(y, 2000)
    assert keep.size <= 2000
    assert 123_456 in keep
    assert y[::150][:2000].max() < 40.0   # the stride decimation it replaces loses the spike


@pytest.mark.parametrize("bad", [np.zeros((3, 2)), np.zeros(5)])
def test_envelope_rejects_bad_arguments(bad):
    with pytest.raises(ValueError):
        envelope_indices(bad, 3 if bad.ndim == 1 else 10)
