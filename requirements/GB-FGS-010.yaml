id: GB-FGS-010
title: LOS pointing stability 0.03 arcsec RMS
statement: >-
  Stability: LOS pointing error of less than 0.03 arcseconds RMS in both science camera axes.
source: Voyer et al. 2024, table "Driving GigaBIT OTA and FGS requirements"
rationale: >-
  Chosen from the SuperBIT model-in-the-loop analysis (LQR 4/8 mas, PID 20/29 mas over
  300 s) as "a compromise ... allowing for some margin due to the limitations of the
  simulation"; jitter blurs the PSF (GB-OTA-050) and biases weak-lensing shapes.
parents: [SCI-WL-01, SCI-COSMO-01, SCI-GC-01]
method: analysis
status: approved
tags: [fgs, pointing, stability]
notes: >-
  Read in ECSS-E-ST-60-10C terms. Index: "RMS" of a stability requirement over an exposure
  is the relative pointing error RPE, the windowed RMS about the window mean (what blurs an
  image; the paper's "standard deviations"). Window: 310 s, the exposure of GB-FGS-020.
  Axis: "in both science camera axes" = each axis below the bound (both-max). Probability
  P_C = 95 % at 90 % confidence (Hanson & Beard's phrasing: met for at least 95 % of cases
  with 10 % consumer risk). Interpretation: mixed - a science exposure is a random draw of
  a night's disturbance realisation and a time within it, and the survey needs 95 % of its
  exposures sharp; each Monte Carlo run holds exactly one 310 s exposure, so runs are the
  independent units and temporal, ensemble and mixed count the same (n_eff = runs). The
  paper's MIL used ideal sensors; the verdict case uses realistic FSC + gyro sensors, the
  ideal reading is an informative case.
criteria:
  - id: rpe-both-axes
    description: >-
      RPE over 310 s windows, larger axis, < 0.03 arcsec for 95 % of exposures, shown with
      90 % confidence
    metric: pointing_index
    index: RPE
    window_s: 310
    axis: both-max
    interpretation: mixed
    probability: 0.95
    confidence: 0.90
    operator: "<"
    threshold: 0.03 arcsec
