"""The one place where unit conversions live.

Numeric code works in plain floats whose names carry their unit (``jitter_rms_mas``,
``dt_s``); the factors below convert between them. Requirement thresholds and other
user-facing quantities are parsed with :func:`parse_quantity` (a small exact table for the
units of this domain, astropy.units for anything else), so that ``0.03 arcsec`` and
``30 mas`` compare equal.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

#: Arcseconds in one radian (180*3600/pi = 206264.806...).
ARCSEC_PER_RAD: float = 180.0 * 3600.0 / math.pi
#: Milliarcseconds in one arcsecond.
MAS_PER_ARCSEC: float = 1000.0
#: Arcseconds in one degree.
ARCSEC_PER_DEG: float = 3600.0
#: Radians in one milliradian.
RAD_PER_MRAD: float = 1e-3
#: Metres in one micrometre.
M_PER_UM: float = 1e-6
#: Metres in one nanometre.
M_PER_NM: float = 1e-9
#: Seconds in one hour.
S_PER_H: float = 3600.0


def rad_to_arcsec(value_rad: Any) -> Any:
    """Angle in rad -> arcsec (works element-wise on arrays)."""
    return value_rad * ARCSEC_PER_RAD


def arcsec_to_rad(value_arcsec: Any) -> Any:
    """Angle in arcsec -> rad."""
    return value_arcsec / ARCSEC_PER_RAD


def arcsec_to_mas(value_arcsec: Any) -> Any:
    """Angle in arcsec -> milliarcsec."""
    return value_arcsec * MAS_PER_ARCSEC


def mas_to_arcsec(value_mas: Any) -> Any:
    """Angle in milliarcsec -> arcsec."""
    return value_mas / MAS_PER_ARCSEC


def deg_to_rad(value_deg: Any) -> Any:
    """Angle in degrees -> rad."""
    return value_deg * (math.pi / 180.0)


def mrad_to_rad(value_mrad: Any) -> Any:
    """Angle in mrad -> rad."""
    return value_mrad * RAD_PER_MRAD


def rad_to_mrad(value_rad: Any) -> Any:
    """Angle in rad -> mrad."""
    return value_rad / RAD_PER_MRAD


def arw_deg_per_sqrt_h_to_arcsec_per_sqrt_s(arw_deg_per_sqrt_h: float) -> float:
    """Gyro angle random walk: deg/sqrt(h) -> arcsec/sqrt(s) (1 deg/sqrt(h) = 60 "/sqrt(s))."""
    return arw_deg_per_sqrt_h * ARCSEC_PER_DEG / math.sqrt(S_PER_H)


def deg_per_h_to_arcsec_per_s(rate_deg_per_h: float) -> float:
    """Rate or bias: deg/h -> arcsec/s (1 deg/h = 1 "/s)."""
    return rate_deg_per_h * ARCSEC_PER_DEG / S_PER_H


# --- user-facing quantities ------------------------------------------------------------------
#
# Thresholds such as "0.03 arcsec" or "0.18 deg2" are parsed here. The units this domain
# writes (angles, solid angles, lengths, times, rates) are read by a small exact table below,
# so that ``fgs-verify validate`` does not pay astropy's ~0.3 s import; anything else (a
# unit the table does not know, an expression it cannot read) goes to astropy.units. Tests
# check the table against astropy for every unit it knows.

#: Base dimensions of the table: angle (rad), length (m), time (s), temperature (K).
_DIMS = ("angle", "length", "time", "temperature")
_PREFIXES = {"": 1.0, "m": 1e-3, "u": 1e-6, "µ": 1e-6, "n": 1e-9, "k": 1e3}
_BASE: dict[str, tuple[float, tuple[int, int, int, int]]] = {
    "rad": (1.0, (1, 0, 0, 0)),
    "deg": (math.pi / 180.0, (1, 0, 0, 0)),
    "arcmin": (math.pi / 180.0 / 60.0, (1, 0, 0, 0)),
    "arcsec": (1.0 / ARCSEC_PER_RAD, (1, 0, 0, 0)),
    "mas": (1.0 / ARCSEC_PER_RAD / MAS_PER_ARCSEC, (1, 0, 0, 0)),
    "sr": (1.0, (2, 0, 0, 0)),
    "m": (1.0, (0, 1, 0, 0)),
    "s": (1.0, (0, 0, 1, 0)),
    "min": (60.0, (0, 0, 1, 0)),
    "h": (S_PER_H, (0, 0, 1, 0)),
    "Hz": (1.0, (0, 0, -1, 0)),
    "K": (1.0, (0, 0, 0, 1)),
}
#: Which base units take an SI prefix (mrad, um, nm, ms, kHz ...), as astropy reads them.
_PREFIXED = {"rad": {"m", "u", "µ", "n"}, "m": {"m", "u", "µ", "n"},
             "s": {"m", "u", "µ", "n"}, "Hz": {"k"}}
_PHYSICAL = {(0, 0, 0, 0): "dimensionless", (1, 0, 0, 0): "angle", (2, 0, 0, 0): "solid angle",
             (0, 1, 0, 0): "length", (0, 0, 1, 0): "time", (0, 0, -1, 0): "frequency",
             (1, 0, -1, 0): "angular speed", (0, 0, 0, 1): "temperature"}
_NUMBER = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*$")
_FACTOR = re.compile(r"^([A-Za-zµ]+)(?:\^|\*\*)?(-?\d+)?$")


def _lookup(name: str) -> tuple[float, tuple[int, int, int, int]] | None:
    if name in _BASE:
        return _BASE[name]
    for base, prefixes in _PREFIXED.items():
        if name.endswith(base) and name[:-len(base)] in prefixes:
            scale, dims = _BASE[base]
            return _PREFIXES[name[:-len(base)]] * scale, dims
    return None


@dataclass(frozen=True)
class Unit:
    """A unit of the table: ``scale`` to the base units, ``dims`` exponents of
    (angle, length, time, temperature), ``text`` as written (normalised)."""

    text: str
    scale: float
    dims: tuple[int, int, int, int]

    def __str__(self) -> str:
        return self.text

    @property
    def physical_type(self) -> str:
        return _PHYSICAL.get(self.dims, "dimensions " + ", ".join(
            f"{n}^{e}" for n, e in zip(_DIMS, self.dims, strict=True) if e))


DIMENSIONLESS = Unit("", 1.0, (0, 0, 0, 0))


def _parse_unit_fast(text: str) -> Unit | None:
    """``deg2``, ``deg^2``, ``deg / h``, ``mas``, ``""``; None when the table cannot read it."""
    t = text.strip()
    if t in ("", "1", "dimensionless"):
        return DIMENSIONLESS
    parts = re.split(r"\s*(/)\s*|\s*(?<!\*)\*(?!\*)\s*|\s+", t)
    scale, dims, sign, out = 1.0, [0, 0, 0, 0], 1, []
    for part in parts:
        if part is None or part == "":
            continue
        if part == "/":
            if sign == -1:
                return None   # "a / b / c": leave the associativity question to astropy
            sign = -1
            out.append("/")
            continue
        m = _FACTOR.match(part)
        if not m:
            return None
        found = _lookup(m.group(1))
        if found is None:
            return None
        power = int(m.group(2)) if m.group(2) else 1
        scale *= found[0] ** (power * sign)
        dims = [d + e * power * sign for d, e in zip(dims, found[1], strict=True)]
        out.append(m.group(1) + (str(power) if power != 1 else ""))
    if not out or out[-1] == "/":
        return None
    return Unit(" ".join(out), scale, tuple(dims))


@dataclass(frozen=True)
class Quantity:
    """A number with a :class:`Unit` of the table (see :func:`parse_quantity`)."""

    value: float
    unit: Unit

    def to_value(self, target: Unit) -> float:
        if target.dims != self.unit.dims:
            raise ValueError(f"{self} ({self.unit.physical_type}) does not convert to "
                             f"{target.text or 'dimensionless'} ({target.physical_type})")
        return self.value * (self.unit.scale / target.scale)

    def __str__(self) -> str:
        return f"{self.value:g} {self.unit.text}".strip()


@lru_cache(maxsize=1)
def _astropy_units():
    import astropy.units as u  # imported lazily: ~0.3 s, only for units the table lacks

    return u


def parse_quantity(text: str | float):
    """Parse ``"30 mas"``, ``"0.18 deg2"``, ``"310 s"`` into a quantity (:class:`Quantity`,
    or an ``astropy.units.Quantity`` for units the table does not know).

    A bare number becomes a dimensionless quantity. Raises ``ValueError`` with a readable
    message when the unit is unknown.
    """
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        return Quantity(float(text), DIMENSIONLESS)
    s = str(text).strip()
    m = _NUMBER.match(s)
    if m:
        unit = _parse_unit_fast(m.group(2))
        if unit is not None:
            return Quantity(float(m.group(1)), unit)
    u = _astropy_units()
    try:
        return u.Quantity(s)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"cannot parse quantity {s!r}: {exc}") from None


