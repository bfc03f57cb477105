id: VC-FGS-020-01
title: Exposure window of at least 310 s
description: >-
  The evaluation window of the GB-FGS-010 Monte Carlo (same scenario, same simulations) is
  at least 310 s long after the settling time.
verifies: [GB-FGS-020#window]
scenario:
  model: gigabit
  controller: lqr
  sensors: fsc+gyro
  disturbance: synthetic
  duration_s: 320.0
  monte_carlo: {runs: 45, seed: 1000}
window: {settle_s: 10.0}
metric: exposure_window
statistic: min
assumptions:
  - Shares the simulations of VC-FGS-010-01 (one simulation per scenario and seed).
tags: [fgs, exposure]
