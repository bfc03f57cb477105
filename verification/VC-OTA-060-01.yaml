id: VC-OTA-060-01
title: Strehl ratio of the OTA, static WFE only, 300-800 nm
description: >-
  The OTA reading of GB-OTA-060: Strehl from the static wavefront-error budget alone, at the
  worst wavelength in 300-800 nm (the 300 nm edge binds).
verifies: [GB-OTA-060]
scenario:
  model: gigabit
metric: strehl_ratio
conditions:
  statistic: worst
  include_jitter: false
assumptions:
  - Field dependence not modelled - the static WFE is the worst field point and the PSF is taken as uniform over the science camera FOV (models/gigabit.yaml assumption A-OTA-09), so "across the FOV" rests on that allocation.
  - Static WFE budget of the telescope model (Phase-A allocation, not a design value).
tags: [ota, strehl]
