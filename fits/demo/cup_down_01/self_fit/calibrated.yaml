# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_01, values of cup_down_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 206501224568.07068 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.22156447082828787 N*m
  peak_moment_opposite: 0.4114768743953918 N*m
  linear_stiffness: 11.379977482398186 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 3810.022329459296 N*m/rad
  damping: 3.135491692271493 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.004000250810131756 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0618725927187636 rad
  stiffness: 41.20659324335435 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.0010968454950729865 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0010968454950729865 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0010968454950729865 N*m*s/rad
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
  created_utc: '2026-12-18T00:38:32+00:00'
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
  value: 1.0325061228403534
  sigma: 0.07696539529659983
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3
  unit: N*mm*s/rad
  value: 4.000250810131756
  sigma: 0.7062919817033829
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton
  unit: N*mm*s/rad
  value: 1.0968454950729865
  sigma: 0.6003765302801066
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_01]
  unit: deg
  value: 178.88460463114822
  sigma: 0.10530310760544316
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_01]
  unit: ms
  value: 3.206961896101451
  sigma: 1.1720183727328077
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.122125331941833 rad
  release_offset: 0.003206961896101451 s
fit:
  cost: 76610.41769747042
  reduced_chi2: 223.7844323757145
  dof: 323
  sigma_includes_fixed:
  - tape_peak_to_steady
  - preload_onset
  - preload_stiffness
  - stop_stiffness
  - stop_damping
  simulations: 78
  penalised_candidates: 0
  wall_s: 42.41892817799817
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_01
    orientation: cup_down
    theta1_rmse_deg: 4.576940698128647
    deploy_measured_s: 0.5166396084371535
    deploy_predicted_s: 0.5167255259268998
    deploy_error_ms: 0.08591748974628999
    overshoot_measured_deg: -0.4299791789165715
    overshoot_predicted_deg: -0.6708445834477009
    position_rmse_mm: 4.92535207592397
