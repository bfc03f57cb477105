id: VC-OTA-020-01
title: Science camera FOV from the focal length and detector format
verifies: [GB-OTA-020]
scenario:
  model: gigabit
metric: field_of_view
assumptions:
  - Science camera pixel pitch, format, detector count and focal length from the telescope section of models/gigabit.yaml (Phase-A values).
tags: [ota, fov]
