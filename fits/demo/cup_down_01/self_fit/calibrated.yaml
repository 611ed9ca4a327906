# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_01, values of cup_down_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 202906510545.8348 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.14146715638493554 N*m
  peak_moment_opposite: 0.26272471900059463 N*m
  linear_stiffness: 11.181878102046953 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 2047.5925352462596 N*m/rad
  damping: 1.5218064245697758 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.0044078570486004096 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0550722320469856 rad
  stiffness: 30.90670499148867 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.0008652877518763333 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0008652877518763333 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0008652877518763333 N*m*s/rad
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
  created_utc: '2026-12-24T02:00:19+00:00'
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
  value: 1.014532552729174
  sigma: 0.000599434870821124
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3
  unit: N*mm*s/rad
  value: 4.40785704860041
  sigma: 0.0210158542511059
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton
  unit: N*mm*s/rad
  value: 0.8652877518763332
  sigma: 0.009330192673944623
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_01]
  unit: deg
  value: 178.99585436677035
  sigma: 0.003931340273487494
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_01]
  unit: ms
  value: -0.4286000330850463
  sigma: 0.03775381267457567
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.1240670061204123 rad
  release_offset: -0.0004286000330850463 s
fit:
  cost: 193.44777715303798
  reduced_chi2: 1.244602719444967
  dof: 323
  sigma_includes_fixed:
  - tape_peak_to_steady
  - preload_onset
  - preload_stiffness
  - stop_stiffness
  - stop_damping
  simulations: 122
  penalised_candidates: 0
  wall_s: 3.867095527999936
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_01
    orientation: cup_down
    theta1_rmse_deg: 0.0397599586031022
    deploy_measured_s: 0.5166396084371535
    deploy_predicted_s: 0.516689445759992
    deploy_error_ms: 0.049837322838475195
    overshoot_measured_deg: -0.4299791789165715
    overshoot_predicted_deg: -0.48024584485749655
    position_rmse_mm: 0.11206120031427769
