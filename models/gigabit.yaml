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

# --- Balloon jitter (disturbance) -------------------------------------------------------
# ASSUMPTION (Phase A): GigaBIT flies the same gondola architecture, so the SuperBIT
# FGS-off jitter of the paper is the GigaBIT input disturbance (as the paper does).
# Synthetic residual telescope attitude (FGS off) built from the paper's flight analysis:
# pendulation line 0.4108 Hz (dominant, larger in y = the yaw-aligned axis), smaller lines
# near 0.31 and 0.6 Hz in y, a drift and a broadband floor (domain-notes §7.2). No SuperBIT
# FGS telemetry is public, so the component WEIGHTS below are a modelling assumption; only
# the total level (0.200"/0.400" RMS, paper "Simulation Results") and the peak frequencies
# come from the paper. Weights are relative RMS per gondola axis (yaw, pitch, roll); the
# generator scales pitch by one gain and yaw+roll by another so that the focal-plane std
# over calibration_window_s at calibration_elevation_deg equals target_rms_arcsec.
disturbance:
  # 40 deg: middle of GigaBIT's 20-60 deg range (GB-OTA-010). The 0.2"/0.4" calibration holds
  # HERE; at 20 deg / 60 deg yaw couples cos(E) into cross-elevation, so y changes physically.
  default_elevation_deg: 40.0
  calibration_elevation_deg: 40.0
  target_rms_arcsec: {x: 0.200, y: 0.400}    # paper: input jitter 200 mas (x), 400 mas (y)
  calibration_window_s: 300.0                # paper: 300 s exposure
  # expected: gains give the target in EXPECTATION (each seed scatters, as real flights do;
  #   honest for Monte Carlo statistics). exact: every realisation is rescaled to hit the
  #   target exactly at the calibration elevation (the paper's single-case reading).
  rms_normalisation: expected
  # Which focal-plane axis is elevation. The paper: y carries the pendulation "due to
  # alignment with the yaw direction", so y = cross-elevation (yaw), x = elevation (pitch).
  focal_plane_axes: x_el_y_xel
  lines:
    # paper: 0.4108 Hz. Q is an assumption: 50 (damping ratio 0.01; the thin air at float
    # damps the pendulum weakly). With Q = 30 the peak of one 840 s record scatters by
    # ~0.003 Hz rms, so the paper's 4-digit peak suggests a sharp line.
    - name: pendulation
      frequency_hz: 0.4108
      quality_factor: 50.0
      weight: {yaw: 1.0, pitch: 0.9, roll: 0.25}
    - name: side_low                         # paper: "around 0.31 Hz" in y
      frequency_hz: 0.31
      quality_factor: 20.0
      weight: {yaw: 0.35, pitch: 0.0, roll: 0.1}
    - name: side_high                        # paper: "around 0.6 Hz" in y
      frequency_hz: 0.6
      quality_factor: 20.0
      weight: {yaw: 0.45, pitch: 0.0, roll: 0.1}
  drift:                                     # paper: FSC "spectral leakage near 0 Hz ... drift"
    corner_hz: 0.005
    weight: {yaw: 0.25, pitch: 0.3, roll: 0.1}
  broadband:                                 # white floor up to 5 Hz (assumption)
    bandwidth_hz: 5.0
    weight: {yaw: 0.08, pitch: 0.1, roll: 0.05}
  # Varied disturbances (issue 22), INACTIVE here: scale 1 and every amplitude 0 are the
  # nominal model bit for bit (and its run keys); robust cases sample them through the
  # uncertainty section below (ASSUMPTION A-DIST-01: "present with amplitude 0").
  amplitude_scale: 1.0                       # x the calibrated source (the target std)
  extra_lines:                               # added on top of the calibrated spectrum
    - name: unmodelled
      frequency_hz: 0.15                     # between the load-train and pendulation modes
      quality_factor: 20.0
      rms_arcsec: {yaw: 0.0, pitch: 0.0, roll: 0.0}
  transients:
    - kind: pendulation_kick                 # rings at the pendulation line, tau = Q/(pi f)
      name: kick
      line: pendulation
      start_s: 100.0
      amplitude_arcsec: {yaw: 0.0, pitch: 0.0, roll: 0.0}
    - kind: gust                             # 1-cosine displacement pulse
      name: gust
      start_s: 150.0
      duration_s: 10.0
      amplitude_arcsec: {yaw: 0.0, pitch: 0.0, roll: 0.0}

