"""FGS feedback sensors: focal-plane star cameras (FSC) and the rate gyro."""

from .allan import allan_deviation
from .fsc import (
    FscFrames,
    FscSchedule,
    draw_fsc_schedule,
    exposure_average,
    measure_fsc,
    quantize_arcsec,
)
from .gyro import GyroSamples, gyro_times_s, simulate_gyro

__all__ = ["FscFrames", "FscSchedule", "GyroSamples", "allan_deviation", "draw_fsc_schedule",
           "exposure_average", "gyro_times_s", "measure_fsc", "quantize_arcsec",
           "simulate_gyro"]
