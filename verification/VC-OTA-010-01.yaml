id: VC-OTA-010-01
title: LOS stability at 20.0 deg elevation (GB-OTA-010's elevation range)
description: >-
  The GB-FGS-010 closed loop at 20.0 deg elevation (the disturbance projection changes with
  elevation: yaw couples into cross-elevation by cos E). Each run's RPE over its 310 s window
  (larger axis) against 30 mas; the verdict is the one-sided Clopper-Pearson bound over as many
  runs as the confidence rule needs (runs: auto), at this elevation alone.
verifies: [GB-OTA-010#elevation-los]
scenario:
  model: gigabit
  controller: lqr
  sensors: fsc+gyro
  disturbance: synthetic
  duration_s: 320.0
  elevation_deg: [20.0]
  monte_carlo: {runs: auto, seed: 2000}   # not VC-FGS-010-01's seeds; the PSF case shares them
window: {settle_s: 10.0}
metric: pointing_index
role: verdict
assumptions:
  - Elevation enters through the disturbance projection only; field rotation is not corrected by the FSM and is reported separately.
  - Realistic FSC + gyro sensors and LQR as in VC-FGS-010-01.
  - The same seeds at every elevation (common random numbers); each elevation's verdict stands on its own runs.
tags: [ota, elevation, monte-carlo]
