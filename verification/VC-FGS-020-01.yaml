id: VC-FGS-020-01
title: GigaBIT LOS stability over 400 s exposures (past the required 310 s)
description: >-
  GB-FGS-020 asks for the pointing requirement over exposures of at least 310 s. VC-FGS-010-01
  judges the 310 s windows; this case runs 410 s (10 s settling excluded) with fresh seeds and
  judges each run's RPE over its 400 s window, so the "at least" is tested past the required
  length and the margin is measured, in mas, like GB-FGS-010's.
verifies: [GB-FGS-020#longer-exposure]
scenario:
  model: gigabit
  controller: lqr
  sensors: fsc+gyro
  disturbance: synthetic
  duration_s: 410.0
  monte_carlo: {runs: auto, seed: 3000}   # fresh seeds, independent of the other cases'
window: {settle_s: 10.0}
metric: pointing_index
role: verdict
assumptions:
  - Realistic sensors and the synthetic disturbance of models/gigabit.yaml, as VC-FGS-010-01.
  - One 400 s exposure per run; the stability over exposures between 310 and 400 s is taken to lie between the two cases' values (RPE grows with the window as the gyro bias and drift enter).
tags: [fgs, monte-carlo, exposure]
