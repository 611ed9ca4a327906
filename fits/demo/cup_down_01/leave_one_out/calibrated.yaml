# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, per-trial parameters at their mean
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 210281747799.8758 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.20964794755999383 N*m
  peak_moment_opposite: 0.3893461883257029 N*m
  linear_stiffness: 11.58831653384746 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 4198.541806240073 N*m/rad
  damping: 2.9284806621657955 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.0022610316078939922 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0589329711537325 rad
  stiffness: 36.45421691604172 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.0006323048020941242 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0006323048020941242 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0006323048020941242 N*m*s/rad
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
  created_utc: '2026-12-17T17:56:42+00:00'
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
  value: 3.543382639845782
  sigma: 0.22859638703000815
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 175.26394906052207
  sigma: 0.01783795841622852
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 36.45421691604172
  sigma: 1.6649215054303474
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 4198.541806240073
  sigma: 904.3278069312671
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 2.9284806621657955
  sigma: 0.35977522074608326
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 1.087823498172356
  sigma: 0.02543401238135286
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 2.268171103578677
  sigma: 0.6319819765933703
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 0.6608517397020742
  sigma: 0.2900367675213498
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.80839903233982
  sigma: 0.07278165704732877
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -5.793281718440675
  sigma: 1.2832596446800348
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 1.0058433633989514
  sigma: 0.022874221645770975
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 2.164804875478959
  sigma: 0.6317026312030014
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.5651251706083823
  sigma: 0.28340913447083776
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.63957716578562
  sigma: 0.0713852270013059
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -0.834139845613327
  sigma: 1.31980125967136
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 1.081547327323594
  sigma: 0.03879399923771125
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 2.388804992963712
  sigma: 0.6293771312443835
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 0.7132860412538378
  sigma: 0.42493219824375716
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 175.83441334657485
  sigma: 0.04327373383118598
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -4.257092333768042
  sigma: 2.702198041852379
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 1.01656236116969
  sigma: 0.024388627376016384
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 2.1936884479917333
  sigma: 0.5005921938510592
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 0.573318743246798
  sigma: 0.2564228702818009
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.52037730537648
  sigma: 0.03595482818809196
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: -1.188098859629564
  sigma: 1.6695399740809558
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.065267144932303
  sigma: 0.027089807905193032
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 2.2896886194568786
  sigma: 0.5332854782051788
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 0.6489423156595289
  sigma: 0.28003491762167526
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.68654665734726
  sigma: 0.052288132717004936
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -4.440663478095474
  sigma: 1.3673651918749692
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: measured
  release_offset: -0.0033026552471094165 s
fit:
  cost: 1574699.1081666583
  reduced_chi2: 744.5927046419489
  dof: 1858
  simulations: 235
  penalised_candidates: 0
  wall_s: 28.79198350400111
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 16.59587212624393
    deploy_measured_s: 0.5589658504416521
    deploy_predicted_s: 0.48893490639396137
    deploy_error_ms: -70.03094404769078
    overshoot_measured_deg: -0.5567705936055839
    overshoot_predicted_deg: -0.9950670921733988
    position_rmse_mm: 16.592756374350795
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 9.660029759128921
    deploy_measured_s: 0.5538335969031639
    deploy_predicted_s: 0.5112503699265104
    deploy_error_ms: -42.583226976653506
    overshoot_measured_deg: -0.79089349059062
    overshoot_predicted_deg: -0.9954975043912255
    position_rmse_mm: 9.853915802055969
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 5.255605142056338
    deploy_measured_s: 0.7866302799341899
    deploy_predicted_s: 0.7582349513335032
    deploy_error_ms: -28.39532860068672
    overshoot_measured_deg: -0.7349327537304359
    overshoot_predicted_deg: -0.8600587035521641
    position_rmse_mm: 5.436690423135065
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 9.554391143322832
    deploy_measured_s: 0.7426159938282626
    deploy_predicted_s: 0.6944719423261225
    deploy_error_ms: -48.14405150214007
    overshoot_measured_deg: -0.5327362139902726
    overshoot_predicted_deg: -0.9707503094610559
    position_rmse_mm: 9.750064245029252
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 9.437024113077927
    deploy_measured_s: 0.6097686236663526
    deploy_predicted_s: 0.5722252683220379
    deploy_error_ms: -37.54335534431475
    overshoot_measured_deg: -0.949696976401849
    overshoot_predicted_deg: -0.9765275679170152
    position_rmse_mm: 9.542328379209602
