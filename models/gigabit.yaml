# GigaBIT Fine Guidance System model (1.35 m TMA, Phase A).
# Source: Voyer et al., SPIE 2024 (paper) and ../shared/docs/domain-notes.md. Values the
# paper does not give are Phase-A ASSUMPTIONS and say so next to them.
schema_version: 1
name: gigabit
description: >-
  GigaBIT FGS, Phase A: the SuperBIT FGS architecture scaled as the paper does (only the FSM
  natural frequency changes); optical layout and sensors inherited from SuperBIT until the
  GigaBIT FGS design exists.

# --- FSM dynamics ---------------------------------------------------------------------------
# The paper: "the natural frequency was multiplied by a factor of 1.5, resulting in a
# slightly slower response due to the expected larger FSM size". That sentence contradicts
# itself: x1.5 gives a FASTER response (omega 1050 rad/s, 2 % settling 5.7 ms); a larger
# mirror physically LOWERS the loaded resonance (f' = f0/sqrt(1 + I_M/I_0)), i.e. /1.5
# (466.7 rad/s, 12.8 ms). natural_frequency_scale.direction makes the choice explicit:
#   multiply -> the paper's literal x1.5 (default, as printed);  divide -> "slower".
# The report lists this choice among its assumptions.
fsm:
  damping_ratio: {x: 0.7, y: 0.7}
  natural_frequency_rad_s: {x: 700.0, y: 700.0}  # SuperBIT reference value
  natural_frequency_scale: {factor: 1.5, direction: multiply}
  cross_coupling: {x: -0.02, y: -0.02}
  range_mrad: 2.0
  range_reading: plus_minus

# --- LOS ray-trace layout -------------------------------------------------------------------
# ASSUMPTION (Phase A): GigaBIT's FGS layout is not designed yet; the paper scales only the
# FSM natural frequency, so the SuperBIT layout (calibrated to the paper's J, see
# superbit.yaml) and its FSC plate scale are kept.
los:
  chief_ray: {origin_m: [0.0, 0.0, 1.0], direction: [0.0, 0.0, -1.0]}
  surfaces:
    - name: fsm
      kind: mirror
      controlled: true
      point_m: [0.0, 0.0, 0.0]
      mount_deg: {alpha: 49.36255510934837, beta: 0.0}
    - name: pick_off
      kind: mirror
      point_m: [0.0, -0.09884275009207782, -0.015169401907624766]
      mount_deg: {alpha: -81.27488978130327, beta: 45.0}
    - name: fsc
      kind: detector
      point_m: [0.0689575, -0.09884275009207782, -0.015169401907624766]
      mount_deg: {alpha: 0.0, beta: -90.0, gamma: 171.27488980262868}
  plate_scale:
    reading: paper_table
    paper_table_arcsec_per_m: 38888.5
    focal_length_m: 5.5
  jacobian_step_rad: 1.0e-7
  nonlinearity_grid_points: 21

# @@section:disturbance@@ (balloon jitter; owned by the jitter/sensors work)

# @@section:sensors@@ (FSC and gyro; owned by the jitter/sensors work)

# @@section:control@@ (estimator, controllers, simulation rates; owned by the simulator work)

# @@section:telescope@@ (optical design for GB-OTA; owned by the optics work)
