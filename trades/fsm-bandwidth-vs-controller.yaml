# Trade: how much FSM bandwidth does each controller need to meet GB-FGS-010?
# Run: fgs-verify trade run fsm-bandwidth-vs-controller   (quick look: --points 6 --runs 10)
schema_version: 1
name: fsm-bandwidth-vs-controller
title: FSM natural-frequency scale vs controller (FSC + gyro)
description: >-
  The paper scales SuperBIT's FSM natural frequency by 1.5 for GigaBIT and calls the result
  "slightly slower": the literal x1.5 and the physically expected /1.5 (a larger mirror)
  are opposite readings. This trade sweeps the scale from 0.5 to 2 (x0.667 is the /1.5
  reading, x1.5 the literal one) for the P, PID and LQR controllers with the realistic
  FSC + gyro sensors of the GB-FGS-010 verdict case, with the model's gyro and with one of
  half its angle random walk, each point at P_C = 95 % with 90 % confidence over the same
  seeds.
base:
  case: VC-FGS-010-01
criteria: [GB-FGS-010]
factors:
  - name: fsm_scale
    label: FSM natural-frequency scale
    unit: ""
    values: [0.5, 0.6667, 0.8, 1.0, 1.25, 1.5, 2.0]
    set:                                   # the scale read as a multiplier, explicitly
      fsm.natural_frequency_scale.factor: x
      fsm.natural_frequency_scale.direction: multiply
  - path: scenario.controller
    label: controller
    values: [p, pid, lqr]
  # With the model's Astrix-120-class gyro (0.002 deg/sqrt(h)) the fused loop sits on the
  # estimator's noise floor whatever the FSM and controller; 0.001 deg/sqrt(h) is a gyro
  # that meets GB-FGS-010 at the model's 60 ms latency (trade gyro-vs-latency).
  - path: sensors.gyro.arw_deg_per_sqrt_h
    name: arw
    label: gyro ARW
    unit: deg/sqrt(h)
    values: [0.002, 0.001]
monte_carlo: {runs: auto, seed: 1000}
probability: 0.95
confidence: 0.90
