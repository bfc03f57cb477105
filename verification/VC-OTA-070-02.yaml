id: VC-OTA-070-02
title: Throughput including the detector QE, 300-800 nm
description: The other reading of GB-OTA-070 (end to end, with the science detector's QE). Informative.
verifies: [GB-OTA-070]
scenario:
  model: gigabit
metric: throughput_min
conditions:
  include_detector_qe: true   # reading: throughput to detected photo-electrons
role: informative
assumptions:
  - Detector QE table of models/gigabit.yaml (a Phase-A choice of sensor).
tags: [ota, throughput, paper-reading]
