# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_01, values of cup_down_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 202876888393.50882 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.14186845598790787 N*m
  peak_moment_opposite: 0.26346998969182894 N*m
  linear_stiffness: 11.180245668984366 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 2023.5945790414514 N*m/rad
  damping: 1.5124350486387053 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.004401257563426588 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0543239349742906 rad
  stiffness: 30.057610536344658 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.0008655544726854298 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0008655544726854298 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0008655544726854298 N*m*s/rad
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
  created_utc: '2026-12-25T13:30:04+00:00'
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
  value: 1.014384441967544
  sigma: 0.0007046603855936939
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3
  unit: N*mm*s/rad
  value: 4.401257563426588
  sigma: 0.020670457509556223
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton
  unit: N*mm*s/rad
  value: 0.8655544726854297
  sigma: 0.008978612109268924
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_01]
  unit: deg
  value: 179.00756763358356
  sigma: 0.0035536454006300034
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_01]
  unit: ms
  value: -0.7670581953144774
  sigma: 0.07173381648204116
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.1242714411924677 rad
  release_offset: -0.0007670581953144774 s
fit:
  cost: 189.3944520892843
  reduced_chi2: 1.218315384206147
  dof: 323
  sigma_includes_fixed:
  - tape_peak_to_steady
  - preload_onset
  - preload_stiffness
  - stop_stiffness
  - stop_damping
  simulations: 84
  penalised_candidates: 0
  wall_s: 3.9980015920009464
  engine:
    integrator: adaptive
    rtol: 1.0e-10
    step: 0.00025
    output_rate: 500.0
    project_outputs: false
  trials:
  - trial: cup_down_01
    orientation: cup_down
    theta1_rmse_deg: 0.03989548247862977
    deploy_measured_s: 0.5166396084371535
    deploy_predicted_s: 0.5166878675882848
    deploy_error_ms: 0.04825915113126911
    overshoot_measured_deg: -0.4299791789165715
    overshoot_predicted_deg: -0.4850416329112582
    position_rmse_mm: 0.11428086011974616
