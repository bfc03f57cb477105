"""Schema of the ``telescope:`` section of a model file (issue 6, the GB-OTA optical design).

Holds what the optical performance model (:mod:`fgs_verify.optics.performance`) needs:
aperture and central obscuration, the static wavefront-error (WFE) budget with a
gravity-sag placeholder, the science camera (pixel pitch, format, detector count) and focal
length, the mirror train with coating reflectance tables, an optional filter/window
transmission table and the detector QE table (all versus wavelength in nm), the elevation
range, the GB-OTA-050 FWHM benchmark bands and the Phase-A ``assumptions`` the values rest on.

Validation errors are raised by pydantic validators on the offending field, so the model
loader reports them as ``file:line:col`` with the field named (negative or >= 1
obscuration, tables whose wavelengths are not strictly increasing, mirrors that name an
unknown coating). A table narrower than ``design_band_nm`` is design data, not an input error:
the spectral coverage computed from it then misses the band (a failing GB-OTA-030 verdict).
"""

from __future__ import annotations

import math
from typing import Annotated, ClassVar, Literal

from pydantic import AfterValidator, Field, ValidationInfo, field_validator, model_validator

from .base import FiniteFloat, StrictModel, ranged

Fraction = ranged(0.0, 1.0, "", "fraction")
#: Wavelengths the optical model is used at, nm (far UV to mid IR).
Wavelength = ranged(10.0, 1.0e5, "nm", "wavelength")
Band = Annotated[list[Wavelength], Field(min_length=2, max_length=2)]
ElevationBand = Annotated[list[ranged(0.0, 90.0, "deg", "elevation")],
                          Field(min_length=2, max_length=2)]
Aperture = ranged(0.01, 10.0, "m", "aperture diameter")
#: The paraxial field-of-view formula (optics/fov.py) holds for small fields only.
MAX_DETECTOR_FIELD_DEG = 5.0
MAX_FOV_DEG2 = 100.0


def _check_band(band: list[float]) -> list[float]:
    if not band[0] < band[1]:
        raise ValueError(f"a band is [low_nm, high_nm] with low < high, got {band}")
    return band


class _Table(StrictModel):
    """A curve tabulated at strictly increasing wavelengths (nm), values in [0, 1]."""

    wavelength_nm: Annotated[list[Wavelength], Field(min_length=2)]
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


class CentralObscuration(StrictModel):
    """Central obscuration of the pupil.

    ``reading``: ``linear`` -> ``value`` is the obscuration diameter ratio eps = d/D (the
    GalSim convention and the one the PSF formulas use); ``area`` -> ``value`` is the blocked
    area fraction, eps = sqrt(value). The collaboration quotes "obscuration 0.3" without
    saying which.
    """

    value: ranged(0.0, 1.0, "", "obscuration (linear ratio or area fraction)", hi_open=True)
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

    wfe_rms_nm_per_unit_cos: ranged(0.0, 1.0e4, "nm", "sag WFE per unit change of cos E") = 0.0
    reference_elevation_deg: ranged(0.0, 90.0, "deg", "alignment elevation") = 40.0


class PixelFormat(StrictModel):
    """Detector format in pixels."""

    x: ranged(1, 1_000_000, "px", "detector format", integer=True)
    y: ranged(1, 1_000_000, "px", "detector format", integer=True)


class ScienceCamera(StrictModel):
    """Science focal plane: ``detector_count`` identical sensors of ``format_px`` pixels."""

    pixel_pitch_um: ranged(0.1, 100.0, "um", "pixel pitch")
    format_px: PixelFormat
    detector_count: ranged(1, 1000, "detectors", "number of identical sensors", integer=True) = 1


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
    fwhm_max_arcsec: ranged(0.0, 3600.0, "arcsec", "largest FWHM", lo_open=True)


