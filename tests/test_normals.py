"""The compiled draws of fgs_verify.normals against numpy's Generator, bit for bit.

Same numbers as ``Generator.standard_normal`` from the same state, and
the generator left exactly where numpy's call would leave it (its full state compared),
for numpy's PCG64 (stepped in compiled code) and for other bit generators (drawn by numpy).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba.np.random._constants import ziggurat_nor_r

from fgs_verify.normals import NormalDraws, fill_normals, standard_normals
from fgs_verify.seeds import random_streams

BIT_GENERATORS = [np.random.PCG64, np.random.MT19937, np.random.Philox, np.random.SFC64]


def _pair(bit_generator, seed):
    return np.random.Generator(bit_generator(seed)), np.random.Generator(bit_generator(seed))


def _equal(x, y) -> bool:
    if isinstance(x, dict):
        return x.keys() == y.keys() and all(_equal(x[k], y[k]) for k in x)
    if isinstance(x, np.ndarray):
        return np.array_equal(x, y)
    return x == y


def _same_state(a: np.random.Generator, b: np.random.Generator) -> None:
    """The full bit-generator states agree (and so do the next numbers)."""
    assert _equal(a.bit_generator.state, b.bit_generator.state)
    assert a.random() == b.random()


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**63 - 1), n=st.integers(0, 30_000),
       bit_generator=st.sampled_from(BIT_GENERATORS))
def test_standard_normals_are_numpys(seed, n, bit_generator):
    a, b = _pair(bit_generator, seed)
    got = standard_normals(a, np.empty(n))
    np.testing.assert_array_equal(got, b.standard_normal(n))
    _same_state(a, b)


def test_the_ziggurat_tail_and_wedges_are_numpys():
    """2 M draws: ~14 000 go through the wedge test and ~600 through the tail (|x| > r)."""
    a, b = _pair(np.random.PCG64, 20240611)
    got = standard_normals(a, np.empty((2, 1_000_000)))
    ref = b.standard_normal((2, 1_000_000))
    assert np.count_nonzero(np.abs(ref) > ziggurat_nor_r) > 100
    np.testing.assert_array_equal(got, ref)
    _same_state(a, b)


@pytest.mark.parametrize("bit_generator", BIT_GENERATORS)
def test_draws_taken_in_pieces_are_one_draw(bit_generator):
    """Consumers sharing one NormalDraws take the numbers in order, as one numpy call."""
    a, b = _pair(bit_generator, 5)
    draws = NormalDraws(a, 3 + 1000 + 7)
    pieces = [np.empty(3), np.empty(1000), np.empty(7)]
    for piece in pieces:
        fill_normals(draws.state, draws.buf, piece)
    draws.finish()
    np.testing.assert_array_equal(np.concatenate(pieces), b.standard_normal(1010))
    _same_state(a, b)


def test_a_random_stream_continues_after_the_draws():
    s1, s2 = random_streams(7), random_streams(7)
    standard_normals(s1["gyro"], np.empty(12_345))
    s2["gyro"].standard_normal(12_345)
    np.testing.assert_array_equal(s1["gyro"].standard_normal(50), s2["gyro"].standard_normal(50))
    np.testing.assert_array_equal(s1["gyro"].beta(2.0, 3.0, 50), s2["gyro"].beta(2.0, 3.0, 50))
