# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated_cup_down_03
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, values of cup_down_03
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 201155923099.36563 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.20021880020592267 N*m
  peak_moment_opposite: 0.37183491466814217 N*m
  linear_stiffness: 11.085405813500204 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 4195.7532687721105 N*m/rad
  damping: 2.9300767229895364 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.0021689885640650444 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0586251280424044 rad
  stiffness: 36.43392282295937 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.000567017071437968 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.000567017071437968 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.000567017071437968 N*m*s/rad
lab_loads:
  gravity: 9.81 m/s^2
  offload_line_length: 1.83 m
provenance:
  source: /work/main/bags/cup_down_02, /work/main/bags/cup_down_03, /work/main/bags/cup_up_01, /work/main/bags/cup_up_02,
    /work/main/bags/cup_up_03
  source_sha256: ea16e89f67c5c6ffa5655a330ca326e54743b9ed1cafdf8d9c4eaecd4ef5a92c, f04f95e78c56d919018d5892a255759983a3044617d7a84e5d90f72053263f42,
    c1065696c8d791983f212ea06899a470023935c2336cdd274f6e05e7df455e72, af0ebfd56daf61d143e0dda767d9bda76d6aa9a671aff56ccf4f04868c8eddfa,
    8483ca72b5283ff61a492e2a7d9bb0488e14ee4208e8365ef3407099487ca957
  data: synthetic
  model: ''
  hinge_set: calibrated tape_spring (4dof)
  software_version: origami_msgs_py 0.1.0, origami_sim 0.1.0, vicon_replay 0.1.0, origami_twin 0.1.0
  command_line: origami_twin.calibration.run.demo_twins
  created_utc: '2026-12-17T18:13:44+00:00'
  generator: origami_calibrate (origami_twin.calibration)
  variant: 4dof
  law: tape_spring
  trials:
  - name: cup_down_02
    bag: /work/main/bags/cup_down_02
    sha256: ea16e89f67c5c6ffa5655a330ca326e54743b9ed1cafdf8d9c4eaecd4ef5a92c
    orientation: cup_down
  - name: cup_down_03
    bag: /work/main/bags/cup_down_03
    sha256: f04f95e78c56d919018d5892a255759983a3044617d7a84e5d90f72053263f42
    orientation: cup_down
  - name: cup_up_01
    bag: /work/main/bags/cup_up_01
    sha256: c1065696c8d791983f212ea06899a470023935c2336cdd274f6e05e7df455e72
    orientation: cup_up
  - name: cup_up_02
    bag: /work/main/bags/cup_up_02
    sha256: af0ebfd56daf61d143e0dda767d9bda76d6aa9a671aff56ccf4f04868c8eddfa
    orientation: cup_up
  - name: cup_up_03
    bag: /work/main/bags/cup_up_03
    sha256: 8483ca72b5283ff61a492e2a7d9bb0488e14ee4208e8365ef3407099487ca957
    orientation: cup_up
  note: fitted to SYNTHETIC trials (origami_synth, labelled in each bag); the parameters have a known
    truth, see bags/README.md
parameters:
- parameter: tape_peak_to_steady
  unit: '1'
  value: 3.5375374457795408
  sigma: 0.29128936682628837
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 175.24631094949078
  sigma: 0.10325256195020559
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 36.43392282295937
  sigma: 3.108062852096003
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 4195.7532687721105
  sigma: 429.78725410182403
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 2.9300767229895364
  sigma: 0.20533135976006978
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 1.0875329980890922
  sigma: 0.033728628806512485
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 2.2794868909224113
  sigma: 0.6370645312361013
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 0.6667046515520647
  sigma: 0.3012547149583859
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.80713860410714
  sigma: 0.08065261885064257
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -5.7530069262097525
  sigma: 1.5490990477133848
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 1.0057796154968281
  sigma: 0.03200411029064
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 2.168988564065044
  sigma: 0.644236872697524
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.567017071437968
  sigma: 0.30714309151759067
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.6386167312665
  sigma: 0.07781376371757416
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -0.8217508624160063
  sigma: 1.5769861706935084
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 1.081077142377409
  sigma: 0.05574555227306674
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 2.3993409960711576
  sigma: 0.6802929878899299
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 0.7212056832301512
  sigma: 0.5547978528227802
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 175.8312845093792
  sigma: 0.06864543495758696
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -4.1973118369088045
  sigma: 4.478411022651886
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 1.0165717062037198
  sigma: 0.04481327537881238
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 2.205808427317953
  sigma: 0.5765734570488266
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 0.5753091694437067
  sigma: 0.4224760095197789
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.5260763517249
  sigma: 0.057017865707308484
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: -1.210688038010447
  sigma: 1.9703965163629282
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.0650740413586557
  sigma: 0.039663605648834345
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 2.3045713161316552
  sigma: 0.5286370912674794
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 0.6550603680366764
  sigma: 0.32343182512883384
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.68486325211262
  sigma: 0.05624759035960193
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -4.411868461095127
  sigma: 1.4706841706676292
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.1178320331688307 rad
  release_offset: -0.0008217508624160062 s
fit:
  cost: 1626589.5724850148
  reduced_chi2: 750.887885712803
  dof: 1858
  simulations: 235
  penalised_candidates: 0
  wall_s: 35.566631237001275
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 16.78784385018493
    deploy_measured_s: 0.5589658504416521
    deploy_predicted_s: 0.48792058355590084
    deploy_error_ms: -71.0452668857513
    overshoot_measured_deg: -0.5567705936055839
    overshoot_predicted_deg: -0.9951373484088486
    position_rmse_mm: 16.774100731839336
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 9.937133598045662
    deploy_measured_s: 0.5538335969031639
    deploy_predicted_s: 0.5101878876041791
    deploy_error_ms: -43.64570929898481
    overshoot_measured_deg: -0.79089349059062
    overshoot_predicted_deg: -0.9192471459800142
    position_rmse_mm: 10.123895551768957
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 5.478704729956446
    deploy_measured_s: 0.7866302799341899
    deploy_predicted_s: 0.7574070277441541
    deploy_error_ms: -29.223252190035744
    overshoot_measured_deg: -0.7349327537304359
    overshoot_predicted_deg: -0.9951660967754944
    position_rmse_mm: 5.6669723141080945
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 10.096548515255524
    deploy_measured_s: 0.7426159938282626
    deploy_predicted_s: 0.6929446561095598
    deploy_error_ms: -49.6713377187028
    overshoot_measured_deg: -0.5327362139902726
    overshoot_predicted_deg: -0.990426010787491
    position_rmse_mm: 10.27274552552005
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 9.711327467133316
    deploy_measured_s: 0.6097686236663526
    deploy_predicted_s: 0.5707413362184188
    deploy_error_ms: -39.02728744793382
    overshoot_measured_deg: -0.949696976401849
    overshoot_predicted_deg: -0.9922346166099313
    position_rmse_mm: 9.806780859862533
