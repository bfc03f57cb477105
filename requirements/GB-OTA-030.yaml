id: GB-OTA-030
title: Wavelength coverage 300-800 nm
statement: >-
  Wavelength Coverage: The observatory spectral coverage shall extend from 300 nm to 800 nm.
source: Voyer et al. 2024, table "Driving GigaBIT OTA and FGS requirements"
rationale: Near-UV to near-IR coverage for photometric redshifts and stellar populations.
parents: [SCI-WL-01, SCI-COSMO-01, SCI-GC-01, SCI-GP-01]
method: analysis
status: approved
tags: [ota, spectral]
criteria:
  - id: short-edge
    description: coverage reaches down to 300 nm
    metric: wavelength_min
    operator: "<="
    threshold: 300 nm
  - id: long-edge
    description: coverage reaches up to 800 nm
    metric: wavelength_max
    operator: ">="
    threshold: 800 nm
