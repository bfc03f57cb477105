id: VC-OTA-060-02
title: Strehl ratio including the GB-FGS-010 jitter allocation, 300-800 nm
description: >-
  The other reading of GB-OTA-060: static WFE and 30 mas RMS per-axis LOS jitter.
  Informative: it shows how far a 0.03 arcsec FGS allocation is from a 0.85 Strehl at 300 nm.
verifies: [GB-OTA-060]
scenario:
  model: gigabit
metric: strehl_ratio
conditions:
  statistic: worst
  include_jitter: true
  jitter: {source: allocation, value: 30 mas}
role: informative
assumptions:
  - Field dependence not modelled - the static WFE is the worst field point and the PSF is taken as uniform over the science camera FOV (models/gigabit.yaml assumption A-OTA-09), so "across the FOV" rests on that allocation.
  - Jitter = 30 mas RMS per axis (the whole GB-FGS-010 allocation).
tags: [ota, strehl, paper-reading]
