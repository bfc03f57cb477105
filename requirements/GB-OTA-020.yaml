id: GB-OTA-020
title: Science camera field of view
statement: "Science camera active field of view (FOV): 0.18 degrees squared."
source: Voyer et al. 2024, table "Driving GigaBIT OTA and FGS requirements"
rationale: Wide-area imaging (cluster fields, streams) needs a large active FOV.
parents: [SCI-WL-01, SCI-SS-01, SCI-GP-01]
method: analysis
status: approved
tags: [ota, fov]
notes: The table gives a single value; it is read as a minimum (>= 0.18 deg2).
criteria:
  - id: fov
    metric: field_of_view
    operator: ">="
    threshold: 0.18 deg2
