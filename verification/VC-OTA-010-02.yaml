id: VC-OTA-010-02
title: PSF FWHM (400-600 nm) with the simulated jitter at 20/40/60 deg
description: >-
  The PSF of the binding band with the FGS residual of each run of VC-OTA-010-01 (same
  simulations) as the jitter, and the elevation-dependent WFE of the telescope model.
verifies: [GB-OTA-010#elevation-psf]
scenario:
  model: gigabit
  controller: lqr
  sensors: fsc+gyro
  disturbance: synthetic
  duration_s: 320.0
  elevation_deg: [20.0, 40.0, 60.0]
  monte_carlo: {runs: 10, seed: 2000}
window: {settle_s: 10.0}
metric: psf_fwhm
conditions:
  statistic: worst            # worst wavelength in the band (the conservative reading)
  jitter: {source: simulation, axis: both-max}
statistic: max
assumptions:
  - Field dependence not modelled - the static WFE is the worst field point and the PSF is taken as uniform over the science camera FOV (models/gigabit.yaml assumption A-OTA-09), so "across the FOV" rests on that allocation.
  - Jitter per run = the larger axis's residual std (isotropic Gaussian, conservative).
  - Gravity-sag WFE versus elevation is the telescope model's placeholder (no structural model in Phase A).
tags: [ota, elevation, psf]
