# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_01, values of cup_down_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 169733166079.18924 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.18231978215491515 N*m
  peak_moment_opposite: 0.3385938811448424 N*m
  linear_stiffness: 9.353744085719013 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 3784.9011839811214 N*m/rad
  damping: 3.147569965230446 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.003582907640750275 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0618629635316474 rad
  stiffness: 40.777751457880875 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.00024505252274505655 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.00024505252274505655 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.00024505252274505655 N*m*s/rad
lab_loads:
  gravity: 9.81 m/s^2
  offload_line_length: 1.83 m
provenance:
  source: bags/cup_down_01
  source_sha256: 6106bf159bb348e6ae3fa808f3827301de5ad6546e78ae5385c3518f12780e95
  data: synthetic
  model: ''
  hinge_set: calibrated tape_spring (4dof)
  software_version: origami_msgs_py 0.1.0, origami_sim 0.1.0, vicon_replay 0.1.0, origami_twin 0.1.0
  command_line: origami_twin.calibration.run.demo_twins
  created_utc: '2026-12-17T21:38:49+00:00'
  generator: origami_calibrate (origami_twin.calibration)
  variant: 4dof
  law: tape_spring
  trials:
  - name: cup_down_01
    bag: bags/cup_down_01
    sha256: 6106bf159bb348e6ae3fa808f3827301de5ad6546e78ae5385c3518f12780e95
    orientation: cup_down
  note: fitted to SYNTHETIC trials (origami_synth, labelled in each bag); the parameters have a known
    truth, see bags/README.md
parameters:
- parameter: tape_modulus_scale
  unit: '1'
  value: 0.8486658303959462
  sigma: 0.0424713321755086
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3
  unit: N*mm*s/rad
  value: 3.582907640750275
  sigma: 0.44335693750305843
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton
  unit: N*mm*s/rad
  value: 0.24505252274505654
  sigma: 0.31094743894000304
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_01]
  unit: deg
  value: 178.91381288640602
  sigma: 0.10309344205228504
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_01]
  unit: ms
  value: 2.783281762580962
  sigma: 1.1360325500180335
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.1226351121648444 rad
  release_offset: 0.002783281762580962 s
fit:
  cost: 71671.7133962903
  reduced_chi2: 223.82881109716922
  dof: 323
  sigma_includes_fixed:
  - tape_peak_to_steady
  - preload_onset
  - preload_stiffness
  - stop_stiffness
  - stop_damping
  simulations: 83
  penalised_candidates: 0
  wall_s: 8.24606016400503
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_01
    orientation: cup_down
    theta1_rmse_deg: 4.334530359075151
    deploy_measured_s: 0.5166396084371535
    deploy_predicted_s: 0.5167453570168223
    deploy_error_ms: 0.10574857966882956
    overshoot_measured_deg: -0.4299791789165715
    overshoot_predicted_deg: -0.8973939102259864
    position_rmse_mm: 4.663676823969839
