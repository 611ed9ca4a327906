# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_01, values of cup_down_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 155057140656.0284 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.15433477765492112 N*m
  peak_moment_opposite: 0.28662172993056784 N*m
  linear_stiffness: 8.544970001226263 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 4195.7532687721105 N*m/rad
  damping: 2.9300767229895364 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.0014871042050693289 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0586251280424044 rad
  stiffness: 36.43392282295937 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.000397360470344231 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.000397360470344231 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.000397360470344231 N*m*s/rad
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
  created_utc: '2026-12-17T18:13:54+00:00'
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
  value: 0.7752857032801421
  sigma: 0.005903785982031954
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3
  unit: N*mm*s/rad
  value: 1.4871042050693288
  sigma: 0.2810828337352098
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton
  unit: N*mm*s/rad
  value: 0.397360470344231
  sigma: 0.1232369119570628
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_01]
  unit: deg
  value: 178.99229065615216
  sigma: 0.01998501578082408
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_01]
  unit: ms
  value: 2.4630609182985235
  sigma: 0.41070606915143876
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.1240048076365365 rad
  release_offset: 0.0024630609182985236 s
fit:
  cost: 21802.958522759316
  reduced_chi2: 226.53568035192183
  dof: 323
  simulations: 83
  penalised_candidates: 0
  wall_s: 8.502399998003966
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_01
    orientation: cup_down
    theta1_rmse_deg: 1.1723702821831086
    deploy_measured_s: 0.5166453505531322
    deploy_predicted_s: 0.5155263058296224
    deploy_error_ms: -1.1190447235097656
    overshoot_measured_deg: -0.4406183447360336
    overshoot_predicted_deg: -0.996531295015686
    position_rmse_mm: 1.2627367480561065
