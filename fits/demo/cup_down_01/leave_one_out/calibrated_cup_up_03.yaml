# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated_cup_up_03
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, values of cup_up_03
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 212255687592.489 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.2279355706226545 N*m
  peak_moment_opposite: 0.42330891687064415 N*m
  linear_stiffness: 11.697097440297453 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 3784.855225989411 N*m/rad
  damping: 3.147629464194428 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.0028539184244737977 N*m*s/rad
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
      theta1: 0.0008977589997307 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0008977589997307 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0008977589997307 N*m*s/rad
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
  created_utc: '2026-12-17T18:44:58+00:00'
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
  value: 3.8166451561537977
  sigma: 0.22390327190419074
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 175.4318604748023
  sigma: 0.04620920950428808
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 40.77871262791513
  sigma: 2.7285100727944225
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 3784.855225989411
  sigma: 625.1852600259148
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 3.147629464194428
  sigma: 0.3094838379786141
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 1.1161610885288475
  sigma: 0.056838709886964864
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 3.0017006164280198
  sigma: 0.6604992937518268
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 1.050296725075284
  sigma: 0.38923496399334434
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.75364532628922
  sigma: 0.08212679242387096
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -7.697536944443414
  sigma: 1.4936768501456112
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 1.0016992124952409
  sigma: 0.048019176575334825
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 2.4831097915197073
  sigma: 0.6800740485820402
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.6922748721298242
  sigma: 0.3766293181535465
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.57398892443064
  sigma: 0.07828291352492865
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -0.43804591042450114
  sigma: 1.5700026190902907
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 1.1473839726681319
  sigma: 0.04120950256769678
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 3.2465820740592233
  sigma: 0.511497916749365
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 0.7587707210591385
  sigma: 0.37967315013224906
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 175.88093955862308
  sigma: 0.06438721155252213
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -9.851852422280357
  sigma: 3.2248599250418284
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 0.9879004657864928
  sigma: 0.04747615252197821
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 2.1931779506966342
  sigma: 0.5806089431103242
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 0.538507726692698
  sigma: 0.4495018913043164
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.455659098449
  sigma: 0.04908822190030739
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: 0.01972463841168684
  sigma: 2.0296843341344246
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.0612784379624451
  sigma: 0.052479249794278385
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 2.8539184244737976
  sigma: 0.5434120602386886
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 0.8977589997307001
  sigma: 0.4008638597715312
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.62023267256993
  sigma: 0.05503497304812634
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -3.6363687833815272
  sigma: 1.5321103069405697
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.1000578782947525 rad
  release_offset: -0.0036363687833815272 s
fit:
  cost: 1293800.2291657468
  reduced_chi2: 770.8319780689001
  dof: 1858
  simulations: 235
  penalised_candidates: 0
  wall_s: 18.86736787499831
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 15.179700916353465
    deploy_measured_s: 0.5589657044781837
    deploy_predicted_s: 0.4977590871881813
    deploy_error_ms: -61.20661729000243
    overshoot_measured_deg: -0.556476109670727
    overshoot_predicted_deg: -0.9657044609561592
    position_rmse_mm: 15.217680155453017
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 8.06358135583449
    deploy_measured_s: 0.5538336291864032
    deploy_predicted_s: 0.5202755617596089
    deploy_error_ms: -33.558067426794345
    overshoot_measured_deg: -0.8012380735788553
    overshoot_predicted_deg: -0.9947290782190161
    position_rmse_mm: 8.324985237469143
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 6.939096244133573
    deploy_measured_s: 0.7866284638343642
    deploy_predicted_s: 0.7495893649200772
    deploy_error_ms: -37.039098914287024
    overshoot_measured_deg: -0.7310814309194362
    overshoot_predicted_deg: -0.994190191518474
    position_rmse_mm: 7.151081760317413
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 4.317217718993488
    deploy_measured_s: 0.7426215794346371
    deploy_predicted_s: 0.7236338298514161
    deploy_error_ms: -18.987749583221024
    overshoot_measured_deg: -0.5436702662828753
    overshoot_predicted_deg: -0.8571895951443629
    position_rmse_mm: 4.518414678129642
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 5.3438484503417065
    deploy_measured_s: 0.6097686339193608
    deploy_predicted_s: 0.5941286757006252
    deploy_error_ms: -15.63995821873554
    overshoot_measured_deg: -0.9341262532049552
    overshoot_predicted_deg: -0.9896630265560866
    position_rmse_mm: 5.58223911883953
