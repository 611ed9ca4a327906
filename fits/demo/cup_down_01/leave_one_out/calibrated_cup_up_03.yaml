# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated_cup_up_03
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, values of cup_up_03
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 210217574743.34354 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.14700167666468894 N*m
  peak_moment_opposite: 0.2730031138058509 N*m
  linear_stiffness: 11.584780051485957 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 2023.5945790414514 N*m/rad
  damping: 1.5124350486387053 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.004089043985091727 N*m*s/rad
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
      theta1: 0.0010095354858946286 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0010095354858946286 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0010095354858946286 N*m*s/rad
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
  created_utc: '2026-12-25T13:30:00+00:00'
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
  value: 2.485319818497306
  sigma: 0.011954123532352156
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 174.99987073981694
  sigma: 0.005373879941560351
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 30.057610536344658
  sigma: 0.11908784835425623
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 2023.5945790414514
  sigma: 27.834420052924408
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 1.5124350486387053
  sigma: 0.01153768827164795
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 0.8618192504848086
  sigma: 0.0005908597738149277
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 3.5695503710984724
  sigma: 0.017798425821887596
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 1.128737979272095
  sigma: 0.007841460005846962
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.7831583676547
  sigma: 0.0032415973295572506
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -1.3282889465310102
  sigma: 0.06886830104851799
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 0.9378683760939965
  sigma: 0.0006990913505716371
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 5.135687280666734
  sigma: 0.01960905630371475
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.7707457644420719
  sigma: 0.008963299035547488
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.66000397427536
  sigma: 0.0031507861110603207
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -1.3460659842597194
  sigma: 0.06859592010352063
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 0.9768301499388548
  sigma: 0.0007453197837391979
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 4.2848948266173785
  sigma: 0.015323177651531494
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 1.1726737585666636
  sigma: 0.00891348247915665
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 176.02916145210247
  sigma: 0.002929937227204408
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -1.0828041166028
  sigma: 0.11986128902680232
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 0.9391661129561104
  sigma: 0.0007363467296336352
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 4.429688077729513
  sigma: 0.01578345146065887
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 1.0215182896192465
  sigma: 0.00875001874943741
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.50427732494387
  sigma: 0.0025568950357374586
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: -0.83462035737418
  sigma: 0.07482525407346308
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.0510878737167177
  sigma: 0.000733736429219551
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 4.089043985091727
  sigma: 0.016632915679079284
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 1.0095354858946286
  sigma: 0.008191633274562403
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.58197328862116
  sigma: 0.0021626151046333733
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -0.4956709449192749
  sigma: 0.058818714688600164
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.0993901260750616 rad
  release_offset: -0.0004956709449192749 s
fit:
  cost: 1072.0652879060801
  reduced_chi2: 1.1977196471045997
  dof: 1858
  sigma_includes_fixed: []
  simulations: 990
  penalised_candidates: 0
  wall_s: 25.870816872000432
  engine:
    integrator: adaptive
    rtol: 1.0e-10
    step: 0.00025
    output_rate: 500.0
    project_outputs: false
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 0.045068481454767675
    deploy_measured_s: 0.5589657044781837
    deploy_predicted_s: 0.5589976049188873
    deploy_error_ms: 0.03190044070355835
    overshoot_measured_deg: -0.556476109670727
    overshoot_predicted_deg: -0.5920772554821219
    position_rmse_mm: 0.12001539264936192
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 0.036189188371794974
    deploy_measured_s: 0.5538336291864032
    deploy_predicted_s: 0.5537896091389988
    deploy_error_ms: -0.044020047404447205
    overshoot_measured_deg: -0.8012380735788553
    overshoot_predicted_deg: -0.8608119390245378
    position_rmse_mm: 0.1071919804283322
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 0.033142991110250514
    deploy_measured_s: 0.7866284638343642
    deploy_predicted_s: 0.7865553069062494
    deploy_error_ms: -0.07315692811482588
    overshoot_measured_deg: -0.7310814309194362
    overshoot_predicted_deg: -0.7155377854539428
    position_rmse_mm: 0.10591404315429401
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 0.031152104462279544
    deploy_measured_s: 0.7426215794346371
    deploy_predicted_s: 0.7426308065379118
    deploy_error_ms: 0.009227103274667137
    overshoot_measured_deg: -0.5436702662828753
    overshoot_predicted_deg: -0.5357214236189004
    position_rmse_mm: 0.09586726328206928
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 0.037664030754365835
    deploy_measured_s: 0.6097686339193608
    deploy_predicted_s: 0.6097568537336505
    deploy_error_ms: -0.011780185710241753
    overshoot_measured_deg: -0.9341262532049552
    overshoot_predicted_deg: -0.9749105826033005
    position_rmse_mm: 0.0945210452245736
