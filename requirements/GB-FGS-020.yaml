id: GB-FGS-020
title: Pointing requirement over 310 s exposures
statement: Meet pointing requirement for exposures of at least 310 seconds.
source: Voyer et al. 2024, table "Driving GigaBIT OTA and FGS requirements"
rationale: Long single exposures (SuperBIT flew 300 s) set the drift the FGS must hold.
parents: [GB-FGS-010]
method: analysis
status: approved
tags: [fgs, pointing, exposure]
notes: >-
  Read as: GB-FGS-010 holds over every exposure of 310 s or longer, in the same ECSS terms
  (RPE, both axes, P_C = 95 % at 90 % confidence, mixed interpretation; drift terms such as
  gyro bias count inside the window), tested at the required 310 s and past it at 400 s.
  (An earlier reading, "the evaluation window is at least 310 s", judged the case's own
  duration - settle, a value that could not fail.)
criteria:
  - id: longer-exposure
    description: >-
      "At least 310 s" tested past the required length: GB-FGS-010's stability over 400 s
      exposures, RPE, larger axis, < 30 mas for 95 % of exposures with 90 % confidence
    metric: pointing_index
    index: RPE
    window_s: 400
    axis: both-max
    interpretation: mixed
    probability: 0.95
    confidence: 0.90
    operator: "<"
    threshold: 30 mas
  - id: stability
    description: >-
      GB-FGS-010's stability over 310 s windows: RPE, larger axis, < 30 mas for 95 % of
      exposures with 90 % confidence
    metric: pointing_index
    index: RPE
    window_s: 310
    axis: both-max
    interpretation: mixed
    probability: 0.95
    confidence: 0.90
    operator: "<"
    threshold: 30 mas
