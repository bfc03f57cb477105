# Trade: which star-camera frame rate meets GB-FGS-010, with and without the gyro?
# Run: fgs-verify trade run fsc-rate   (quick look: --points 6 --runs 10)
schema_version: 1
name: fsc-rate
title: Star-camera frame rate (with its exposure), FSC alone vs FSC + gyro (LQR)
description: >-
  The FSC runs at a fixed frame rate from 5 to 40 Hz (the model's SuperBIT camera: 10-20 Hz,
  mean 12 Hz) with its exposure scaled to keep the model's 60 % duty cycle (50 ms at 12 Hz:
  exposure = 0.6 / rate, so 120 ms at 5 Hz and 15 ms at 40 Hz); the latency from exposure end
  to delivery stays at the model's 60 ms. The LQR loop of the GB-FGS-010 verdict case is fed
  by the FSC alone or by the Kalman fusion of the FSC with the gyro (the model's, or one of
  half its angle random walk; without the gyro its ARW changes nothing). Each point at
  P_C = 95 % with 90 % confidence over the same seeds.
base:
  case: VC-FGS-010-01
criteria: [GB-FGS-010]
factors:
  - name: frame_rate
    label: FSC frame rate
    unit: Hz
    range: {min: 5.0, max: 40.0, count: 7, spacing: log}
    set:                                   # a fixed rate and its exposure, from one value
      sensors.fsc.mean_rate_hz: x
      sensors.fsc.min_rate_hz: x
      sensors.fsc.max_rate_hz: x
      sensors.fsc.exposure_s: 0.6 / x
    cost: x / 12                           # relative to the 12 Hz camera (readout, CPU)
  - path: scenario.sensors
    label: sensors
    values: [fsc, fsc+gyro]
  # the model's Astrix-120-class gyro, and one with half its angle random walk (which meets
  # GB-FGS-010 at the model's 12 Hz, 60 ms camera: trade gyro-vs-latency)
  - path: sensors.gyro.arw_deg_per_sqrt_h
    name: arw
    label: gyro ARW
    unit: deg/sqrt(h)
    values: [0.002, 0.001]
monte_carlo: {runs: auto, seed: 1000}
probability: 0.95
confidence: 0.90
