id: VC-OTA-010-01
title: LOS stability over the elevation range 20/40/60 deg
description: >-
  The GB-FGS-010 closed loop at elevations 20, 40 and 60 deg (the disturbance projection
  changes with elevation: yaw couples into cross-elevation by cos E), 10 seeds each; the
  95th percentile over all 30 runs.
verifies: [GB-OTA-010#elevation-los]
scenario:
  model: gigabit
  controller: lqr
  sensors: fsc+gyro
  disturbance: synthetic
  duration_s: 320.0
  elevation_deg: [20.0, 40.0, 60.0]
  monte_carlo: {runs: 10, seed: 2000}
window: {settle_s: 10.0}
metric: los_residual_std
statistic: p95
assumptions:
  - Elevation enters through the disturbance projection only; field rotation is not corrected by the FSM and is reported separately.
  - Realistic FSC + gyro sensors and LQR as in VC-FGS-010-01.
tags: [ota, elevation, monte-carlo]
