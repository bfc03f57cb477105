# Trade: which gyro angle random walk and which star-camera latency meet GB-FGS-010?
# Run: fgs-verify trade run gyro-vs-latency   (quick look: --points 9 --runs 10)
schema_version: 1
name: gyro-vs-latency
title: Gyro angle random walk vs star-camera latency (LQR, FSC + gyro)
description: >-
  The GB-FGS-010 verdict case (LQR, Kalman fusion of the FSC with the 300 Hz gyro, 310 s
  window) over the gyro's angle random walk, from a navigation-grade 0.0001 deg/sqrt(h) to
  0.003 deg/sqrt(h) (the model's Astrix-120-class gyro has 0.002), and the FSC latency from
  exposure end to delivery, 20 to 100 ms (the model assumes 60 ms). Each point is judged at
  P_C = 95 % with 90 % confidence over the same seeds.
base:
  case: VC-FGS-010-01          # scenario, window, metric and statistic of the verdict case
criteria: [GB-FGS-010]
factors:
  - path: sensors.gyro.arw_deg_per_sqrt_h
    name: arw
    label: gyro ARW
    unit: deg/sqrt(h)
    range: {min: 1.0e-4, max: 3.0e-3, count: 8, spacing: log}
    cost: 0.002 / x            # a gyro's price grows as its ARW falls (relative to Astrix-120)
  - path: sensors.fsc.latency_s
    name: latency
    label: FSC latency
    unit: s
    range: {min: 0.02, max: 0.10, count: 8}
    cost: 0.06 / x             # faster readout/centroiding costs more (relative to 60 ms)
monte_carlo: {runs: auto, seed: 1000}   # auto: 45 runs, the zero-failure count at 95 %/90 %
probability: 0.95
confidence: 0.90
