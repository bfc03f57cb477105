id: VC-OTA-010-03
title: Optical performance over a night at float (thermal)
description: >-
  Needs a thermal model of the OTA over a night at float. None exists in Phase A, so this
  part of GB-OTA-010 is reported as not covered (not_run with the reason), never as passed.
verifies: [GB-OTA-010#night-thermal]
scenario:
  model: gigabit
metric: thermal_wfe_drift
conditions: {night_duration_h: 10.0}
assumptions:
  - A night at float of about 10 h (placeholder).
tags: [ota, thermal, not-covered]
