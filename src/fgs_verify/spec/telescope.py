"""Schema of the ``telescope:`` section of a model file (issue 6, the GB-OTA optical design).

Holds what the optical performance model (:mod:`fgs_verify.optics.performance`) needs:
aperture and central obscuration, the static wavefront-error (WFE) budget with a
gravity-sag placeholder, the science camera (pixel pitch, format, detector count) and focal
length, the mirror train with coating reflectance tables, an optional filter/window
transmission table and the detector QE table (all versus wavelength in nm), the elevation
range, the GB-OTA-050 FWHM benchmark bands and the Phase-A ``assumptions`` the values rest on.

Validation errors are raised by pydantic validators on the offending field, so the model
loader reports them as ``file:line:col`` with the field named (negative or >= 1
obscuration, tables whose wavelengths are not strictly increasing, tables that do not cover
``design_band_nm``, mirrors that name an unknown coating).
"""

from __future__ import annotations

import math
from typing import Annotated, ClassVar, Literal

from pydantic import AfterValidator, Field, ValidationInfo, field_validator, model_validator

from .base import FiniteFloat, NonNegativeFloat, PositiveFloat, StrictModel

Fraction = Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False)]
Band = Annotated[list[PositiveFloat], Field(min_length=2, max_length=2)]


def _check_elevations(band: list[float]) -> list[float]:
    if band[1] > 90.0:
        raise ValueError(f"elevations lie within 0-90 deg, got {band[0]:g}-{band[1]:g}")
    return band


def _check_band(band: list[float]) -> list[float]:
    if not band[0] < band[1]:
        raise ValueError(f"a band is [low_nm, high_nm] with low < high, got {band}")
    return band


class _Table(StrictModel):
    """A curve tabulated at strictly increasing wavelengths (nm), values in [0, 1]."""

    wavelength_nm: Annotated[list[PositiveFloat], Field(min_length=2)]
    source: str = Field(default="", description="where the numbers come from")

    _value_field: ClassVar[str] = "values"

    @property
    def values(self) -> tuple[float, ...]:
        return tuple(getattr(self, self._value_field))

    @property
    def range_nm(self) -> tuple[float, float]:
        """(first, last) tabulated wavelength, nm."""
        return (self.wavelength_nm[0], self.wavelength_nm[-1])

    @field_validator("wavelength_nm")
    @classmethod
    def _increasing(cls, wl: list[float]) -> list[float]:
        bad = [i for i in range(1, len(wl)) if not wl[i] > wl[i - 1]]
        if bad:
            i = bad[0]
            raise ValueError(
                f"wavelengths must be strictly increasing: entry [{i}] = {wl[i]:g} nm follows "
                f"[{i - 1}] = {wl[i - 1]:g} nm")
        return wl

    @model_validator(mode="after")
    def _check_table(self):
        wl = self.wavelength_nm
        vals = getattr(self, self._value_field)
        if len(vals) != len(wl):
            raise ValueError(f"{self._value_field} has {len(vals)} entries but wavelength_nm has "
                             f"{len(wl)}; give one value per wavelength")
        return self


class ReflectanceTable(_Table):
    """Mirror coating reflectance (0..1) versus wavelength (nm), normal incidence."""

    reflectance: list[Fraction]
    _value_field: ClassVar[str] = "reflectance"


class TransmissionTable(_Table):
    """Filter / window transmission (0..1) versus wavelength (nm)."""

    name: str = "filter"
    transmission: list[Fraction]
    _value_field: ClassVar[str] = "transmission"


class QeTable(_Table):
    """Detector quantum efficiency (0..1) versus wavelength (nm)."""

    name: str = "detector"
    qe: list[Fraction]
    _value_field: ClassVar[str] = "qe"


def _covers_design_band(table: _Table, info: ValidationInfo) -> _Table:
    band = info.data.get("design_band_nm")
    if band is None:  # design_band_nm itself was invalid; that error is reported already
        return table
    lo, hi = table.range_nm
    if lo > band[0] or hi < band[1]:
        raise ValueError(
            f"table covers {lo:g}-{hi:g} nm but design_band_nm is {band[0]:g}-{band[1]:g} nm; "
            f"extend the table (wavelength_nm) or narrow design_band_nm")
    return table


CoveringReflectance = Annotated[ReflectanceTable, AfterValidator(_covers_design_band)]
CoveringTransmission = Annotated[TransmissionTable, AfterValidator(_covers_design_band)]
CoveringQe = Annotated[QeTable, AfterValidator(_covers_design_band)]


class CentralObscuration(StrictModel):
    """Central obscuration of the pupil.

    ``reading``: ``linear`` -> ``value`` is the obscuration diameter ratio eps = d/D (the
    GalSim convention and the one the PSF formulas use); ``area`` -> ``value`` is the blocked
    area fraction, eps = sqrt(value). The collaboration quotes "obscuration 0.3" without
    saying which.
    """

    value: Annotated[float, Field(ge=0.0, lt=1.0, allow_inf_nan=False)]
    reading: Literal["linear", "area"] = "linear"

    @property
    def linear_ratio(self) -> float:
        """eps = d_obscuration / D (dimensionless, 0 <= eps < 1)."""
        return self.value if self.reading == "linear" else math.sqrt(self.value)


