id: GB-OTA-070
title: Optical throughput
statement: >-
  Throughput of optical system to exceed 0.40 across the full wavelength range and FOV.
source: Voyer et al. 2024, table "Driving GigaBIT OTA and FGS requirements"
rationale: Signal-to-noise ratio for faint sources.
parents: [SCI-WL-01, SCI-COSMO-01, SCI-GW-01]
method: analysis
status: approved
tags: [ota, throughput]
notes: >-
  Whether "optical system" includes the detector QE is not stated: the verdict uses the
  optics-only reading (mirrors and filters); the reading with QE is an informative case.
criteria:
  - id: throughput
    metric: throughput_min
    operator: ">"
    threshold: 0.40
    conditions: {band_nm: [300, 800]}
