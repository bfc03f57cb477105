id: GB-OTA-050
title: PSF FWHM benchmarks per wavelength band
statement: >-
  Meet or exceed the following Point Spread Function (PSF) full width at half maximum (FWHM)
  benchmark values across the FOV of the science camera: 300 to 350 nm <= 0.075 arcsec;
  350 to 400 nm <= 0.08 arcsec; 400 to 600 nm <= 0.09 arcsec; 600 to 800 nm <= 0.13 arcsec.
source: Voyer et al. 2024, table "Driving GigaBIT OTA and FGS requirements"
rationale: >-
  Resolution for weak-lensing shape measurement; the benchmark is close to the diffraction
  limit of a 1.35 m aperture, so it shares one jitter budget with GB-FGS-010.
parents: [SCI-WL-01, SCI-COSMO-01, SCI-GC-01]
method: analysis
status: approved
tags: [ota, psf, resolution]
notes: >-
  Ambiguities (domain notes section 10): whether the benchmark holds at the worst wavelength
  of a band or for the band-averaged PSF (cases state the reading); the central obscuration
  of GigaBIT is not given (a model value).
criteria:
  - id: psf-300-350
    metric: psf_fwhm
    operator: "<="
    threshold: 0.075 arcsec
    conditions: {band_nm: [300, 350]}
  - id: psf-350-400
    metric: psf_fwhm
    operator: "<="
    threshold: 0.08 arcsec
    conditions: {band_nm: [350, 400]}
  - id: psf-400-600
    metric: psf_fwhm
    operator: "<="
    threshold: 0.09 arcsec
    conditions: {band_nm: [400, 600]}
  - id: psf-600-800
    metric: psf_fwhm
    operator: "<="
    threshold: 0.13 arcsec
    conditions: {band_nm: [600, 800]}
