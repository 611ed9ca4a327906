# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, per-trial parameters at their mean
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 210278039723.50027 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.20963547684958064 N*m
  peak_moment_opposite: 0.3893230284349355 N*m
  linear_stiffness: 11.588112187235255 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 4199.072578080815 N*m/rad
  damping: 2.9284353236879115 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.0022608281495103562 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.05892658705726 rad
  stiffness: 36.45401506118942 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.0006322238086740164 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0006322238086740164 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0006322238086740164 N*m*s/rad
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
  created_utc: '2026-12-17T17:32:38+00:00'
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
  value: 3.54323434592754
  sigma: 0.22610035504643156
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 175.2635832787382
  sigma: 0.01967050100197841
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 36.45401506118942
  sigma: 1.7136171812022105
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 4199.072578080815
  sigma: 901.3492164119757
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 2.9284353236879115
  sigma: 0.36086039937116327
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 1.087743914651504
  sigma: 0.024669393453756423
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 2.2671039549924044
  sigma: 0.6335044895029406
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 0.6605579799419039
  sigma: 0.28823563913572325
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.80836040363354
  sigma: 0.07385685925823661
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -5.791547328269097
  sigma: 1.3053326393988844
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 1.0058556154745122
  sigma: 0.022406997237296077
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 2.164348834993653
  sigma: 0.6315860916726204
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.564985770555529
  sigma: 0.282199779386674
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.63965257993956
  sigma: 0.07255589594140081
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -0.8347571345117994
  sigma: 1.3405214031885164
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 1.081538721446477
  sigma: 0.03733032305586487
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 2.3887674614818795
  sigma: 0.6235217952287812
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 0.7131742291533572
  sigma: 0.41343488846259585
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 175.8344165617257
  sigma: 0.04247448844483277
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -4.254473994958808
  sigma: 2.7268349765246254
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 1.0165486398907475
  sigma: 0.02250872110540052
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 2.1937950972308977
  sigma: 0.49039155960776026
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 0.5733363719506106
  sigma: 0.2394872650709491
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.5203302280918
  sigma: 0.03612482565167374
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: -1.1870061312568951
  sigma: 1.6967870660530695
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.0652641016242668
  sigma: 0.026201461721750127
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 2.290125398852948
  sigma: 0.5331051955931703
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 0.6490646917686812
  sigma: 0.2761591098681082
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.686511894101
  sigma: 0.052977843351082514
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -4.439204353680753
  sigma: 1.3849478177236487
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: measured
  release_offset: -0.0033013977885354706 s
fit:
  cost: 1575720.9448847643
  reduced_chi2: 744.6837581895536
  dof: 1858
  simulations: 235
  penalised_candidates: 0
  wall_s: 30.842115133003972
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 16.600637412296976
    deploy_measured_s: 0.5589658504416521
    deploy_predicted_s: 0.4889103387358223
    deploy_error_ms: -70.05551170582986
    overshoot_measured_deg: -0.5567705936055839
    overshoot_predicted_deg: -0.9950563082327912
    position_rmse_mm: 16.597257835771945
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 9.669605326266478
    deploy_measured_s: 0.5538335969031639
    deploy_predicted_s: 0.5112099804315705
    deploy_error_ms: -42.62361647159341
    overshoot_measured_deg: -0.79089349059062
    overshoot_predicted_deg: -0.9954979583837502
    position_rmse_mm: 9.863244583743851
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 5.262577449782893
    deploy_measured_s: 0.7866302799341899
    deploy_predicted_s: 0.758211889482177
    deploy_error_ms: -28.418390452012886
    overshoot_measured_deg: -0.7349327537304359
    overshoot_predicted_deg: -0.8725707951568913
    position_rmse_mm: 5.4438657077554256
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 9.561775998177174
    deploy_measured_s: 0.7426159938282626
    deploy_predicted_s: 0.6944431441434322
    deploy_error_ms: -48.172849684830375
    overshoot_measured_deg: -0.5327362139902726
    overshoot_predicted_deg: -0.9481216726329759
    position_rmse_mm: 9.757277151861295
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 9.442327480323426
    deploy_measured_s: 0.6097686236663526
    deploy_predicted_s: 0.5721760291415626
    deploy_error_ms: -37.59259452479002
    overshoot_measured_deg: -0.949696976401849
    overshoot_predicted_deg: -0.9765687543671878
    position_rmse_mm: 9.547403420726893
