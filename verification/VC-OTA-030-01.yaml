id: VC-OTA-030-01
title: Spectral coverage, short-wavelength edge
verifies: ["GB-OTA-030#short-edge"]
scenario:
  model: gigabit
metric: wavelength_min
conditions:
  min_relative_response: 0.1   # coverage = response >= 10 % of the peak (FS-1037C 'passband')
  include_detector_qe: true    # the observatory's response: mirrors x window x detector QE
assumptions:
  - >-
    Coverage = the wavelengths where the end-to-end response (mirrors x dewar window x detector
    QE) is at least 10 % of its peak, computed from the tables of models/gigabit.yaml; a
    wavelength outside a table has no stated response and is not covered (FS-1037C 'passband':
    band limits at a stated fraction of the peak; 0.5 would be the half-power passband).
  - The detector QE is the Phase-A placeholder curve (SuperBIT collaboration KAI CCD).
tags: [ota, spectral]
