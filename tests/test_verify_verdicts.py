"""Margins, verdicts, statistics and roll-up against closed forms and invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fgs_verify.verify.links import threshold_in_unit
from fgs_verify.campaign.montecarlo import run_statistic as statistic
from fgs_verify.verify.verdicts import (check_verdict, criterion_status, margin, meets,
                                        requirement_status, worst_verdict)

finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
ops = st.sampled_from(["<", "<=", ">", ">="])


def test_arcsec_and_mas_thresholds_compare_equal():
    assert threshold_in_unit("0.03 arcsec", "mas") == pytest.approx(30.0, rel=1e-12)
    assert threshold_in_unit("30 mas", "mas") == pytest.approx(30.0, rel=1e-12)
    assert threshold_in_unit("30 mas", "arcsec") == pytest.approx(0.03, rel=1e-12)
    # 1 deg2 = 3600^2 arcsec2, 0.18 deg2 = 2,332,800 arcsec2 (domain notes 5.4)
    assert threshold_in_unit("0.18 deg2", "arcsec2") == pytest.approx(2_332_800.0, rel=1e-12)
    assert threshold_in_unit("0.3 um", "nm") == pytest.approx(300.0, rel=1e-12)
    assert threshold_in_unit(repr(0.85), "") == 0.85


@pytest.mark.parametrize("text,unit", [("0.03 m", "mas"), ("310 s", "nm"), ("0.4", "mas"),
                                       ("10 nm", "")])
def test_threshold_unit_that_does_not_fit_raises(text, unit):
    with pytest.raises(ValueError, match="does not convert"):
        threshold_in_unit(text, unit)


@given(finite, ops, finite)
def test_margin_sign_agrees_with_the_comparison(value, op, threshold):
    m, pct = margin(value, op, threshold)
    assert meets(value, op, threshold) == (m > 0 or (m == 0 and op in ("<=", ">=")))
    if threshold != 0:
        assert pct == pytest.approx(100.0 * m / abs(threshold), rel=1e-12, abs=1e-12)
        assert math.copysign(1.0, pct) == math.copysign(1.0, m) or m == 0
    else:
        assert pct is None


def test_margin_closed_forms():
    assert margin(18.0, "<", 30.0) == (12.0, 40.0)         # 12 mas of 30 mas = 40 %
    assert margin(44.0, "<", 30.0)[0] == -14.0
    assert margin(0.461, ">", 0.40)[0] == pytest.approx(0.061)
    assert margin(0.1884, ">=", 0.18)[1] == pytest.approx(100 * 0.0084 / 0.18)


@given(finite, ops, finite, st.floats(0.0, 1e3, allow_nan=False))
def test_uncertainty_band_makes_verdict_inconclusive(value, op, threshold, unc):
    v = check_verdict(value, op, threshold, unc)
    m, _ = margin(value, op, threshold)
    if unc > 0 and abs(m) <= unc:
        assert v == "inconclusive"
    else:
        assert v == ("pass" if meets(value, op, threshold) else "fail")


def test_statistics_closed_forms():
    values = list(range(1, 101))
    assert statistic(values, "p95") == pytest.approx(1 + 0.95 * 99)   # linear interpolation
    assert statistic(values, "mean") == 50.5
    assert statistic(values, "median") == 50.5
    assert statistic(values, "max") == 100 and statistic(values, "min") == 1
    assert statistic([3.5], "value") == 3.5
    assert statistic(values, "std") == pytest.approx(np.std(np.arange(1, 101), ddof=1))
    assert statistic([3.5], "std") == 0.0                            # one run: no spread
    with pytest.raises(ValueError):
        statistic([1.0, 2.0], "value")
    with pytest.raises(ValueError):
        statistic([], "mean")


def test_roll_up():
    assert criterion_status([]) == "not_verified"
    assert criterion_status(["pass", "pass"]) == "verified"
    assert criterion_status(["pass", "fail"]) == "failed"
    assert criterion_status(["pass", "not_run"]) == "partial"
    assert criterion_status(["error", "not_run", "inconclusive"]) == "not_verified"
    assert requirement_status(["verified", "verified"]) == "verified"
    assert requirement_status(["verified", "failed"]) == "failed"
    assert requirement_status(["verified", "not_verified"]) == "partial"
    assert requirement_status(["not_verified"]) == "not_verified"
    assert requirement_status([]) == "not_verified"
    assert worst_verdict(["pass", "inconclusive", "fail"]) == "fail"
    assert worst_verdict(["pass", "not_run"]) == "not_run"


@given(st.floats(1e-6, 1e6, allow_nan=False))
def test_unit_round_trip_arcsec_mas(value_mas):
    assert threshold_in_unit(f"{value_mas / 1000.0!r} arcsec", "mas") == pytest.approx(
        value_mas, rel=1e-12)
    assert threshold_in_unit(f"{value_mas!r} mas", "arcsec") == pytest.approx(
        value_mas / 1000.0, rel=1e-12)


def test_equal_thresholds_in_different_units_are_the_same_number():
    # Review fix: 0.03 arcsec used to become 29.999999999999996 mas, so a value of exactly
    # 30 mas passed "<= 30 mas" but failed "<= 0.03 arcsec".
    assert threshold_in_unit("0.03 arcsec", "mas") == threshold_in_unit("30 mas", "mas") == 30.0
    assert threshold_in_unit("0.075 arcsec", "mas") == 75.0
    for text in ("0.03 arcsec", "30 mas", "3e-2 arcsec"):
        assert check_verdict(30.0, "<=", threshold_in_unit(text, "mas")) == "pass"
        assert check_verdict(30.0, "<", threshold_in_unit(text, "mas")) == "fail"


@given(st.decimals(min_value="0.001", max_value="1000", places=6, allow_nan=False,
                   allow_infinity=False),
       st.sampled_from([("arcsec", "mas", 1000), ("deg2", "arcsec2", 3600 ** 2),
                        ("um", "nm", 1000), ("mas", "arcsec", "0.001")]))
def test_decimal_thresholds_convert_to_the_exact_decimal(value, conversion):
    from decimal import Decimal

    src, dst, factor = conversion
    exact = float(value.normalize() * Decimal(factor))      # exact decimal arithmetic oracle
    assert threshold_in_unit(f"{value} {src}", dst) == exact


@pytest.mark.parametrize("text", ["nan mas", "inf mas", "1e400 mas"])
def test_non_finite_threshold_is_rejected(text):
    with pytest.raises(ValueError, match="not a finite number"):
        threshold_in_unit(text, "mas")
