# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_01, values of cup_down_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 202868838175.9978 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.14198999543253632 N*m
  peak_moment_opposite: 0.2636957058032818 N*m
  linear_stiffness: 11.179802033387553 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 2024.7739039234557 N*m/rad
  damping: 1.5126096128751045 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.004402536934227568 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0543227570841913 rad
  stiffness: 30.05596130247418 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.0008649485659937893 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0008649485659937893 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0008649485659937893 N*m*s/rad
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
  created_utc: '2026-12-24T05:53:19+00:00'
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
  value: 1.014344190879989
  sigma: 0.0006996341172539119
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3
  unit: N*mm*s/rad
  value: 4.402536934227568
  sigma: 0.020550759108557307
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton
  unit: N*mm*s/rad
  value: 0.8649485659937893
  sigma: 0.008983000638523598
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_01]
  unit: deg
  value: 179.00755494352495
  sigma: 0.003584762212367782
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_01]
  unit: ms
  value: -0.7678887270863577
  sigma: 0.07235157346704364
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.1242712197091627 rad
  release_offset: -0.0007678887270863577 s
fit:
  cost: 189.74023096905148
  reduced_chi2: 1.2205568643770732
  dof: 323
  sigma_includes_fixed:
  - tape_peak_to_steady
  - preload_onset
  - preload_stiffness
  - stop_stiffness
  - stop_damping
  simulations: 133
  penalised_candidates: 0
  wall_s: 10.562937767999756
  engine:
    integrator: adaptive
    rtol: 1.0e-10
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_01
    orientation: cup_down
    theta1_rmse_deg: 0.03993935448252284
    deploy_measured_s: 0.5166396084371535
    deploy_predicted_s: 0.5166882289392069
    deploy_error_ms: 0.04862050205334256
    overshoot_measured_deg: -0.4299791789165715
    overshoot_predicted_deg: -0.4852450182701824
    position_rmse_mm: 0.11431325000233276
