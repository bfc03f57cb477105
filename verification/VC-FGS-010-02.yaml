id: VC-FGS-010-02
title: GigaBIT LOS stability, LQR with ideal sensors (the paper's MIL reading)
description: >-
  The paper's model-in-the-loop reading: perfect, delay-free centroid feedback. Informative:
  it shows what the controller achieves without sensor limits, not what the FGS will do.
verifies: [GB-FGS-010]
scenario:
  model: gigabit
  controller: lqr
  sensors: ideal
  disturbance: synthetic
  duration_s: 320.0
  monte_carlo: {runs: auto, seed: 1000}
window: {settle_s: 10.0}
metric: pointing_index
role: informative
assumptions:
  - Ideal sensors (no noise, latency or quantisation), as in the paper's MIL figure.
  - Same synthetic disturbance seeds as VC-FGS-010-01.
tags: [fgs, paper-reading]