# --- FGS sensors ------------------------------------------------------------------------
# ASSUMPTION (Phase A): SuperBIT's FSC and gyro are kept until the GigaBIT FGS exists.
sensors:
  # Focal-plane star cameras FSC1/FSC2 (paper: 10-20 Hz, FGS-off mean 12 Hz, 0.1703 "/px,
  # centroids on a 1/10-px grid). The two cameras share ONE frame schedule and the same true
  # centroid and differ by independent centroid noise ("closely matching curves").
  fsc:
    pixel_scale_arcsec_per_px: 0.1703
    quantum_px: 0.1
    mean_rate_hz: 12.0                        # FGS-off data: 10080 frames / 840 s
    min_rate_hz: 10.0
    max_rate_hz: 20.0
    period_concentration: 8.0                 # Beta(alpha+beta) of the period: assumption
    exposure_s: 0.05                          # not in the paper; <= 1/max_rate_hz
    latency_s: 0.06                           # exposure end -> delivery; assumption (~1 frame
                                              # from exposure middle, paper "zero-order hold")
    cameras:
      - {name: FSC1, centroid_noise_arcsec: 0.017}   # ~0.1 px, domain-notes §2.2 (assumption)
      - {name: FSC2, centroid_noise_arcsec: 0.017}
  # Rate gyro projected to the focal-plane axes. Paper: iXBlue gyros at 300 Hz, model not
  # given; defaults are Astrix-120-class (domain-notes §2.3). Bias drifts 0.01 "/s.
  gyro:
    rate_hz: 300.0
    arw_deg_per_sqrt_h: 0.002                 # -> 0.12 "/sqrt(s)
    bias_instability_deg_per_h: 0.01          # Gauss-Markov std (~1 "/s = 1 deg/h)
    bias_correlation_time_s: 300.0
    rate_random_walk_deg_per_h_per_sqrt_h: 0.0
    initial_bias_deg_per_h: {x: 0.01, y: -0.01}

