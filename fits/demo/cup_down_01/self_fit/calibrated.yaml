# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_01, values of cup_down_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 202874070773.2573 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.14199018748444484 N*m
  peak_moment_opposite: 0.2636960624711119 N*m
  linear_stiffness: 11.180090394093945 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 2021.671337088934 N*m/rad
  damping: 1.511349340903263 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.004402738055467684 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.054323049512751 rad
  stiffness: 30.055372028196498 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.000865168304587956 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.000865168304587956 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.000865168304587956 N*m*s/rad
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
  created_utc: '2026-12-25T11:21:36+00:00'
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
  value: 1.0143703538662865
  sigma: 0.0007059783013026613
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3
  unit: N*mm*s/rad
  value: 4.402738055467684
  sigma: 0.020732283502748656
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton
  unit: N*mm*s/rad
  value: 0.865168304587956
  sigma: 0.00899858918765215
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_01]
  unit: deg
  value: 179.00771435320678
  sigma: 0.0036000793835198218
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_01]
  unit: ms
  value: -0.7654322665309292
  sigma: 0.07256187625105552
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.12427400193297 rad
  release_offset: -0.0007654322665309292 s
fit:
  cost: 189.5757802686348
  reduced_chi2: 1.2193475009112578
  dof: 323
  sigma_includes_fixed:
  - tape_peak_to_steady
  - preload_onset
  - preload_stiffness
  - stop_stiffness
  - stop_damping
  simulations: 44
  penalised_candidates: 0
  wall_s: 2.604050678999556
  engine:
    integrator: adaptive
    rtol: 1.0e-10
    step: 0.00025
    output_rate: 500.0
    project_outputs: false
  trials:
  - trial: cup_down_01
    orientation: cup_down
    theta1_rmse_deg: 0.03992018853584628
    deploy_measured_s: 0.5166396084371535
    deploy_predicted_s: 0.5166881730421818
    deploy_error_ms: 0.04856460502833393
    overshoot_measured_deg: -0.4299791789165715
    overshoot_predicted_deg: -0.4849287176226705
    position_rmse_mm: 0.11429587381737379
