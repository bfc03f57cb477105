"""The unit table of fgs_verify.units agrees with astropy.units (the oracle) on every unit
it reads, and hands everything else to astropy."""

from __future__ import annotations

import math

import astropy.units as u
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fgs_verify import units

TABLE = ["rad", "mrad", "urad", "µrad", "nrad", "deg", "arcmin", "arcsec", "mas", "sr", "m",
         "mm", "um", "µm", "nm", "s", "ms", "us", "ns", "min", "h", "Hz", "kHz", "K"]


@pytest.mark.parametrize("name", TABLE)
def test_every_table_unit_is_read_by_the_table_and_equals_astropy(name):
    fast = units._parse_unit_fast(name)
    assert isinstance(fast, units.Unit)
    ref = u.Unit(name).decompose()
    assert math.isclose(fast.scale, ref.scale, rel_tol=1e-13)


@settings(max_examples=300, deadline=None)
@given(st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False),
       st.sampled_from(TABLE), st.integers(1, 3), st.sampled_from(["", "^", "**"]),
       st.one_of(st.none(), st.sampled_from(TABLE)))
def test_conversions_equal_astropy(value, name, power, op, per):
    text = name + (f"{op}{power}" if power != 1 or op else "")
    if op == "" and power != 1:
        text = f"{name}{power}"
    if per:
        text += f" / {per}"
    q = units.parse_quantity(f"{value!r} {text}")
    assert isinstance(q, units.Quantity), text
    ref = u.Quantity(value, u.Unit(text.replace("µ", "u")))
    # every SI-compatible target of the same physical type
    target = ref.unit.decompose()
    bases = " ".join(f"{b}{p}" if p != 1 else str(b) for b, p in
                     zip(target.bases, target.powers, strict=True) if p > 0)
    negs = " ".join(f"{b}{-p}" if p != -1 else str(b) for b, p in
                    zip(target.bases, target.powers, strict=True) if p < 0)
    target_text = bases + (f" / {negs}" if negs else "")
    if not bases:
        return   # e.g. "Hz": no positive base unit to name the target by
    got = units.convert(q, target_text)
    want = ref.to_value(u.Unit(target_text))
    assert math.isclose(got, want, rel_tol=1e-12, abs_tol=1e-300)


def test_incompatible_units_are_a_value_error():
    with pytest.raises(ValueError, match="does not convert"):
        units.convert(units.parse_quantity("30 mas"), "s")


def test_unknown_units_fall_back_to_astropy():
    q = units.parse_quantity("1 micron")
    assert not isinstance(q, units.Quantity)
    assert units.convert(q, "nm") == pytest.approx(1000.0)
    assert units.convert(units.parse_quantity("50 %"), "") == pytest.approx(0.5)
    with pytest.raises(ValueError, match="cannot parse quantity"):
        units.parse_quantity("3 furlongs-per-fortnightz")


def test_threshold_forms_agree():
    assert units.convert(units.parse_quantity("0.03 arcsec"), "mas") == pytest.approx(30.0)
    assert units.convert(units.parse_quantity("0.18 deg2"), "deg2") == pytest.approx(0.18)
    assert units.convert(units.parse_quantity("1 deg/h"), "arcsec / s") == pytest.approx(1.0)
    assert units.convert(units.parse_quantity(0.85), "") == 0.85