# --- Estimator, controllers and simulation rates (issue 4) ---------------------------------
# Gains are loop-normalised: a controller turns the centroid error e (sky arcsec) into an
# arcsec-equivalent command v; the FSM command is u = v / J (rad), J from the LOS ray trace.
# The paper gives no gains: these are this model's tuning (assumptions), chosen for phase
# margin with the FSM at the 1 kHz controller rate.
control:
  base_rate_hz: 1000          # plant tick: exact ZOH at 1 ms (domain-notes §4: dt <= 1 ms)
  controller_rate_hz: 1000    # must divide base_rate_hz
  settle_s: 10.0              # start-up transient excluded; metrics over [settle_s, duration]
  default_controller: lqr
  default_sensors: fsc+gyro
  # Paper: phi_k = K_fgs e_k on the centroid estimate. The FSC sees the RESIDUAL (it sits
  # behind the FSM), so read literally (law: direct) the loop keeps 1/(1+K) of the jitter;
  # law: accumulate reads it as v_k = v_(k-1) - K e_k (an integrator). domain-notes §6.5.
  p:
    loop_gain: {x: 0.01, y: 0.01}          # K_fgs*J per update (dimensionless)
    law: accumulate
  # Discrete PID per axis (backward Euler), derivative filtered, back-calculation anti-windup.
  pid:
    kp: {x: 0.3, y: 0.3}                   # dimensionless
    ki_per_s: {x: 60.0, y: 60.0}           # 1/s
    kd_s: {x: 0.0005, y: 0.0005}           # s
    derivative_filter_s: 0.0005
    anti_windup_tracking_s: 0.01
  # LQI: dlqr on the ZOH FSM model (controller rate) + integral of the centroid error z.
  # Per-step cost q_integral z^2 + q_centroid c^2 + q_rate cdot^2 + r v^2 (image-plane units:
  # z arcsec*s, c arcsec, cdot arcsec/s, v arcsec). Paper prints K = -R^-1 B^T S with
  # u = -Kx: a sign typo; the standard K = +R^-1 B^T S is used (reported as a warning).
  lqr:
    q_integral_per_arcsec2_s2: {x: 1.0e+6, y: 1.0e+6}
    q_centroid_per_arcsec2: {x: 0.0, y: 0.0}
    q_rate_s2_per_arcsec2: {x: 0.0, y: 0.0}
    r_per_arcsec2: {x: 1.0, y: 1.0}
    anti_windup_tracking_s: 0.01
  # Kalman fusion of the 300 Hz gyro with delayed FSC frames (domain-notes §2.4). The paper's
  # "weighting term that reflects the confidence in the gyroscopes' data" has two readings:
  #   exact:   pseudo-measurement noise = gyro noise over the delay, with its cross-covariance
  #            with the propagated state (consistent: NEES inside chi^2 bounds);
  #   inflate: R~ = sigma_c^2 + N^2 (t_a - t_m), no cross term (literal; overconfident).
  estimator:
    gyro_weighting: exact
    delay_handling: pseudo_measurement     # or: ignore (treat frames as current; baseline)
    arw_scale: 1.0                         # filter's noise figures / the sensor model's
    # 2, not 1: the filter models the gyro bias as a random walk while the sensor model has
    # Gauss-Markov bias instability + rate random walk, and 300 Hz samples land on the next
    # 1 kHz tick. With 1.0 the joint NEES over 310 s is ~2.4 (bias NEES ~1.35: overconfident),
    # also at a 1200 Hz base rate where gyro samples align with ticks and with frames pending
    # together handled exactly, so the bias-model mismatch dominates. Doubling the filter's bias walk makes it consistent (NEES ~2.0, inside the
    # 99 % chi^2 bounds): tests/test_estimation_kalman.py.
    bias_walk_scale: 2.0
    centroid_noise_scale: 1.0
    initial_centroid_sigma_arcsec: 1.0
    initial_bias_sigma_arcsec_per_s: 0.05  # covers the 0.01 "/s initial bias

