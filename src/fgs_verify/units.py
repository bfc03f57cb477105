"""The one place where unit conversions live.

Numeric code works in plain floats whose names carry their unit (``jitter_rms_mas``,
``dt_s``); the factors below convert between them. Requirement thresholds and other
user-facing quantities are parsed with :func:`parse_quantity` (astropy.units), so that
``0.03 arcsec`` and ``30 mas`` compare equal.
"""

from __future__ import annotations

import math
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


@lru_cache(maxsize=1)
def _astropy_units():
    import astropy.units as u  # imported lazily: ~0.3 s, only the verify layer needs it

    return u


def parse_quantity(text: str | float):
    """Parse ``"30 mas"``, ``"0.18 deg2"``, ``"310 s"`` into an ``astropy.units.Quantity``.

    A bare number becomes a dimensionless quantity. Raises ``ValueError`` with a readable
    message when the unit is unknown.
    """
    u = _astropy_units()
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        return float(text) * u.dimensionless_unscaled
    s = str(text).strip()
    try:
        return u.Quantity(s)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"cannot parse quantity {s!r}: {exc}") from None


def parse_unit(text: str):
    """Parse a unit string (``"arcsec"``, ``"mas"``, ``"deg2"``, ``""`` for dimensionless)."""
    u = _astropy_units()
    if text in ("", "1", "dimensionless"):
        return u.dimensionless_unscaled
    try:
        return u.Unit(text)
    except ValueError as exc:
        raise ValueError(f"unknown unit {text!r}: {exc}") from None


def convert(quantity, unit: str) -> float:
    """Value of ``quantity`` in ``unit`` as a float; ``ValueError`` if the units do not convert."""
    u = _astropy_units()
    target = parse_unit(unit)
    try:
        return float(quantity.to_value(target))
    except u.UnitConversionError as exc:
        raise ValueError(f"{quantity} does not convert to {target}: {exc}") from None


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
