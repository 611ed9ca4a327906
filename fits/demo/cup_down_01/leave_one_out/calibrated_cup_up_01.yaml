# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated_cup_up_01
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, values of cup_up_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 229473978047.45383 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.24649069274012225 N*m
  peak_moment_opposite: 0.45776842937451273 N*m
  linear_stiffness: 12.645971995752209 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 3784.9011839811214 N*m/rad
  damping: 3.147569965230446 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.003251024589348515 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0618629635316474 rad
  stiffness: 40.777751457880875 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.0007584453939773181 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0007584453939773181 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0007584453939773181 N*m*s/rad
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
  created_utc: '2026-12-17T21:38:39+00:00'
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
  value: 3.8176498863775388
  sigma: 0.22327664437457606
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 175.4318252577821
  sigma: 0.04584971709454566
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 40.777751457880875
  sigma: 2.724444453290106
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 3784.9011839811214
  sigma: 620.4743692229343
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 3.147569965230446
  sigma: 0.30594735376610854
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 1.1159908389612287
  sigma: 0.05727861084732957
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 2.9984334824658214
  sigma: 0.6606587882118582
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 1.0499323781571488
  sigma: 0.39118929720639395
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.75347099516227
  sigma: 0.08206618685229533
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -7.690888423118963
  sigma: 1.4931954216285568
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 1.0017157721312058
  sigma: 0.04845083606837191
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 2.4822826454097195
  sigma: 0.6801960343558674
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.6923537596512025
  sigma: 0.37829213643075865
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.57404523066666
  sigma: 0.07828726704825933
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -0.4378298858405058
  sigma: 1.5700103744179803
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 1.147369890237269
  sigma: 0.04214996834256213
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 3.2510245893485146
  sigma: 0.5214172672402437
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 0.758445393977318
  sigma: 0.39005091700194755
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 175.88095831582729
  sigma: 0.06441258005820784
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -9.851508553136258
  sigma: 3.2030265680536925
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 0.9879037602705779
  sigma: 0.04746057988672425
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 2.193298905986863
  sigma: 0.5801023277441452
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 0.5384364300542579
  sigma: 0.4490710037736754
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.4556687419918
  sigma: 0.04895980245609343
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: 0.019681296485319494
  sigma: 2.027756168956309
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.0612371806603689
  sigma: 0.052883114796606845
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 2.849928829667608
  sigma: 0.5434379565352545
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 0.8971661933204621
  sigma: 0.4031384407914392
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.62017526952016
  sigma: 0.05500993044305078
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -3.635935552559075
  sigma: 1.5323983554813254
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.069701814174087 rad
  release_offset: -0.009851508553136257 s
fit:
  cost: 1293746.863059199
  reduced_chi2: 770.8107574894595
  dof: 1858
  sigma_includes_fixed: []
  simulations: 235
  penalised_candidates: 0
  wall_s: 16.148898533996544
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 15.175424929595524
    deploy_measured_s: 0.5589657044781837
    deploy_predicted_s: 0.49778025397206077
    deploy_error_ms: -61.185450506122955
    overshoot_measured_deg: -0.556476109670727
    overshoot_predicted_deg: -0.9655764322832016
    position_rmse_mm: 15.213672044800035
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 8.065618509404974
    deploy_measured_s: 0.5538336291864032
    deploy_predicted_s: 0.5202664737128913
    deploy_error_ms: -33.56715547351197
    overshoot_measured_deg: -0.8012380735788553
    overshoot_predicted_deg: -0.99472537639413
    position_rmse_mm: 8.327037209979675
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 6.935962442411036
    deploy_measured_s: 0.7866284638343642
    deploy_predicted_s: 0.7496085921754153
    deploy_error_ms: -37.01987165894893
    overshoot_measured_deg: -0.7310814309194362
    overshoot_predicted_deg: -0.9941899288044346
    position_rmse_mm: 7.14785524827301
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 4.318007683493523
    deploy_measured_s: 0.7426215794346371
    deploy_predicted_s: 0.7236294760579149
    deploy_error_ms: -18.99210337672219
    overshoot_measured_deg: -0.5436702662828753
    overshoot_predicted_deg: -0.8571285619719669
    position_rmse_mm: 4.519282556012378
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 5.348321503057478
    deploy_measured_s: 0.6097686339193608
    deploy_predicted_s: 0.5940902127177852
    deploy_error_ms: -15.678421201575588
    overshoot_measured_deg: -0.9341262532049552
    overshoot_predicted_deg: -0.9897974414723983
    position_rmse_mm: 5.5866894444483055
