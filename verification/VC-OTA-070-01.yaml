id: VC-OTA-070-01
title: Throughput of the optics (mirrors and filters), 300-800 nm
verifies: [GB-OTA-070]
scenario:
  model: gigabit
metric: throughput_min
conditions:
  include_detector_qe: false  # reading: "optical system" = mirrors + filters, no detector
assumptions:
  - Coating reflectance and filter transmission tables of models/gigabit.yaml; no contamination or ageing losses.
tags: [ota, throughput]
