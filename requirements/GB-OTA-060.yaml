id: GB-OTA-060
title: Strehl ratio over the FOV
statement: Strehl ratio greater than 0.85 over the science camera FOV.
source: Voyer et al. 2024, table "Driving GigaBIT OTA and FGS requirements"
rationale: Near-diffraction-limited image quality over the whole field.
parents: [SCI-WL-01, SCI-GC-01]
method: analysis
status: approved
tags: [ota, strehl, wfe]
notes: >-
  No wavelength is named: the criterion covers 300-800 nm, so the 300 nm edge binds. Whether
  pointing jitter counts is not stated: the verdict uses the OTA reading (static WFE only);
  the reading with the GB-FGS-010 jitter allocation is an informative case.
criteria:
  - id: strehl
    metric: strehl_ratio
    operator: ">"
    threshold: 0.85
    conditions: {band_nm: [300, 800]}
