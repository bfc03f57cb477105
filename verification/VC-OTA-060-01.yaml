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
  - Static WFE budget of the telescope model (Phase-A allocation, not a design value).
tags: [ota, strehl]
