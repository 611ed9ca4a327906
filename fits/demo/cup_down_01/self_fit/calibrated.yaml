# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_01, values of cup_down_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 143536572305.05457 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.143097956496508 N*m
  peak_moment_opposite: 0.2657533477792292 N*m
  linear_stiffness: 7.910088495352698 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 4199.072578080815 N*m/rad
  damping: 2.9284353236879115 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.001917142441292892 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.05892658705726 rad
  stiffness: 36.45401506118942 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 3.7591625496070096e-06 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 3.7591625496070096e-06 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 3.7591625496070096e-06 N*m*s/rad
lab_loads:
  gravity: 9.81 m/s^2
  offload_line_length: 1.83 m
provenance:
  source: bags/cup_down_01
  source_sha256: 9ecbbc5dbbd0e95c591a5c34c35228108f96c9abf310857675188ce9bfab0b68
  data: synthetic
  model: ''
  hinge_set: calibrated tape_spring (4dof)
  software_version: origami_msgs_py 0.1.0, origami_sim 0.1.0, vicon_replay 0.1.0, origami_twin 0.1.0
  command_line: origami_twin.calibration.run.demo_twins
  created_utc: '2026-12-17T17:32:52+00:00'
  generator: origami_calibrate (origami_twin.calibration)
  variant: 4dof
  law: tape_spring
  trials:
  - name: cup_down_01
    bag: bags/cup_down_01
    sha256: 9ecbbc5dbbd0e95c591a5c34c35228108f96c9abf310857675188ce9bfab0b68
    orientation: cup_down
  note: fitted to SYNTHETIC trials (origami_synth, labelled in each bag); the parameters have a known
    truth, see bags/README.md
parameters:
- parameter: tape_modulus_scale
  unit: '1'
  value: 0.7176828615252728
  sigma: 0.004341249110302593
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3
  unit: N*mm*s/rad
  value: 1.917142441292892
  sigma: 0.224500344642624
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton
  unit: N*mm*s/rad
  value: 0.0037591625496070096
  sigma: 0.09767349435095776
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_01]
  unit: deg
  value: 178.99742707619018
  sigma: 0.016503512611317255
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_01]
  unit: ms
  value: 1.8929536825909379
  sigma: 0.34775537448715693
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.1240944550779655 rad
  release_offset: 0.001892953682590938 s
fit:
  cost: 13681.664407026205
  reduced_chi2: 166.8067392167909
  dof: 323
  simulations: 83
  penalised_candidates: 0
  wall_s: 11.816507941002783
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_01
    orientation: cup_down
    theta1_rmse_deg: 0.78930563835177
    deploy_measured_s: 0.5166453505531322
    deploy_predicted_s: 0.5159987375702509
    deploy_error_ms: -0.6466129828812672
    overshoot_measured_deg: -0.4406183447360336
    overshoot_predicted_deg: -0.9967896435966406
    position_rmse_mm: 0.8558383560093592
