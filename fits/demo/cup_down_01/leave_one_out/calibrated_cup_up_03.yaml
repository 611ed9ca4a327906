# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated_cup_up_03
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, values of cup_up_03
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 210227277809.92755 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.14715876223908522 N*m
  peak_moment_opposite: 0.2732948441583012 N*m
  linear_stiffness: 11.585314773153915 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 2019.9591405472452 N*m/rad
  damping: 1.5106052807663686 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.004089202408124313 N*m*s/rad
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
      theta1: 0.0010097731041122458 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0010097731041122458 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0010097731041122458 N*m*s/rad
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
  created_utc: '2026-12-25T05:46:35+00:00'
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
  value: 2.487860791370915
  sigma: 0.012061884178365803
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 174.99998833574224
  sigma: 0.005257618404045061
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 30.0588322249208
  sigma: 0.1171627158870473
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 2019.9591405472452
  sigma: 27.83614682480402
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 1.5106052807663686
  sigma: 0.011560534352641268
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 0.8618522766252372
  sigma: 0.0005899394719121937
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 3.570527370253547
  sigma: 0.017794073948677446
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 1.128608856939098
  sigma: 0.00784830672993087
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.78314104158017
  sigma: 0.0032536468528038607
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -1.3288522172718136
  sigma: 0.06845814551255126
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 0.9379251427647786
  sigma: 0.0007056396064602544
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 5.135818299774446
  sigma: 0.019687154102646345
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.7710055351938793
  sigma: 0.009065017046402033
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.66003766348078
  sigma: 0.003103667117360075
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -1.3456808309656731
  sigma: 0.06932648016843523
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 0.9768433964604074
  sigma: 0.0007560276250844488
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 4.284750742604856
  sigma: 0.015302701260187295
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 1.172801289375749
  sigma: 0.008961163637217393
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 176.02922508400707
  sigma: 0.002870037261179042
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -1.0860668980951227
  sigma: 0.11863134967176786
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 0.9391933391384228
  sigma: 0.0007338905642435316
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 4.429414348212021
  sigma: 0.015782454424231776
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 1.0217883457873096
  sigma: 0.008728150969369746
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.50434843730724
  sigma: 0.002512508383343961
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: -0.8358689940331232
  sigma: 0.07457352527110059
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.0511363890496377
  sigma: 0.0007330668256465947
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 4.089202408124313
  sigma: 0.016632708360112963
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 1.0097731041122457
  sigma: 0.00819273344927145
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.58201087632983
  sigma: 0.002166956918324935
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -0.49628524656350825
  sigma: 0.05891513811787585
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.0993907821043365 rad
  release_offset: -0.0004962852465635083 s
fit:
  cost: 1072.0426984075118
  reduced_chi2: 1.1976932447647375
  dof: 1858
  sigma_includes_fixed: []
  simulations: 2435
  penalised_candidates: 0
  wall_s: 79.56341392800005
  engine:
    integrator: adaptive
    rtol: 1.0e-10
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 0.045079596195485606
    deploy_measured_s: 0.5589657044781837
    deploy_predicted_s: 0.5589974082842321
    deploy_error_ms: 0.03170380604833323
    overshoot_measured_deg: -0.556476109670727
    overshoot_predicted_deg: -0.5912145288199914
    position_rmse_mm: 0.12000447175963114
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 0.036142109250314046
    deploy_measured_s: 0.5538336291864032
    deploy_predicted_s: 0.5537889883860326
    deploy_error_ms: -0.04464080037058782
    overshoot_measured_deg: -0.8012380735788553
    overshoot_predicted_deg: -0.860116070788856
    position_rmse_mm: 0.10719709793126717
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 0.033159644450426226
    deploy_measured_s: 0.7866284638343642
    deploy_predicted_s: 0.7865547355349226
    deploy_error_ms: -0.07372829944163328
    overshoot_measured_deg: -0.7310814309194362
    overshoot_predicted_deg: -0.7147361347350712
    position_rmse_mm: 0.10590973612336434
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 0.031158077458590772
    deploy_measured_s: 0.7426215794346371
    deploy_predicted_s: 0.7426304064316481
    deploy_error_ms: 0.0088269970109911
    overshoot_measured_deg: -0.5436702662828753
    overshoot_predicted_deg: -0.5352293381015135
    position_rmse_mm: 0.09584263083322267
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 0.037666443352241875
    deploy_measured_s: 0.6097686339193608
    deploy_predicted_s: 0.609756850687437
    deploy_error_ms: -0.011783231923745419
    overshoot_measured_deg: -0.9341262532049552
    overshoot_predicted_deg: -0.9747490186508079
    position_rmse_mm: 0.09452807530003864