# --- Optical telescope assembly (GB-OTA), issue 6 -------------------------------------------
# Paper: 1.35 m TMA, 0.1" resolution, 0.18 deg^2 FOV, 300-800 nm, elevation 20-60 deg, and the
# GB-OTA-050/060/070 limits. Everything else is a Phase-A ASSUMPTION, listed under
# telescope.assumptions with its source (the verification report prints that list).
telescope:
  aperture_diameter_m: 1.35        # paper
  aperture_alternatives_m: [1.30]  # collaboration exposure calculator and Benton's talk
  # ASSUMPTION A-OTA-01: not in the paper. The collaboration calculator says "obscuration 0.3"
  # without saying linear or area; reading: linear -> eps = 0.30, area -> eps = sqrt(0.3) = 0.548.
  central_obscuration: {value: 0.30, reading: linear}
  # ASSUMPTION A-OTA-02: static WFE allocation over the FOV (worst field point), chosen below
  # the 19.2 nm RMS that GB-OTA-060 allows at 300 nm (domain-notes §5.3). Not a design value.
  static_wfe_rms_nm: 15.0
  # ASSUMPTION A-OTA-03: WFE modelled as a Gaussian-correlated random phase screen with this
  # correlation length (D/10, mid-spatial-frequency figure error); sets how much of the WFE
  # loss broadens the core (long lengths) rather than scattering into a halo (short lengths).
  wfe_correlation_length_m: 0.135
  # ASSUMPTION A-OTA-04: gravity sag is not modelled (placeholder, 0 nm).
  gravity_sag: {wfe_rms_nm_per_unit_cos: 0.0, reference_elevation_deg: 40.0}
  elevation_range_deg: [20.0, 60.0]  # GB-OTA-010 (paper)
  # ASSUMPTION A-OTA-05: 16 IMX455-class sensors (3.76 um, 9568 x 6380) at 0.05"/px, i.e.
  # f = 206265 * 3.76 um / 0.05" = 15.511 m (f/11.5): 0.98 Gpx ("Gigapixel"), 0.188 deg^2.
  # The collaboration calculator's 0.1"/px would be f = 7.756 m with 4 sensors (same FOV).
  focal_length_m: 15.511
  science_camera:
    pixel_pitch_um: 3.76
    format_px: {x: 9568, y: 6380}
    detector_count: 16
  # Design data: the band the optical design is specified for (the paper: "spectral coverage
  # between 300 and 800 nm"). The GB-OTA-030 verdict does not use it: the coverage is computed
  # from the tables below (response >= a stated fraction of its peak), which end at 800 nm.
  design_band_nm: [300.0, 800.0]
  coatings:
    al_mcpeak:   # bare evaporated Al, normal incidence, from McPeak et al. 2015 n,k
      source: "McPeak+2015 (ACS Photonics 2, 326) via refractiveindex.info; domain-notes §5.5"
      wavelength_nm: [300, 325, 350, 375, 400, 450, 500, 550, 600, 650, 700, 750, 800]
      reflectance: [0.926, 0.925, 0.925, 0.925, 0.924, 0.922, 0.919, 0.916, 0.911, 0.904,
                    0.895, 0.882, 0.860]
  # ASSUMPTION A-OTA-06: five Al surfaces in the science path (TMA M1-M3, FSM, fold);
  # Al is needed on every surface because of the 300 nm edge (silver: R = 0.17 at 300 nm).
  mirrors:
    - {name: M1, coating: al_mcpeak}
    - {name: M2, coating: al_mcpeak}
    - {name: M3, coating: al_mcpeak}
    - {name: FSM, coating: al_mcpeak}
    - {name: fold, coating: al_mcpeak}
  # ASSUMPTION A-OTA-07: one AR-coated dewar window, flat 0.98 (no band filter counted).
  filter:
    name: dewar_window
    source: "Phase-A assumption (AR-coated fused silica, ~1 % per face)"
    wavelength_nm: [300.0, 800.0]
    transmission: [0.98, 0.98]
  # ASSUMPTION (Phase A): the science detector is not chosen. QE of the KAI CCD curve used by
  # the SuperBIT collaboration (data/kai_20952/kai_20952_QE.csv), recovered from
  # domain-notes §5.5 as (Al^5 x QE) / Al^5. Counted in GB-OTA-070 only when the
  # verification case sets include_detector_qe (see fgs_verify.optics.throughput).
  detector_qe:
    name: kai_ccd
    source: "superbit-collaboration/py_exposure_calculator kai_20952_QE.csv via domain-notes §5.5"
    wavelength_nm: [300, 325, 350, 375, 400, 450, 500, 550, 600, 650, 700, 750, 800]
    qe: [0.009, 0.120, 0.300, 0.334, 0.380, 0.423, 0.442, 0.432, 0.418, 0.373, 0.297, 0.233,
         0.174]
  # GB-OTA-050 benchmark table (paper): PSF FWHM <= limit across each band and the FOV.
  fwhm_benchmarks:
    - {band_nm: [300, 350], fwhm_max_arcsec: 0.075}
    - {band_nm: [350, 400], fwhm_max_arcsec: 0.08}
    - {band_nm: [400, 600], fwhm_max_arcsec: 0.09}
    - {band_nm: [600, 800], fwhm_max_arcsec: 0.13}
  strehl_min: 0.85               # GB-OTA-060 (paper); whether jitter counts is not stated
  psf:
    wavelength_samples: 9        # wavelengths per band, evenly spaced, edges included
    spectral_weighting: flat_photon  # unit-energy mono PSFs, equal photons per nm
  assumptions:
    - {id: A-OTA-01, text: "central obscuration 0.30 read as a linear ratio", source: "superbit-collaboration/py_exposure_calculator mission.py (GigaBIT entry)"}
    - {id: A-OTA-02, text: "static WFE 15 nm RMS over the FOV", source: "Phase-A allocation below the GB-OTA-060 limit at 300 nm (domain-notes §5.3)"}
    - {id: A-OTA-03, text: "WFE as a Gaussian-correlated phase screen, correlation length 0.135 m (D/10)", source: "modelling assumption (ensemble-average OTF, Goodman, Statistical Optics)"}
    - {id: A-OTA-04, text: "gravity-sag WFE 0 nm at every elevation (placeholder)", source: "no structural model in Phase A (domain-notes §5.6)"}
    - {id: A-OTA-05, text: "16 x 9568x6380 px sensors, 3.76 um pitch, f = 15.511 m (0.05 arcsec/px)", source: "IMX455-class sensor as in SuperBIT 2023 (domain-notes §2.1, §5.4)"}
    - {id: A-OTA-06, text: "5 bare-Al mirrors in the science path (TMA + FSM + fold)", source: "domain-notes §5.5 (McPeak 2015 Al)"}
    - {id: A-OTA-07, text: "dewar window transmission 0.98, no band filter", source: "Phase-A assumption"}
    - {id: A-OTA-08, text: "detector QE = SuperBIT collaboration KAI CCD curve", source: "kai_20952_QE.csv via domain-notes §5.5"}
    - {id: A-OTA-09, text: "PSF uniform over the FOV (the WFE budget is the worst field point); detector pixel not convolved", source: "modelling assumption"}
