"""Base class for every YAML-backed specification: strict, frozen, unknown keys rejected.

Numeric fields are declared with :func:`ranged`: a finite number within the physical and
implementation range the code handles (so that what validates also runs), the unit in the
field's description and one message naming the whole range when a value falls outside it.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, WrapValidator, create_model
from pydantic_core import PydanticCustomError


class StrictModel(BaseModel):
    """Immutable, strict (no string-to-number coercion), unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


#: pydantic error types that mean "a number, but outside the range".
_RANGE_ERRORS = {"greater_than", "greater_than_equal", "less_than", "less_than_equal",
                 "finite_number"}


def number_text(value: float) -> str:
    """Short form of a range bound: ``1e6`` -> ``'1e6'``, ``0.001`` -> ``'0.001'``; an
    integer that ``g`` would round is written out."""
    text = f"{value:g}"
    if isinstance(value, int) and float(text) != value:
        return str(value)
    return text.replace("e+0", "e").replace("e+", "e").replace("e-0", "e-")


def range_text(lo: float, hi: float, unit: str = "", *, lo_open: bool = False,
               hi_open: bool = False) -> str:
    """``[1, 1e5] rad/s``; a round bracket excludes the bound; no unit: ``(dimensionless)``."""
    interval = (f"{'(' if lo_open else '['}{number_text(lo)}, {number_text(hi)}"
                f"{')' if hi_open else ']'}")
    return f"{interval} {unit or '(dimensionless)'}"


def _range_check(text: str) -> WrapValidator:
    def check(value: Any, handler):
        try:
            return handler(value)
        except ValidationError as exc:
            kinds = {e["type"] for e in exc.errors()}
            too_big_int = isinstance(value, int) and not isinstance(value, bool)
            if kinds & _RANGE_ERRORS or too_big_int:  # an int too large for a float, too
                raise PydanticCustomError("out_of_range", "must be within {range}",
                                          {"range": text}) from None
            raise

    return WrapValidator(check)


def ranged(lo: float, hi: float, unit: str = "", description: str = "", *,
           lo_open: bool = False, hi_open: bool = False, integer: bool = False) -> Any:
    """An ``Annotated`` finite float (or int) type within ``[lo, hi]`` in ``unit``.

    ``lo_open`` / ``hi_open`` exclude that bound. The bounds go into the JSON schema
    (``minimum`` / ``exclusiveMaximum`` ...) and, with the unit, into the description; a value
    outside them (or NaN, inf) fails with ``must be within [lo, hi] unit``.
    """
    text = range_text(lo, hi, unit, lo_open=lo_open, hi_open=hi_open)
    bounds = {("gt" if lo_open else "ge"): lo, ("lt" if hi_open else "le"): hi}
    desc = f"{description}; valid {text}" if description else f"valid {text}"
    if integer:
        return Annotated[int, Field(description=desc, **bounds), _range_check(text)]
    return Annotated[float, Field(allow_inf_nan=False, description=desc, **bounds),
                     _range_check(text)]


def per_axis(name: str, value: Any, doc: str, module: str) -> type[StrictModel]:
    """A :class:`StrictModel` named ``name`` with fields ``x`` and ``y`` of type ``value``
    (the focal-plane / FSM axes). ``module``: the defining module's ``__name__`` (pickling)."""
    model = create_model(name, __base__=StrictModel, __doc__=doc, __module__=module,
                         x=(value, ...), y=(value, ...))
    return model


def vector3(lo: float, hi: float, unit: str, description: str = "") -> Any:
    """A list of exactly three :func:`ranged` components."""
    return Annotated[list[ranged(lo, hi, unit, description)],
                     Field(min_length=3, max_length=3)]


PositiveFloat = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
Vector3 = Annotated[list[FiniteFloat], Field(min_length=3, max_length=3)]


class PerAxis(StrictModel):
    """A value given separately for the x and y focal-plane / FSM axes."""

    x: FiniteFloat
    y: FiniteFloat


class PositivePerAxis(StrictModel):
    """A strictly positive value per axis."""

    x: PositiveFloat
    y: PositiveFloat
