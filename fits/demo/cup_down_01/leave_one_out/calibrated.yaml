# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, per-trial parameters at their mean
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 190676651513.9734 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.13342156666801502 N*m
  peak_moment_opposite: 0.24778290952631357 N*m
  linear_stiffness: 10.50790863437627 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 2021.6888059865587 N*m/rad
  damping: 1.5114249020739865 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.004301775182673978 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0543294944373782 rad
  stiffness: 30.06542014560207 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.0010208249689578812 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0010208249689578812 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0010208249689578812 N*m*s/rad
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
  created_utc: '2026-12-25T11:13:52+00:00'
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
  value: 2.4868954939532313
  sigma: 0.01153006179247021
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 175.00018927358823
  sigma: 0.005282955915568388
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 30.06542014560207
  sigma: 0.11749135157289847
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 2021.6888059865587
  sigma: 14.777713418854223
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 1.5114249020739865
  sigma: 0.00585293331536122
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 0.8618540545186297
  sigma: 0.000523520877683911
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 3.569825419077415
  sigma: 0.017764335341115513
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 1.1288764641240774
  sigma: 0.007749132730666335
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.78299422181888
  sigma: 0.00322829270642345
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -1.3243402572104581
  sigma: 0.06828203303069132
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 0.9379175221983351
  sigma: 0.0006391239900959476
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 5.135289491382014
  sigma: 0.019860441188783273
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.7711857717904792
  sigma: 0.009030472052323922
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.65990752913916
  sigma: 0.0031284250314536463
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -1.341124469670999
  sigma: 0.06898151139055875
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 0.9768388112082591
  sigma: 0.0006777432230279355
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 4.284969274090684
  sigma: 0.014979167182583528
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 1.1727003027891272
  sigma: 0.008306518858540777
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 176.0292877868361
  sigma: 0.002856850542363793
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -1.0877263672118345
  sigma: 0.11892192225585152
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 0.9391844283501434
  sigma: 0.0006741569599826423
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 4.429599944115082
  sigma: 0.015620908158340751
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 1.0216700200344695
  sigma: 0.008255648631811876
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.50437500264576
  sigma: 0.0025054819268083848
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: -0.8354293444612325
  sigma: 0.07461751738707392
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.051121471573967
  sigma: 0.0006379656925362067
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 4.089191784704695
  sigma: 0.016566607445819215
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 1.0096922860512523
  sigma: 0.007757524479217115
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.5819410615454
  sigma: 0.002166478797409928
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -0.49360167927037235
  sigma: 0.058939079653310876
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: measured
  release_offset: -0.0010164444235649793 s
fit:
  cost: 1072.034981783336
  reduced_chi2: 1.1976744763858802
  dof: 1858
  sigma_includes_fixed: []
  simulations: 1090
  penalised_candidates: 0
  wall_s: 54.428444199000296
  engine:
    integrator: adaptive
    rtol: 1.0e-10
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 0.045077610511925735
    deploy_measured_s: 0.5589657044781837
    deploy_predicted_s: 0.5589974943246496
    deploy_error_ms: 0.03178984646590166
    overshoot_measured_deg: -0.556476109670727
    overshoot_predicted_deg: -0.5915353481083663
    position_rmse_mm: 0.11999124099647665
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 0.03615173380303947
    deploy_measured_s: 0.5538336291864032
    deploy_predicted_s: 0.5537892639890367
    deploy_error_ms: -0.044365197366502684
    overshoot_measured_deg: -0.8012380735788553
    overshoot_predicted_deg: -0.8599696894120629
    position_rmse_mm: 0.10718594391615185
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 0.03315016771318221
    deploy_measured_s: 0.7866284638343642
    deploy_predicted_s: 0.7865550418378792
    deploy_error_ms: -0.07342199648507908
    overshoot_measured_deg: -0.7310814309194362
    overshoot_predicted_deg: -0.7150800762323261
    position_rmse_mm: 0.10591774613951944
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 0.031155104744111338
    deploy_measured_s: 0.7426215794346371
    deploy_predicted_s: 0.7426306318663671
    deploy_error_ms: 0.009052431729994481
    overshoot_measured_deg: -0.5436702662828753
    overshoot_predicted_deg: -0.5354558681860407
    position_rmse_mm: 0.09585147133854519
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 0.037663144714715775
    deploy_measured_s: 0.6097686339193608
    deploy_predicted_s: 0.6097569175104581
    deploy_error_ms: -0.011716408902628928
    overshoot_measured_deg: -0.9341262532049552
    overshoot_predicted_deg: -0.9748558651170137
    position_rmse_mm: 0.09452470897761105