# --- Parameter pedigree (issue 21): where each value comes from ---------------------------
# paper: the source paper; datasheet: a vendor-class figure; assumption: everything not
# listed. `fgs-verify identify` adds `identified` records with their source data.
pedigree:
  default: assumption
  parameters:
    fsm.damping_ratio: {pedigree: paper, source: "paper, Table 'State-space model parameter values'"}
    fsm.natural_frequency_rad_s: {pedigree: paper, source: "SuperBIT reference value (paper Table)"}
    fsm.natural_frequency_scale: {pedigree: paper, source: "paper: natural frequency x1.5 (direction: a named reading)"}
    fsm.cross_coupling: {pedigree: paper, source: "paper, Table 'State-space model parameter values'"}
    fsm.range_mrad: {pedigree: paper, source: "paper, Table (theta, phi in [-2, 2] mrad)"}
    los.plate_scale.paper_table_arcsec_per_m: {pedigree: paper, source: "paper, Table J"}
    disturbance.lines.0.frequency_hz: {pedigree: paper, source: "paper, flight data analysis (0.4108 Hz)"}
    disturbance.lines.1.frequency_hz: {pedigree: paper, source: "paper, 'around 0.31 Hz'"}
    disturbance.lines.2.frequency_hz: {pedigree: paper, source: "paper, 'around 0.6 Hz'"}
    disturbance.target_rms_arcsec: {pedigree: paper, source: "paper, Simulation Results (200/400 mas)"}
    disturbance.calibration_window_s: {pedigree: paper, source: "paper, 300 s exposure"}
    sensors.fsc.pixel_scale_arcsec_per_px: {pedigree: paper, source: "paper, 0.1703 arcsec/px"}
    sensors.fsc.quantum_px: {pedigree: paper, source: "paper, 1/10-px centroid grid"}
    sensors.fsc.mean_rate_hz: {pedigree: paper, source: "paper, 10080 frames / 840 s"}
    sensors.fsc.min_rate_hz: {pedigree: paper, source: "paper, 10-20 Hz"}
    sensors.fsc.max_rate_hz: {pedigree: paper, source: "paper, 10-20 Hz"}
    sensors.gyro.rate_hz: {pedigree: paper, source: "paper, iXBlue gyros at 300 Hz"}
    sensors.gyro.arw_deg_per_sqrt_h: {pedigree: datasheet, source: "Astrix-120-class, domain-notes §2.3"}
    sensors.gyro.bias_instability_deg_per_h: {pedigree: datasheet, source: "Astrix-120-class, domain-notes §2.3"}
    telescope.aperture_diameter_m: {pedigree: paper, source: "paper: a 1.35 m telescope (1.30 m in the collaboration's calculator)"}
    telescope.coatings: {pedigree: datasheet, source: "McPeak+2015 n,k"}
    telescope.detector_qe: {pedigree: datasheet, source: "kai_20952_QE.csv"}
    telescope.fwhm_benchmarks: {pedigree: paper, source: "GB-OTA-050 table"}
    telescope.strehl_min: {pedigree: paper, source: "GB-OTA-060"}

