id: VC-OTA-050-05
title: PSF FWHM 400-600 nm, band-averaged PSF reading
description: >-
  The other reading of GB-OTA-050 for the binding band: the FWHM of the flux-weighted
  polychromatic PSF over 400-600 nm instead of the worst wavelength. Informative.
verifies: ["GB-OTA-050#psf-400-600"]
scenario:
  model: gigabit
metric: psf_fwhm
conditions:
  statistic: band_average     # reading: the benchmark holds for the band's PSF
  jitter: {source: allocation, value: 30 mas}
role: informative
assumptions:
  - Field dependence not modelled - the static WFE is the worst field point and the PSF is taken as uniform over the science camera FOV (models/gigabit.yaml assumption A-OTA-09), so "across the FOV" rests on that allocation.
  - Flat photon spectrum across the band (telescope.psf.spectral_weighting in the model).
  - Jitter = 30 mas RMS per axis (GB-FGS-010 allocation).
tags: [ota, psf, paper-reading]
