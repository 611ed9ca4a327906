# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, per-trial parameters at their mean
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 190673580092.82397 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.13345114672623423 N*m
  peak_moment_opposite: 0.24783784392014932 N*m
  linear_stiffness: 10.507739372893234 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 2021.671337088934 N*m/rad
  damping: 1.511349340903263 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.004301942241338919 N*m*s/rad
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
      theta1: 0.0010206646568307908 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0010206646568307908 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0010206646568307908 N*m*s/rad
lab_loads:
  gravity: 9.81 m/s^2
  offload_line_length: 1.83 m
provenance:
  source: /work/main/bags/cup_down_02, /work/main/bags/cup_down_03, /work/main/bags/cup_up_01, /work/main/bags/cup_up_02,
    /work/main/bags/cup_up_03
  source_sha256: 9e9ecc5383129c5a900ac71ab45d9926ef7d34009bc4106ba547418178766e19, 325a9c557ec216adfe1088b0729cd14a419c23a919890942573834857c70a787,
    00af26a4d22645048e9ddbbf81fc6d03ea18d1a90049b620b34306f5941d1a85, 8e91035189fa0a82750502ccf18a85a604c285759cd5c068ccb342516694eb68,
    d25803053b49b2e757074352ac7e4fc2beed1e1b176616bd0d81f299a6bea519
  data: synthetic
  model: ''
  hinge_set: calibrated tape_spring (4dof)
  software_version: origami_msgs_py 0.1.0, origami_sim 0.1.0, vicon_replay 0.1.0, origami_twin 0.1.0
  command_line: origami_twin.calibration.run.demo_twins
  created_utc: '2026-12-25T11:21:32+00:00'
  generator: origami_calibrate (origami_twin.calibration)
  variant: 4dof
  law: tape_spring
  trials:
  - name: cup_down_02
    bag: /work/main/bags/cup_down_02
    sha256: 9e9ecc5383129c5a900ac71ab45d9926ef7d34009bc4106ba547418178766e19
    orientation: cup_down
  - name: cup_down_03
    bag: /work/main/bags/cup_down_03
    sha256: 325a9c557ec216adfe1088b0729cd14a419c23a919890942573834857c70a787
    orientation: cup_down
  - name: cup_up_01
    bag: /work/main/bags/cup_up_01
    sha256: 00af26a4d22645048e9ddbbf81fc6d03ea18d1a90049b620b34306f5941d1a85
    orientation: cup_up
  - name: cup_up_02
    bag: /work/main/bags/cup_up_02
    sha256: 8e91035189fa0a82750502ccf18a85a604c285759cd5c068ccb342516694eb68
    orientation: cup_up
  - name: cup_up_03
    bag: /work/main/bags/cup_up_03
    sha256: d25803053b49b2e757074352ac7e4fc2beed1e1b176616bd0d81f299a6bea519
    orientation: cup_up
  note: fitted to SYNTHETIC trials (origami_synth, labelled in each bag); the parameters have a known
    truth, see bags/README.md
parameters:
- parameter: tape_peak_to_steady
  unit: '1'
  value: 2.4874869164066764
  sigma: 0.012023863184611896
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 174.9998200066078
  sigma: 0.005412409582191559
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 30.055372028196498
  sigma: 0.12051111395087016
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 2021.671337088934
  sigma: 27.798889090125524
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 1.511349340903263
  sigma: 0.011528843345233875
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 0.8618299506459008
  sigma: 0.0005919040616260523
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 3.5705036452386736
  sigma: 0.01781153465336383
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 1.1284898408727746
  sigma: 0.007843010612981736
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.78318567471266
  sigma: 0.00326909733401155
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -1.33049547947282
  sigma: 0.06959182496237303
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 0.9379021419265159
  sigma: 0.0007036573094637673
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 5.135615306221612
  sigma: 0.019623476209908754
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.7709704134256862
  sigma: 0.008991393080049542
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.6601036961257
  sigma: 0.0031633152991128815
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -1.3467155143123966
  sigma: 0.06966940921945532
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 0.9768249148948426
  sigma: 0.0007412359479231357
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 4.284869318731066
  sigma: 0.015328939977923357
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 1.1726358096370477
  sigma: 0.008884896354523792
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 176.02915284980318
  sigma: 0.002938755099663277
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -1.0831199153602082
  sigma: 0.12000670406230295
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 0.9391696781079875
  sigma: 0.0007358836910496413
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 4.429541291175203
  sigma: 0.015781873177952658
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 1.0215850317327597
  sigma: 0.008747791971264358
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.5042850964963
  sigma: 0.002558526338303888
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: -0.8351718664516457
  sigma: 0.07480070140162041
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.051112816745353
  sigma: 0.0007360308142490111
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 4.089181645328037
  sigma: 0.016627088495756077
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 1.0096421884856852
  sigma: 0.008196972424776312
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.58200077641283
  sigma: 0.0021641610517496197
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -0.49696492197494335
  sigma: 0.059204369987666795
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: measured
  release_offset: -0.0010184935395144029 s
fit:
  cost: 1072.0459308475552
  reduced_chi2: 1.1977036772667338
  dof: 1858
  sigma_includes_fixed: []
  simulations: 1195
  penalised_candidates: 0
  wall_s: 47.086208066000836
  engine:
    integrator: adaptive
    rtol: 1.0e-10
    step: 0.00025
    output_rate: 500.0
    project_outputs: false
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 0.04508391143225645
    deploy_measured_s: 0.5589657044781837
    deploy_predicted_s: 0.5589976592678411
    deploy_error_ms: 0.03195478965734022
    overshoot_measured_deg: -0.556476109670727
    overshoot_predicted_deg: -0.5915790919679408
    position_rmse_mm: 0.12001379567400053
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 0.036153391689852286
    deploy_measured_s: 0.5538336291864032
    deploy_predicted_s: 0.5537892973134314
    deploy_error_ms: -0.04433187297181451
    overshoot_measured_deg: -0.8012380735788553
    overshoot_predicted_deg: -0.8603469307998722
    position_rmse_mm: 0.10719563327211153
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 0.03315080368120047
    deploy_measured_s: 0.7866284638343642
    deploy_predicted_s: 0.7865549992769107
    deploy_error_ms: -0.07346455745349534
    overshoot_measured_deg: -0.7310814309194362
    overshoot_predicted_deg: -0.7151117744406759
    position_rmse_mm: 0.1059079798982104
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 0.03115230646106599
    deploy_measured_s: 0.7426215794346371
    deploy_predicted_s: 0.742630580913079
    deploy_error_ms: 0.009001478441850175
    overshoot_measured_deg: -0.5436702662828753
    overshoot_predicted_deg: -0.5354424269481459
    position_rmse_mm: 0.09585418417169528
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 0.03766017588679538
    deploy_measured_s: 0.6097686339193608
    deploy_predicted_s: 0.6097568978431598
    deploy_error_ms: -0.011736076200974388
    overshoot_measured_deg: -0.9341262532049552
    overshoot_predicted_deg: -0.9748744077334279
    position_rmse_mm: 0.09452462781789797
