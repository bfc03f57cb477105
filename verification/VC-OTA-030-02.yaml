id: VC-OTA-030-02
title: Spectral coverage, long-wavelength edge
verifies: ["GB-OTA-030#long-edge"]
scenario:
  model: gigabit
metric: wavelength_max
assumptions:
  - Coverage = the band where every science-path coating, filter and the detector are tabulated (models/gigabit.yaml).
tags: [ota, spectral]
