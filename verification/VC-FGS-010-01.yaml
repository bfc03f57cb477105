id: VC-FGS-010-01
title: GigaBIT LOS stability, LQR with realistic FSC + gyro sensors, Monte Carlo
description: >-
  Closed-loop MIL of the GigaBIT FGS over a 310 s exposure window (10 s settling excluded);
  as many independent disturbance/noise realisations as the confidence rule needs (runs:
  auto = 45 for 95 %/90 % with none failing). Each run's RPE over its 310 s window (the
  larger axis) is compared with the bound; the verdict is the one-sided Clopper-Pearson
  bound on the fraction of runs meeting it. Also verifies GB-FGS-020's stability from the
  same simulations.
verifies: [GB-FGS-010, GB-FGS-020#stability]
scenario:
  model: gigabit
  controller: lqr
  sensors: fsc+gyro
  disturbance: synthetic
  duration_s: 320.0
  monte_carlo: {runs: auto, seed: 1000}
window: {settle_s: 10.0}
metric: pointing_index
role: verdict
assumptions:
  - Realistic sensors from models/gigabit.yaml (FSC rate, latency, quantisation and noise; gyro ARW and bias), fused by the Kalman filter.
  - Synthetic balloon disturbance scaled to SuperBIT's flight data (0.2"/0.4" RMS); GigaBIT gondola dynamics are not known in Phase A.
  - GigaBIT FSM natural frequency = SuperBIT x 1.5 as printed in the paper (models/gigabit.yaml).
  - The elevation is the model's default (GB-OTA-010 sweeps it).
tags: [fgs, monte-carlo]
