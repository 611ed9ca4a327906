# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated_cup_up_01
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, values of cup_up_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 216756146649.50018 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.20299734079434514 N*m
  peak_moment_opposite: 0.3769950614752125 N*m
  linear_stiffness: 11.945111091724296 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 4161.086340958904 N*m/rad
  damping: 2.8102094395227404 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.004566807970926414 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.051817535602082 rad
  stiffness: 24.992000004740472 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.00038040226479462433 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.00038040226479462433 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.00038040226479462433 N*m*s/rad
lab_loads:
  gravity: 9.81 m/s^2
  offload_line_length: 1.83 m
provenance:
  generator: origami_calibrate (origami_twin.calibration)
  software: origami_twin 0.1.0, origami_sim 0.1.0
  created_utc: '2026-12-17T09:08:55+00:00'
  command: origami_twin.calibration.run.demo_twins
  variant: 4dof
  law: tape_spring
  trials:
  - name: cup_down_02
    bag: /work/wt/calib/bags/cup_down_02
    sha256: ea16e89f67c5c6ffa5655a330ca326e54743b9ed1cafdf8d9c4eaecd4ef5a92c
    orientation: cup_down
  - name: cup_down_03
    bag: /work/wt/calib/bags/cup_down_03
    sha256: f04f95e78c56d919018d5892a255759983a3044617d7a84e5d90f72053263f42
    orientation: cup_down
  - name: cup_up_01
    bag: /work/wt/calib/bags/cup_up_01
    sha256: c1065696c8d791983f212ea06899a470023935c2336cdd274f6e05e7df455e72
    orientation: cup_up
  - name: cup_up_02
    bag: /work/wt/calib/bags/cup_up_02
    sha256: af0ebfd56daf61d143e0dda767d9bda76d6aa9a671aff56ccf4f04868c8eddfa
    orientation: cup_up
  - name: cup_up_03
    bag: /work/wt/calib/bags/cup_up_03
    sha256: 8483ca72b5283ff61a492e2a7d9bb0488e14ee4208e8365ef3407099487ca957
    orientation: cup_up
  note: fitted to SYNTHETIC trials (origami_synth, labelled in each bag); the parameters have a known
    truth, see bags/README.md
parameters:
- parameter: tape_peak_to_steady
  unit: '1'
  value: 3.328495262551588
  sigma: 0.016808802650082656
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 174.85626463401516
  sigma: 0.0035176516182762805
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 24.992000004740472
  sigma: 0.07424629596931603
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 4161.086340958904
  sigma: 39.72470432783213
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 2.8102094395227404
  sigma: 0.012968775322903128
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 1.1049131950352167
  sigma: 0.00020554489097021384
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 2.2809630471568587
  sigma: 0.2509716105688572
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 1.3410594745115458
  sigma: 0.06932286116502616
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 179.0099316529348
  sigma: 0.006438026905155114
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: 9.482518451282624
  sigma: 0.3993967421914754
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 0.9211223008651896
  sigma: 0.0007379536083561661
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 1.651753694411437
  sigma: 0.02531471940013725
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.6468122055873509
  sigma: 0.006705766653475037
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.32873004262333
  sigma: 0.0031677516401478955
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: 1.8587312370089772
  sigma: 0.5005960017048029
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 1.083780733247501
  sigma: 0.0013129276373969683
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 4.566807970926414
  sigma: 0.03809692290798653
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 0.3804022647946243
  sigma: 0.006798712348139209
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 175.47337307289112
  sigma: 0.0035248560599359068
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: 5.4347856634305165
  sigma: 0.48709975649769116
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 1.0233971212065676
  sigma: 0.00036195587023175174
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 2.227477362318021
  sigma: 0.059823216489777446
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 0.47865384311843656
  sigma: 0.01789755044679764
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.35396771034078
  sigma: 0.00862195373124961
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: 11.077699566287055
  sigma: 0.6709315540034976
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.0105559902143497
  sigma: 0.0015322358114881628
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 1.599506445251966
  sigma: 0.01991302003221335
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 0.43451734832764044
  sigma: 0.003196350859072132
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.4010812767571
  sigma: 0.0013601669346267812
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: 8.936047171183043
  sigma: 0.49037570512653467
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.0625881097023098 rad
  release_offset: 0.005434785663430516 s
fit:
  cost: 1061932.4561286008
  reduced_chi2: 803.3582388917029
  dof: 1858
  simulations: 285
  penalised_candidates: 0
  wall_s: 1375.1936778830004
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 6.942937047958689
    deploy_measured_s: 0.5589658504416521
    deploy_predicted_s: 0.5300289853561012
    deploy_error_ms: -28.936865085550934
    overshoot_measured_deg: -0.5567705936055808
    overshoot_predicted_deg: -0.9656064027016398
    position_rmse_mm: 7.184326198606001
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 7.017998832293001
    deploy_measured_s: 0.5538335969031638
    deploy_predicted_s: 0.5678560723943937
    deploy_error_ms: 14.022475491229924
    overshoot_measured_deg: -0.7908934905906185
    overshoot_predicted_deg: -0.9959298791405128
    position_rmse_mm: 6.710277749375857
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 3.1690364852406816
    deploy_measured_s: 0.7866302799341899
    deploy_predicted_s: 0.7785571248177919
    deploy_error_ms: -8.073155116397945
    overshoot_measured_deg: -0.7349327537304342
    overshoot_predicted_deg: -0.7896666565842165
    position_rmse_mm: 2.9355340914143646
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 6.972436784037118
    deploy_measured_s: 0.7426159938282626
    deploy_predicted_s: 0.7051049828405637
    deploy_error_ms: -37.51101098769893
    overshoot_measured_deg: -0.532736213990279
    overshoot_predicted_deg: -0.891887374949078
    position_rmse_mm: 7.197933827676065
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 4.417602132888928
    deploy_measured_s: 0.6097686236663526
    deploy_predicted_s: 0.6160070006374903
    deploy_error_ms: 6.238376971137605
    overshoot_measured_deg: -0.9496969764018385
    overshoot_predicted_deg: -0.9539168223106391
    position_rmse_mm: 4.099337654365228
