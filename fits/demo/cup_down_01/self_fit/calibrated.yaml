# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_01, values of cup_down_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 183281966747.79346 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.1968214852065948 N*m
  peak_moment_opposite: 0.36552561538367606 N*m
  linear_stiffness: 10.100398478905879 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 3784.855225989411 N*m/rad
  damping: 3.147629464194428 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.0034689314089181083 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.061863578184603 rad
  stiffness: 40.77871262791513 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.000646866252449276 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.000646866252449276 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.000646866252449276 N*m*s/rad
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
  created_utc: '2026-12-17T18:45:07+00:00'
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
  value: 0.9164098337389672
  sigma: 0.007424635090079112
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3
  unit: N*mm*s/rad
  value: 3.4689314089181083
  sigma: 0.2418151066029672
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton
  unit: N*mm*s/rad
  value: 0.646866252449276
  sigma: 0.1012821085605829
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_01]
  unit: deg
  value: 178.92375205293436
  sigma: 0.0163550174762508
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_01]
  unit: ms
  value: 3.0536761063134077
  sigma: 0.40299444472359525
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.1228085833456682 rad
  release_offset: 0.0030536761063134077 s
fit:
  cost: 74466.33506740973
  reduced_chi2: 225.16680497215793
  dof: 323
  simulations: 83
  penalised_candidates: 0
  wall_s: 8.233737693000876
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_01
    orientation: cup_down
    theta1_rmse_deg: 4.473161290275457
    deploy_measured_s: 0.5166396084371535
    deploy_predicted_s: 0.5167072180990551
    deploy_error_ms: 0.0676096619015576
    overshoot_measured_deg: -0.4299791789165715
    overshoot_predicted_deg: -0.8637482612338623
    position_rmse_mm: 4.812561580841133
