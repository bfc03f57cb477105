id: VC-FGS-010-R1
title: GigaBIT LOS stability under the model's stated uncertainties (robust, LQR, FSC + gyro)
description: >-
  The verdict case VC-FGS-010-01 over the model's main assumptions instead of their nominal
  values: FSM natural frequency and damping, gyro angle random walk and bias instability, FSC
  latency and centroid noise, pendulation frequency and disturbance amplitude (the
  distributions of models/gigabit.yaml 'uncertainty:'; every disturbance entry is selected by
  its prefix). A Sobol design of 16 parameter samples x 3 fresh seeds gives the probability of
  compliance with its one-sided Clopper-Pearson bound (a clear failure stops it after 12 runs);
  a Saltelli design of 8 base samples says which assumptions decide the verdict; a bounded
  differential-evolution search finds the worst case. Run with 'fgs-verify run --robust'.
verifies: [GB-FGS-010]
scenario:
  model: gigabit
  controller: lqr
  sensors: fsc+gyro
  disturbance: synthetic
  duration_s: 320.0
window: {settle_s: 10.0}
metric: pointing_index
role: informative
uncertainty:
  parameters: [fsm., sensors.gyro., sensors.fsc., disturbance.]
  design: {kind: sobol, points: 16}
  seeds_per_point: 3
  seed: 20000
  sensitivity: {base_samples: 8}
  worst_case: {budget: 16, population: 8}
  max_runs: 400
  early_stop: true
assumptions:
  - The uncertainties are the Phase-A assumptions of models/gigabit.yaml 'uncertainty:' (each entry states its source); nothing else varies.
  - Parameters are independent (the design draws each from its own distribution).
  - Informative - GB-FGS-010's status is decided by VC-FGS-010-01; this case says how robust that verdict is.
tags: [fgs, robust, monte-carlo]
