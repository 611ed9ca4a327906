# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_01, values of cup_down_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 145967863688.8276 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.14552790887587314 N*m
  peak_moment_opposite: 0.2702661164837644 N*m
  linear_stiffness: 8.044073372480463 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 4198.541806240073 N*m/rad
  damping: 2.9284806621657955 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.001502842710415634 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0589329711537325 rad
  stiffness: 36.45421691604172 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.00017828776232764367 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.00017828776232764367 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.00017828776232764367 N*m*s/rad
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
  created_utc: '2026-12-17T17:57:00+00:00'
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
  value: 0.729839318444138
  sigma: 0.004296661370382845
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3
  unit: N*mm*s/rad
  value: 1.5028427104156339
  sigma: 0.21815522802205
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton
  unit: N*mm*s/rad
  value: 0.17828776232764368
  sigma: 0.09404448001952335
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_01]
  unit: deg
  value: 179.0103793368842
  sigma: 0.015762026124722342
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_01]
  unit: ms
  value: 2.002620581924873
  sigma: 0.3333994256466287
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.124320514672653 rad
  release_offset: 0.002002620581924873 s
fit:
  cost: 13899.372190028873
  reduced_chi2: 169.4836422359531
  dof: 323
  simulations: 83
  penalised_candidates: 0
  wall_s: 14.472672177005734
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_01
    orientation: cup_down
    theta1_rmse_deg: 0.774688495755914
    deploy_measured_s: 0.5166453505531322
    deploy_predicted_s: 0.5157648503319895
    deploy_error_ms: -0.8805002211427215
    overshoot_measured_deg: -0.4406183447360336
    overshoot_predicted_deg: -0.994318643421265
    position_rmse_mm: 0.8391907926860596
