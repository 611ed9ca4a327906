# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_01, values of cup_down_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 202884550772.53302 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.14201886491681953 N*m
  peak_moment_opposite: 0.26374932055980777 N*m
  linear_stiffness: 11.18066793137501 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 2019.9591405472452 N*m/rad
  damping: 1.5106052807663686 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.0044029560477039315 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0543259874103743 rad
  stiffness: 30.0588322249208 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.0008652098708577977 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0008652098708577977 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0008652098708577977 N*m*s/rad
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
  created_utc: '2026-12-25T05:46:40+00:00'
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
  value: 1.0144227538626651
  sigma: 0.0006948572008043585
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3
  unit: N*mm*s/rad
  value: 4.402956047703931
  sigma: 0.020484408074156198
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton
  unit: N*mm*s/rad
  value: 0.8652098708577977
  sigma: 0.008992159457112231
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_01]
  unit: deg
  value: 179.00751823294746
  sigma: 0.0035608536283292867
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_01]
  unit: ms
  value: -0.7671887650000098
  sigma: 0.07123297178647119
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.124270578988715 rad
  release_offset: -0.0007671887650000098 s
fit:
  cost: 189.5549106307956
  reduced_chi2: 1.2192783700869294
  dof: 323
  sigma_includes_fixed:
  - tape_peak_to_steady
  - preload_onset
  - preload_stiffness
  - stop_stiffness
  - stop_damping
  simulations: 101
  penalised_candidates: 0
  wall_s: 4.805144937000023
  engine:
    integrator: adaptive
    rtol: 1.0e-10
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_01
    orientation: cup_down
    theta1_rmse_deg: 0.03989980948590756
    deploy_measured_s: 0.5166396084371535
    deploy_predicted_s: 0.5166879193684926
    deploy_error_ms: 0.048310931339057284
    overshoot_measured_deg: -0.4299791789165715
    overshoot_predicted_deg: -0.4847253511519131
    position_rmse_mm: 0.11428371350039244