# --- Uncertainty of the Phase-A assumptions (issue 22) -------------------------------------
# Beside the nominal values above: which fields are uncertain and how much. Nominal runs do
# not read this section; robust verification cases sample it. Every spread is an ASSUMPTION
# until identified from data (`fgs-verify identify` writes `identified:` intervals).
uncertainty:
  parameters:
    - path: fsm.natural_frequency_rad_s.x
      normal: {sd_relative: 0.10}
      source: "assumption: +-10 % (1 sigma) on the loaded resonance of a larger mirror"
    - path: fsm.natural_frequency_rad_s.y
      normal: {sd_relative: 0.10}
      source: "assumption: +-10 % (1 sigma) on the loaded resonance of a larger mirror"
    - path: fsm.damping_ratio.x
      normal: {sd: 0.1, min: 0.3, max: 1.0}
      source: "assumption: piezo stage damping not measured (paper: 0.7)"
    - path: fsm.damping_ratio.y
      normal: {sd: 0.1, min: 0.3, max: 1.0}
      source: "assumption: piezo stage damping not measured (paper: 0.7)"
    - path: sensors.gyro.arw_deg_per_sqrt_h
      log_normal: {sd_factor: 1.5}
      source: "assumption: a datasheet ARW is typical, not guaranteed (Astrix-120 class)"
    - path: sensors.gyro.bias_instability_deg_per_h
      log_normal: {sd_factor: 2.0}
      source: "assumption: bias stability varies with temperature at float"
    - path: sensors.fsc.latency_s
      uniform: {min: 0.04, max: 0.085}
      source: "assumption: ~1 frame at 12-20 Hz (paper: 'zero-order hold' latency)"
    - path: sensors.fsc.cameras.0.centroid_noise_arcsec
      log_normal: {sd_factor: 1.5}
      source: "assumption: centroid noise depends on the guide star's brightness"
    - path: sensors.fsc.cameras.1.centroid_noise_arcsec
      log_normal: {sd_factor: 1.5}
      source: "assumption: centroid noise depends on the guide star's brightness"
    - path: disturbance.lines.0.frequency_hz
      uniform: {min: 0.35, max: 0.45}
      source: "paper: 0.4108 Hz in the 2023 flight; another payload and flight train differ"
    - path: disturbance.target_rms_arcsec.x
      log_normal: {sd_factor: 1.4}
      source: "paper: 200 mas (x) in one 300 s case; other nights and elevations differ"
    - path: disturbance.target_rms_arcsec.y
      log_normal: {sd_factor: 1.4}
      source: "paper: 400 mas (y) in one 300 s case; other nights and elevations differ"
    # --- the disturbance scenario set (issue 22): every entry under the prefix `disturbance.`
    # Line frequencies and Q (the lines' -3 dB widths f/Q); the pendulation's share of y.
    - path: disturbance.lines.0.quality_factor
      uniform: {min: 15.0, max: 100.0}
      source: "assumption: Q = 50 chosen for the paper's sharp 0.4108 Hz peak; domain-notes §7.2 gives Q 10-30"
    - path: disturbance.lines.0.weight.yaw
      uniform: {relative: 0.5}
      source: "assumption: the pendulation's share of the y (yaw) jitter, not measured (weights are relative)"
    - path: disturbance.lines.1.frequency_hz
      uniform: {min: 0.28, max: 0.34}
      source: "paper: a smaller peak 'around 0.31 Hz' in y"
    - path: disturbance.lines.1.quality_factor
      uniform: {min: 10.0, max: 40.0}
      source: "assumption: side-line Q 20; domain-notes §7.2 gives Q 10-30"
    - path: disturbance.lines.2.frequency_hz
      uniform: {min: 0.55, max: 0.65}
      source: "paper: a smaller peak 'around 0.6 Hz' in y"
    - path: disturbance.lines.2.quality_factor
      uniform: {min: 10.0, max: 40.0}
      source: "assumption: side-line Q 20; domain-notes §7.2 gives Q 10-30"
    # Amplitude scale: the whole calibrated source (common to both axes; target_rms_arcsec.*
    # above spread each axis: a case sampling both counts the level's spread twice).
    - path: disturbance.amplitude_scale
      uniform: {min: 0.5, max: 2.0}
      source: "issue 22: 'the jitter twice as strong'; half to twice the one 2023 flight case"
    # An extra, unmodelled line (nominal amplitude 0: absent).
    - path: disturbance.extra_lines.0.frequency_hz
      uniform: {min: 0.05, max: 1.0}
      source: "assumption: anywhere from the load-train mode (~0.056 Hz, 79 m) to the paper's 1 Hz limit"
    - path: disturbance.extra_lines.0.quality_factor
      uniform: {min: 5.0, max: 50.0}
      source: "assumption: as broad or as sharp as the modelled lines"
    - path: disturbance.extra_lines.0.rms_arcsec.yaw
      uniform: {min: 0.0, max: 0.15}
      source: "assumption: up to the RMS of the smaller side lines on yaw (0.15-0.2 arcsec), which the paper's FFT shows"
    - path: disturbance.extra_lines.0.rms_arcsec.pitch
      uniform: {min: 0.0, max: 0.1}
      source: "assumption: up to half the pendulation's RMS on pitch (0.19 arcsec)"
    # A pendulation kick (nominal amplitude 0): rings at lines.0's frequency, decays with its Q.
    - path: disturbance.transients.0.amplitude_arcsec.yaw
      uniform: {min: 0.0, max: 1.0}
      source: "assumption: up to ~1.6x the steady pendulation amplitude on yaw (RMS 0.43 arcsec -> 0.61 arcsec)"
    - path: disturbance.transients.0.start_s
      uniform: {min: 10.0, max: 300.0}
      source: "assumption: any time in a 310 s exposure after the 10 s settling"
    # A gust (nominal amplitude 0): a 1-cosine displacement of the gondola.
    - path: disturbance.transients.1.amplitude_arcsec.yaw
      uniform: {min: 0.0, max: 1.0}
      source: "assumption: a displacement up to 2.5x the y jitter RMS (0.4 arcsec)"
    - path: disturbance.transients.1.amplitude_arcsec.pitch
      uniform: {min: 0.0, max: 0.5}
      source: "assumption: up to 2.5x the x jitter RMS (0.2 arcsec)"
    - path: disturbance.transients.1.start_s
      uniform: {min: 10.0, max: 300.0}
      source: "assumption: any time in a 310 s exposure after the 10 s settling"
    - path: disturbance.transients.1.duration_s
      uniform: {min: 2.0, max: 30.0}
      source: "assumption: from a pendulation period (2.4 s) to a load-train period scale (18 s) and beyond"
