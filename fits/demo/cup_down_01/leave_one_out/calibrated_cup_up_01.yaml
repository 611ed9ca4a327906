# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated_cup_up_01
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, values of cup_up_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 195365340281.31226 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.1367432915232889 N*m
  peak_moment_opposite: 0.2539518271146794 N*m
  linear_stiffness: 10.766295347122862 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 2021.3100293786893 N*m/rad
  damping: 1.5111683518187549 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.004285109275945814 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0543196638384384 rad
  stiffness: 30.048071683720362 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.0011725814862931943 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0011725814862931943 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0011725814862931943 N*m*s/rad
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
  created_utc: '2026-12-25T10:54:10+00:00'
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
  value: 2.4876399775688895
  sigma: 0.01202790718804163
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 174.9996260217589
  sigma: 0.005378931729873085
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 30.048071683720362
  sigma: 0.11959122432342971
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 2021.3100293786893
  sigma: 27.792618348420213
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 1.5111683518187549
  sigma: 0.011536817482617923
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 0.8618416736879804
  sigma: 0.0005907737265118099
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 3.570919980714123
  sigma: 0.017816954245628385
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 1.128401562626082
  sigma: 0.007841986069366202
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.7833956899082
  sigma: 0.0032550290077308633
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -1.3357439191340157
  sigma: 0.0692672896424923
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 0.9378993954243154
  sigma: 0.0006994477817855226
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 5.136157773561435
  sigma: 0.01964301261564981
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.7707619158687673
  sigma: 0.008972111357581075
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.66029928656337
  sigma: 0.0031229720160982194
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -1.3516041870009419
  sigma: 0.06882110418865148
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 0.9768267014065612
  sigma: 0.0007429603570797662
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 4.285109275945814
  sigma: 0.015327358681094964
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 1.1725814862931943
  sigma: 0.008899243336368
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 176.02908424429435
  sigma: 0.002934047501131957
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -1.0832760211784385
  sigma: 0.11984362501135733
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 0.9391782196183394
  sigma: 0.0007378233368763881
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 4.429658926030102
  sigma: 0.015778979933927097
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 1.0216057653781097
  sigma: 0.00876107268548406
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.5042536743664
  sigma: 0.0025525801028147966
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: -0.837852047952621
  sigma: 0.07484796444222462
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.0511234875763833
  sigma: 0.0007340832355814247
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 4.0894173678233585
  sigma: 0.016625775646874914
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 1.0096249219902018
  sigma: 0.008191968779482889
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.58208952249805
  sigma: 0.0021733202375655443
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -0.500782053759457
  sigma: 0.05914719950049575
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.0722870993334106 rad
  release_offset: -0.0010832760211784385 s
fit:
  cost: 1072.0643779951577
  reduced_chi2: 1.1977318710248264
  dof: 1858
  sigma_includes_fixed: []
  simulations: 1290
  penalised_candidates: 0
  wall_s: 58.85029233000023
  engine:
    integrator: adaptive
    rtol: 1.0e-10
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 0.045081381406609805
    deploy_measured_s: 0.5589657044781837
    deploy_predicted_s: 0.5589978103047742
    deploy_error_ms: 0.032105826590522746
    overshoot_measured_deg: -0.556476109670727
    overshoot_predicted_deg: -0.5915411685228708
    position_rmse_mm: 0.12000861513602722
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 0.03616249846210313
    deploy_measured_s: 0.5538336291864032
    deploy_predicted_s: 0.5537894107257165
    deploy_error_ms: -0.04421846068669577
    overshoot_measured_deg: -0.8012380735788553
    overshoot_predicted_deg: -0.8607563702550994
    position_rmse_mm: 0.1072021288069603
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 0.033147001134247164
    deploy_measured_s: 0.7866284638343642
    deploy_predicted_s: 0.7865550772920068
    deploy_error_ms: -0.07338654235744535
    overshoot_measured_deg: -0.7310814309194362
    overshoot_predicted_deg: -0.7149732778962365
    position_rmse_mm: 0.10590494324705492
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 0.03115658727771268
    deploy_measured_s: 0.7426215794346371
    deploy_predicted_s: 0.7426306204312435
    deploy_error_ms: 0.0090409966063687
    overshoot_measured_deg: -0.5436702662828753
    overshoot_predicted_deg: -0.5353704297864577
    position_rmse_mm: 0.09584167724926908
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 0.03766097108963214
    deploy_measured_s: 0.6097686339193608
    deploy_predicted_s: 0.6097569774144315
    deploy_error_ms: -0.0116565049292916
    overshoot_measured_deg: -0.9341262532049552
    overshoot_predicted_deg: -0.9749082955292795
    position_rmse_mm: 0.09452443574554209
