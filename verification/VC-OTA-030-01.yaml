id: VC-OTA-030-01
title: Spectral coverage, short-wavelength edge
verifies: ["GB-OTA-030#short-edge"]
scenario:
  model: gigabit
metric: wavelength_min
assumptions:
  - Coverage = the band where every science-path coating, filter and the detector are tabulated (models/gigabit.yaml).
tags: [ota, spectral]
