# SuperBIT Fine Guidance System model (0.5 m telescope, 2023 flight 728NT).
# Source: Voyer et al., "From SuperBIT to GigaBIT", SPIE 2024 (paper), Table "State-space
# model parameter values", and ../shared/docs/domain-notes.md §3-§4.
schema_version: 1
name: superbit
description: >-
  SuperBIT FGS: 3-inch flat FSM on a PI S-340 piezo tip/tilt platform, pick-off mirror and
  focal-plane star camera (FSC). Plant parameters are the paper's Table values.

# --- FSM dynamics (paper, Table "State-space model parameter values") -------------------
fsm:
  damping_ratio: {x: 0.7, y: 0.7}              # zeta_x, zeta_y
  natural_frequency_rad_s: {x: 700.0, y: 700.0} # omega_x, omega_y
  natural_frequency_scale: {factor: 1.0, direction: multiply}
  cross_coupling: {x: -0.02, y: -0.02}         # A_x, A_y
  # The Table gives theta, phi in [-2, +2] mrad; the text calls it a "2 mrad throw", which
  # could mean ±1 mrad. range_reading picks one: plus_minus -> ±2 mrad, total_throw -> ±1 mrad.
  range_mrad: 2.0
  range_reading: plus_minus

# --- LOS ray-trace layout ----------------------------------------------------------------
# SuperBIT's opto-mechanical drawing is not public. This layout is CALIBRATED so that the
# ray trace reproduces the paper's J = diag(0.337915, 0.220074) m/rad (off-diagonal terms
# < 1e-9 m/rad); see domain-notes §3.2. Convention A (control about mirror-local axes):
#   J_x = 2 L, J_y = 2 L cos(alpha)  ->  L = 0.1689575 m, alpha = arccos(0.220074/0.337915).
# Frame: chief ray along -z, hits the FSM at the origin; pick-off flat 0.100 m downstream
# (45 deg fold out of the plane of incidence, towards +x); FSC plane 0.0689575 m after it,
# normal to the chief ray; FSC axes rotated (gamma) so that e_x || dc/dtheta.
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
  # Sky arcsec per metre on the FSC. paper_table: 13141 "/rad / 0.337915 m/rad = 38 888.5 "/m
  # (f_eff = 5.304 m); focal_length: 206265 / 5.5 m = 37 503 "/m (collaboration code).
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