def _benchmarks_in_design_band(benches: list[FwhmBenchmark], info: ValidationInfo
                               ) -> list[FwhmBenchmark]:
    """Each GB-OTA-050 band must lie inside ``design_band_nm``."""
    band = info.data.get("design_band_nm")
    if band is None:  # design_band_nm itself was invalid; that error is reported already
        return benches
    for i, b in enumerate(benches):
        lo, hi = b.band_nm
        if lo < band[0] or hi > band[1]:
            raise ValueError(
                f"fwhm_benchmarks[{i}] band {lo:g}-{hi:g} nm lies outside design_band_nm "
                f"{band[0]:g}-{band[1]:g} nm; narrow the band or widen design_band_nm")
    return benches


class PsfSettings(StrictModel):
    """Numerical choices of the band PSF.

    ``spectral_weighting``: ``flat_photon`` weights each unit-energy monochromatic PSF by a
    flat photon spectrum (equal photons per nm); ``throughput`` multiplies that by the
    end-to-end optical throughput (mirrors x filter, no detector QE).
    """

    wavelength_samples: ranged(2, 64, "wavelengths", "samples per band", integer=True) = 9
    spectral_weighting: Literal["flat_photon", "throughput"] = "flat_photon"


class Assumption(StrictModel):
    """A value the paper does not give, with where it comes from."""

    id: str = Field(min_length=1)
    text: str = Field(min_length=1)
    source: str = Field(min_length=1)


class TelescopeSpec(StrictModel):
    """Optical design of the telescope for the GB-OTA checks (see module docstring)."""

    aperture_diameter_m: Aperture
    aperture_alternatives_m: list[Aperture] = Field(
        default_factory=list, description="other quoted apertures (GigaBIT: 1.30 m), m")
    central_obscuration: CentralObscuration
    static_wfe_rms_nm: ranged(0.0, 1000.0, "nm", "static WFE budget over the FOV, RMS (worst "
                              "field point)")
    wfe_correlation_length_m: ranged(1e-4, 100.0, "m", "Gaussian correlation length of the "
                                     "WFE phase screen in the pupil")
    gravity_sag: GravitySag = GravitySag()
    elevation_range_deg: Annotated[ElevationBand, AfterValidator(_check_band)]
    focal_length_m: ranged(0.01, 1000.0, "m", "science focal length")
    science_camera: ScienceCamera
    design_band_nm: Annotated[Band, AfterValidator(_check_band)] = Field(
        description="the band the optical design is specified for (design data), nm; the "
                    "GB-OTA-050 benchmark bands lie in it. The tables need not span it: the "
                    "spectral coverage is computed from them (optics.throughput)")
    coatings: Annotated[dict[str, ReflectanceTable], Field(min_length=1)]
    mirrors: Annotated[list[Mirror], Field(min_length=1), AfterValidator(_mirrors_known)]
    filter: TransmissionTable | None = None
    detector_qe: QeTable | None = None
    psf: PsfSettings = PsfSettings()
    fwhm_benchmarks: Annotated[list[FwhmBenchmark],
                               AfterValidator(_benchmarks_in_design_band)] = Field(
        default_factory=list)
    strehl_min: ranged(0.0, 1.0, "", "GB-OTA-060 Strehl limit", lo_open=True,
                       hi_open=True) = 0.85
    assumptions: list[Assumption] = Field(default_factory=list)

    @model_validator(mode="after")
    def _small_field(self) -> TelescopeSpec:
        cam = self.science_camera
        p_over_f = cam.pixel_pitch_um * 1e-6 / self.focal_length_m
        side_deg = [n * p_over_f * 180.0 / math.pi for n in (cam.format_px.x, cam.format_px.y)]
        fov = cam.detector_count * side_deg[0] * side_deg[1]
        if max(side_deg) > MAX_DETECTOR_FIELD_DEG or fov > MAX_FOV_DEG2:
            raise ValueError(
                f"science_camera and focal_length_m give a detector of {side_deg[0]:.3g} x "
                f"{side_deg[1]:.3g} deg and a field of {fov:.3g} deg^2; the paraxial "
                f"field-of-view model holds up to {MAX_DETECTOR_FIELD_DEG:g} deg per detector "
                f"side and {MAX_FOV_DEG2:g} deg^2 in all (check format_px, pixel_pitch_um, "
                "focal_length_m, detector_count)")
        return self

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
