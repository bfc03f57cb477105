id: GB-OTA-010
title: Operating conditions (night at float, elevation 20-60 deg)
statement: >-
  Operating Conditions: Maintain optical performance throughout night at float, and over an
  elevation range of 20 to 60 degrees.
source: Voyer et al. 2024, table "Driving GigaBIT OTA and FGS requirements"
rationale: >-
  Science targets are observed over the whole night and at any elevation the gondola can
  reach; image quality must not depend on either.
parents: [SCI-WL-01, SCI-GC-01, SCI-SS-01, SCI-GW-01, SCI-GP-01]
method: analysis
status: approved
tags: [ota, environment, elevation]
notes: >-
  "Optical performance" is read as the FGS stability (GB-FGS-010) and the PSF benchmark of
  the binding band (GB-OTA-050, 400-600 nm, where diffraction alone nearly reaches the
  limit), both over the elevation sweep 20/40/60 deg; the stability is judged at each
  elevation with the same confidence rule as GB-FGS-010 (one case per elevation), never as a
  bare percentile pooled over elevations. The night-at-float (thermal) part needs a thermal
  model that does not exist in Phase A: it is reported not covered, never passed.
criteria:
  - id: elevation-los
    description: >-
      GB-FGS-010's stability at each elevation of 20-60 deg: RPE over 310 s, larger axis,
      < 30 mas for 95 % of exposures with 90 % confidence, judged per elevation
    metric: pointing_index
    index: RPE
    window_s: 310
    axis: both-max
    interpretation: mixed
    probability: 0.95
    confidence: 0.90
    operator: "<"
    threshold: 30 mas
  - id: elevation-psf
    description: PSF FWHM of the binding band (400-600 nm) over 20-60 deg elevation
    metric: psf_fwhm
    operator: "<="
    threshold: 0.09 arcsec
    conditions: {band_nm: [400, 600]}
  - id: night-thermal
    description: >-
      WFE drift over a night at float. PLACEHOLDER allocation (not in the paper): 10 nm RMS,
      about half the static budget that keeps Strehl > 0.85 at 300 nm; TBD by the thermal
      analysis.
    metric: thermal_wfe_drift
    operator: "<="
    threshold: 10 nm
