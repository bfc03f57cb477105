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
  "RMS" is evaluated as the std about the mean over the exposure window, per axis (what
  blurs an image; the paper's figure), the larger axis against the threshold. The paper's
  MIL used ideal sensors; the verdict case uses realistic FSC + gyro sensors, the ideal
  reading is an informative case.
criteria:
  - id: rms-both-axes
    metric: los_residual_std
    operator: "<"
    threshold: 0.03 arcsec
    conditions: {axis: both-max}
