id: VC-OTA-030-03
title: Spectral coverage of the optics alone, short-wavelength edge
description: >-
  The other reading of GB-OTA-030 (the telescope's optics without the science detector, which
  Phase A has not chosen). Informative: the observatory's coverage includes its detector.
verifies: ["GB-OTA-030#short-edge"]
scenario:
  model: gigabit
metric: wavelength_min
conditions:
  min_relative_response: 0.1
  include_detector_qe: false   # reading: mirrors x dewar window only
role: informative
assumptions:
  - Coverage of mirrors x dewar window where their response is at least 10 % of its peak (tables of models/gigabit.yaml).
tags: [ota, spectral, paper-reading]