class GravitySag(StrictModel):
    """Placeholder gravity-sag WFE versus elevation E (not modelled by the paper).

    WFE_sag(E) = ``wfe_rms_nm_per_unit_cos`` * |cos E - cos E_ref| (nm RMS), added in
    quadrature to the static WFE; E_ref = ``reference_elevation_deg`` is the alignment
    elevation. 0 by default (Phase-A assumption: no structural model exists yet).
    """

    wfe_rms_nm_per_unit_cos: NonNegativeFloat = 0.0
    reference_elevation_deg: Annotated[float, Field(ge=0.0, le=90.0)] = 40.0


class PixelFormat(StrictModel):
    """Detector format in pixels."""

    x: Annotated[int, Field(gt=0)]
    y: Annotated[int, Field(gt=0)]


class ScienceCamera(StrictModel):
    """Science focal plane: ``detector_count`` identical sensors of ``format_px`` pixels."""

    pixel_pitch_um: PositiveFloat
    format_px: PixelFormat
    detector_count: Annotated[int, Field(gt=0)] = 1


class Mirror(StrictModel):
    """One reflecting surface of the science path and the coating it carries."""

    name: str = Field(min_length=1)
    coating: str = Field(min_length=1, description="a key of telescope.coatings")


def _mirrors_known(mirrors: list[Mirror], info: ValidationInfo) -> list[Mirror]:
    coatings = info.data.get("coatings")
    if coatings is None:
        return mirrors
    for i, m in enumerate(mirrors):
        if m.coating not in coatings:
            raise ValueError(f"mirrors[{i}] ({m.name!r}) uses coating {m.coating!r}, which is not "
                             f"defined; defined coatings: {', '.join(sorted(coatings))}")
    return mirrors


class FwhmBenchmark(StrictModel):
    """One GB-OTA-050 row: PSF FWHM shall be <= ``fwhm_max_arcsec`` over ``band_nm``."""

    band_nm: Annotated[Band, AfterValidator(_check_band)]
    fwhm_max_arcsec: PositiveFloat


def _benchmarks_in_design_band(benches: list[FwhmBenchmark], info: ValidationInfo
                               ) -> list[FwhmBenchmark]:
    """Each GB-OTA-050 band must lie inside ``design_band_nm`` (which the tables cover)."""
    band = info.data.get("design_band_nm")
    if band is None:  # design_band_nm itself was invalid; that error is reported already
        return benches
    for i, b in enumerate(benches):
        lo, hi = b.band_nm
        if lo < band[0] or hi > band[1]:
            raise ValueError(
                f"fwhm_benchmarks[{i}] band {lo:g}-{hi:g} nm lies outside design_band_nm "
                f"{band[0]:g}-{band[1]:g} nm, which the coating/filter/QE tables are checked "
                f"to cover; narrow the band or widen design_band_nm (and the tables)")
    return benches


class PsfSettings(StrictModel):
    """Numerical choices of the band PSF.

    ``spectral_weighting``: ``flat_photon`` weights each unit-energy monochromatic PSF by a
    flat photon spectrum (equal photons per nm); ``throughput`` multiplies that by the
    end-to-end optical throughput (mirrors x filter, no detector QE).
    """

    wavelength_samples: Annotated[int, Field(ge=2, le=64)] = 9
    spectral_weighting: Literal["flat_photon", "throughput"] = "flat_photon"


class Assumption(StrictModel):
    """A value the paper does not give, with where it comes from."""

    id: str = Field(min_length=1)
    text: str = Field(min_length=1)
    source: str = Field(min_length=1)


class TelescopeSpec(StrictModel):
    """Optical design of the telescope for the GB-OTA checks (see module docstring)."""

    aperture_diameter_m: PositiveFloat
    aperture_alternatives_m: list[PositiveFloat] = Field(
        default_factory=list, description="other quoted apertures (GigaBIT: 1.30 m)")
    central_obscuration: CentralObscuration
    static_wfe_rms_nm: NonNegativeFloat = Field(
        description="static WFE budget over the FOV, nm RMS (worst field point)")
    wfe_correlation_length_m: PositiveFloat = Field(
        description="Gaussian correlation length of the WFE phase screen in the pupil, m")
    gravity_sag: GravitySag = GravitySag()
    elevation_range_deg: Annotated[Band, AfterValidator(_check_band),
                                   AfterValidator(_check_elevations)]
    focal_length_m: PositiveFloat
    science_camera: ScienceCamera
    design_band_nm: Annotated[Band, AfterValidator(_check_band)] = Field(
        description="wavelength range every table must cover, nm")
    coatings: Annotated[dict[str, CoveringReflectance], Field(min_length=1)]
    mirrors: Annotated[list[Mirror], Field(min_length=1), AfterValidator(_mirrors_known)]
    filter: CoveringTransmission | None = None
    detector_qe: CoveringQe | None = None
    psf: PsfSettings = PsfSettings()
    fwhm_benchmarks: Annotated[list[FwhmBenchmark],
                               AfterValidator(_benchmarks_in_design_band)] = Field(
        default_factory=list)
    strehl_min: Annotated[float, Field(gt=0.0, lt=1.0)] = 0.85
    assumptions: list[Assumption] = Field(default_factory=list)

    @property
    def obscuration_ratio(self) -> float:
        """Linear central obscuration eps = d/D."""
        return self.central_obscuration.linear_ratio

    @property
    def mirror_count(self) -> int:
        return len(self.mirrors)



__all__ = [
    "Assumption",
    "CentralObscuration",
    "FiniteFloat",
    "FwhmBenchmark",
    "GravitySag",
    "Mirror",
    "PsfSettings",
    "QeTable",
    "ReflectanceTable",
    "ScienceCamera",
    "TelescopeSpec",
    "TransmissionTable",
]
