"""Science-camera field of view (GB-OTA-020) and plate scale, small-angle limit.

plate scale ["/px] = 206265 p / f;  FOV [deg^2] = N_det (N_x p / f)(N_y p / f)(180/pi)^2,
the active (light-sensitive) area of ``detector_count`` sensors, gaps excluded. No
distortion map exists, so the sky area is the paraxial one.
"""

from __future__ import annotations

from ..spec.telescope import TelescopeSpec
from ..units import ARCSEC_PER_RAD, DEG2_PER_SR, um_to_m


def plate_scale_arcsec_per_px(telescope: TelescopeSpec) -> float:
    """Science-camera pixel scale, arcsec per pixel."""
    pitch_m = um_to_m(telescope.science_camera.pixel_pitch_um)
    return ARCSEC_PER_RAD * pitch_m / telescope.focal_length_m


def detector_field_deg(telescope: TelescopeSpec) -> tuple[float, float]:
    """(x, y) angular size of one detector, deg (small angle)."""
    cam = telescope.science_camera
    p_over_f = um_to_m(cam.pixel_pitch_um) / telescope.focal_length_m
    rad_to_deg = DEG2_PER_SR ** 0.5
    return (cam.format_px.x * p_over_f * rad_to_deg, cam.format_px.y * p_over_f * rad_to_deg)


def field_of_view_deg2(telescope: TelescopeSpec) -> float:
    """Active FOV of the science focal plane, deg^2."""
    x_deg, y_deg = detector_field_deg(telescope)
    return telescope.science_camera.detector_count * x_deg * y_deg


def pixel_count(telescope: TelescopeSpec) -> int:
    """Total science pixels."""
    cam = telescope.science_camera
    return cam.detector_count * cam.format_px.x * cam.format_px.y


__all__ = ["detector_field_deg", "field_of_view_deg2", "pixel_count", "plate_scale_arcsec_per_px"]
