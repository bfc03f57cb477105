id: VC-OTA-050-02
title: PSF FWHM 350-400 nm, worst wavelength, with the GB-FGS-010 jitter allocation
description: >-
  Diffraction PSF of the GigaBIT aperture with its static WFE, convolved with an isotropic
  Gaussian jitter of 30 mas per axis (GB-FGS-010's allocation, used in full), at the worst
  wavelength of the band.
verifies: ["GB-OTA-050#psf-350-400"]
scenario:
  model: gigabit
metric: psf_fwhm
conditions:
  statistic: worst            # reading: the benchmark holds at every wavelength of the band
  jitter: {source: allocation, value: 30 mas}
assumptions:
  - Field dependence not modelled - the static WFE is the worst field point and the PSF is taken as uniform over the science camera FOV (models/gigabit.yaml assumption A-OTA-09), so "across the FOV" rests on that allocation.
  - Jitter = 30 mas RMS per axis, the whole GB-FGS-010 allocation (no other image motion).
  - Aperture, central obscuration and static WFE from models/gigabit.yaml (GigaBIT obscuration not given by the paper).
tags: [ota, psf]
