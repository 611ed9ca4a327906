# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated_cup_up_01
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, values of cup_up_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 195351983704.8296 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.13672887134061312 N*m
  peak_moment_opposite: 0.2539250467754244 N*m
  linear_stiffness: 10.765559285920645 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 2024.7739039234557 N*m/rad
  damping: 1.5126096128751045 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.004285432239467026 N*m*s/rad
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
      theta1: 0.0011719904057250288 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0011719904057250288 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0011719904057250288 N*m*s/rad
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
  created_utc: '2026-12-24T05:53:07+00:00'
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
  value: 2.487547711581678
  sigma: 0.012237354674313188
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 174.99980325168553
  sigma: 0.005407993491721088
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 30.05596130247418
  sigma: 0.1202803174964406
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 2024.7739039234557
  sigma: 27.875191403786687
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 1.5126096128751045
  sigma: 0.011573384317149864
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 0.8617821826925556
  sigma: 0.0005920676890012734
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 3.570359237009121
  sigma: 0.01784619288077289
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 1.1282713399732507
  sigma: 0.007842932788189084
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.78314837338286
  sigma: 0.003262893196818183
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -1.3296412809407874
  sigma: 0.0694672806804185
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 0.9378492157760785
  sigma: 0.0007015552866093026
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 5.135664924704242
  sigma: 0.01962933807713852
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.7706586425366627
  sigma: 0.00900095825390328
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.66005422819634
  sigma: 0.003157763802453666
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -1.346081235979627
  sigma: 0.06943970028913084
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 0.9767599185241479
  sigma: 0.0007424191655942916
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 4.285432239467026
  sigma: 0.01532920844624428
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 1.1719904057250288
  sigma: 0.008891145258494871
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 176.02916094326878
  sigma: 0.002941351518167224
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -1.0823987635195513
  sigma: 0.12002618022620605
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 0.939104240074419
  sigma: 0.0007398381147866259
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 4.430046499136109
  sigma: 0.015766323165507957
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 1.0209699805072494
  sigma: 0.008772400344495637
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.50427756676388
  sigma: 0.0025590939664556574
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: -0.8344129477661846
  sigma: 0.07481788528322417
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.0510511801396252
  sigma: 0.0007337200046326717
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 4.089260561967848
  sigma: 0.016638658770957906
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 1.009256365196574
  sigma: 0.008197491740177332
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.58198044161148
  sigma: 0.002161628949506816
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -0.49613894025540145
  sigma: 0.05914674711889673
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.0722884379830475 rad
  release_offset: -0.0010823987635195514 s
fit:
  cost: 1072.0529166972972
  reduced_chi2: 1.1977211556220502
  dof: 1858
  sigma_includes_fixed: []
  simulations: 2570
  penalised_candidates: 0
  wall_s: 184.1143985760009
  engine:
    integrator: adaptive
    rtol: 1.0e-10
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 0.045099970379978316
    deploy_measured_s: 0.5589657044781837
    deploy_predicted_s: 0.5589979976492762
    deploy_error_ms: 0.03229317109243457
    overshoot_measured_deg: -0.556476109670727
    overshoot_predicted_deg: -0.5921859874621065
    position_rmse_mm: 0.12002869691621892
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 0.0361619848413489
    deploy_measured_s: 0.5538336291864032
    deploy_predicted_s: 0.5537897642073722
    deploy_error_ms: -0.04386497903097197
    overshoot_measured_deg: -0.8012380735788553
    overshoot_predicted_deg: -0.8605054447835406
    position_rmse_mm: 0.10719466872796282
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 0.03312966110445711
    deploy_measured_s: 0.7866284638343642
    deploy_predicted_s: 0.7865555500918892
    deploy_error_ms: -0.0729137424750892
    overshoot_measured_deg: -0.7310814309194362
    overshoot_predicted_deg: -0.7157260975004369
    position_rmse_mm: 0.10591342909724898
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 0.031139791947507413
    deploy_measured_s: 0.7426215794346371
    deploy_predicted_s: 0.7426309557910652
    deploy_error_ms: 0.009376356428059118
    overshoot_measured_deg: -0.5436702662828753
    overshoot_predicted_deg: -0.5358117380945218
    position_rmse_mm: 0.09586205973906112
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 0.03764975184143411
    deploy_measured_s: 0.6097686339193608
    deploy_predicted_s: 0.6097570372295628
    deploy_error_ms: -0.011596689797999105
    overshoot_measured_deg: -0.9341262532049552
    overshoot_predicted_deg: -0.9750018909241984
    position_rmse_mm: 0.0945198581145311
