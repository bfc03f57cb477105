id: VAL-SB-001
title: SuperBIT FGS image stability against the 2023 flight figure (radial RMS reading)
description: >-
  The paper (abstract, introduction) states that SuperBIT's 2023 science flight reached "an
  average image stability of 0.055" over 300-second exposures". The SuperBIT model simulates
  the flight configuration (the proportional FGS control SuperBIT flew, FSC + gyro
  fused, the model's default elevation, 300 s exposure window after 10 s settling) and its prediction is compared with the figure.
method: validation
model: superbit
reference:
  quantity: image_stability
  value: 0.055 arcsec
  resolution: 0.001 arcsec          # three stated digits: u_D = 0.001 / sqrt(12)
  source: "Voyer et al., SPIE 2024, abstract: 'an average image stability of 0.055\" over 300-second exposures'"
  reading: radial_rms
configuration: {controller: p, sensors: fsc+gyro, fgs: "on", duration_s: 310.0}
monte_carlo: {runs: 6, seed: 0}
tolerance: {image_stability: 10 mas}
role: verdict
assumptions:
  - "ASSUMPTION A-VAL-01: 'image stability' is the radial RMS sqrt(sx^2 + sy^2) of the LOS residual over one 300 s exposure (std about the exposure mean per axis), averaged over exposures; VAL-SB-002 tests the per-axis reading."
  - "ASSUMPTION A-VAL-02: tolerance 10 mas, a third of GigaBIT's 30 mas stability bound: a model this close is fit to judge GB-FGS-010's margin."
  - "ASSUMPTION A-VAL-03: the flight's controller is the model's P controller (the paper: 'The SuperBIT FGS uses a proportional term (P)' on the fused centroid estimate); its gain is this model's tuning, the flight's is not published."
  - The flight's elevation, controller tuning and sensor noise are not published; the model's (paper / assumption pedigree) are used.