def parse_unit(text: str):
    """Parse a unit string (``"arcsec"``, ``"mas"``, ``"deg2"``, ``""`` for dimensionless)."""
    fast = _parse_unit_fast(text)
    if fast is not None:
        return fast
    u = _astropy_units()
    try:
        return u.Unit(text)
    except ValueError as exc:
        raise ValueError(f"unknown unit {text!r}: {exc}") from None


def _to_astropy(q):
    u = _astropy_units()
    return q.value * (u.Unit(q.unit.text) if q.unit.text else u.dimensionless_unscaled)


def convert(quantity, unit: str) -> float:
    """Value of ``quantity`` in ``unit`` as a float; ``ValueError`` if the units do not convert."""
    target = parse_unit(unit)
    if isinstance(quantity, Quantity) and isinstance(target, Unit):
        return float(quantity.to_value(target))
    u = _astropy_units()
    if isinstance(quantity, Quantity):
        quantity = _to_astropy(quantity)
    if isinstance(target, Unit):
        target = u.Unit(target.text) if target.text else u.dimensionless_unscaled
    try:
        return float(quantity.to_value(target))
    except u.UnitConversionError as exc:
        raise ValueError(f"{quantity} does not convert to {target}: {exc}") from None


def value_in_unit(text: str | None, unit: str | None) -> tuple[float | None, str]:
    """A threshold as written (``"0.03 arcsec"``) as ``(number, unit)`` in ``unit`` (the
    metric's, e.g. ``mas`` -> ``(30.0, "mas")``); with ``unit`` None (no case, so no metric
    value) in its own unit. ``(None, unit)`` when it does not parse or convert."""
    if text is None:
        return None, unit or ""
    try:
        q = parse_quantity(text)
        own = getattr(q.unit, "text", None)
        number, unit = ((float(q.value), own if own is not None else str(q.unit)) if not unit
                        else (convert(q, unit), unit))
    except ValueError:
        return None, unit or ""
    return float(f"{number:.12g}"), unit   # 0.03 arcsec is 30 mas, not 29.999999999999996


def rrw_deg_per_h_per_sqrt_h_to_arcsec_per_s_per_sqrt_s(rrw: float) -> float:
    """Gyro rate random walk: deg/h/sqrt(h) -> arcsec/s/sqrt(s) (1 deg/h = 1 "/s; /60)."""
    return deg_per_h_to_arcsec_per_s(rrw) / math.sqrt(S_PER_H)


#: Square degrees in one steradian ((180/pi)^2 = 3282.806...).
DEG2_PER_SR: float = (180.0 / math.pi) ** 2


def nm_to_m(value_nm: Any) -> Any:
    """Length in nm -> m (wavelengths, wavefront errors)."""
    return value_nm * M_PER_NM


def um_to_m(value_um: Any) -> Any:
    """Length in micrometres -> m (pixel pitch)."""
    return value_um * M_PER_UM


def display_angle_mas(values: Any, unit: str) -> tuple[Any, str]:
    """Angles in ``unit`` ("arcsec" or "mas") as mas for display; other units unchanged."""
    if unit == "arcsec":
        return values * MAS_PER_ARCSEC, "mas"
    return values, unit
