# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated_cup_up_03
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, values of cup_up_03
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 212720671661.91757 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.22823759592512466 N*m
  peak_moment_opposite: 0.4238698210038029 N*m
  linear_stiffness: 11.722722025579397 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 3810.022329459296 N*m/rad
  damping: 3.135491692271493 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.0028866699297839375 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0618725927187636 rad
  stiffness: 41.20659324335435 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.0008985678626802217 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0008985678626802217 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0008985678626802217 N*m*s/rad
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
  created_utc: '2026-12-18T00:37:41+00:00'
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
  value: 3.813348567189946
  sigma: 0.22632959669197802
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 175.432376969564
  sigma: 0.05166637814076552
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 41.20659324335435
  sigma: 2.8395352614990474
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 3810.022329459296
  sigma: 609.9779867354449
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 3.135491692271493
  sigma: 0.32139416720192676
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 1.1191314872096347
  sigma: 0.05309649348575445
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 2.920695300523554
  sigma: 0.6433413914443313
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 1.029021141173533
  sigma: 0.3733716748220219
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.75660637238457
  sigma: 0.08320682211279905
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -7.589290475642038
  sigma: 1.5005946114811033
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 1.0014261631738943
  sigma: 0.0458354189200785
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 2.481994206055484
  sigma: 0.6672042302175001
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.6917801140041666
  sigma: 0.3671946186149368
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.57460460295914
  sigma: 0.0794410409316614
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -0.4752874757053688
  sigma: 1.5667750130366405
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 1.1477964305807542
  sigma: 0.049482311963722526
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 3.2704635547098135
  sigma: 0.6231498893471987
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 0.8093385952526538
  sigma: 0.4926870946154185
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 175.87649973505893
  sigma: 0.06473205718519565
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -10.009785593961698
  sigma: 3.59448585376114
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 0.9866869316103466
  sigma: 0.04134011347666951
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 2.194482144321637
  sigma: 0.5637106401913662
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 0.5424996545144046
  sigma: 0.39571812902828785
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.45094539600888
  sigma: 0.049863144090566684
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: 0.04800436026099891
  sigma: 2.103137705581418
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.0636033583095879
  sigma: 0.05004186532581113
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 2.8866699297839373
  sigma: 0.5342551720727534
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 0.8985678626802217
  sigma: 0.38582050738305435
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.62690811819542
  sigma: 0.055892778000757586
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -3.7784385331972867
  sigma: 1.5380578620779664
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.100174386799955 rad
  release_offset: -0.003778438533197287 s
fit:
  cost: 1336171.3817847506
  reduced_chi2: 781.0623562213169
  dof: 1858
  sigma_includes_fixed: []
  simulations: 235
  penalised_candidates: 0
  wall_s: 130.42659578699386
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 15.795183108162947
    deploy_measured_s: 0.5589657044781837
    deploy_predicted_s: 0.49380819402512927
    deploy_error_ms: -65.15751045305446
    overshoot_measured_deg: -0.556476109670727
    overshoot_predicted_deg: -0.9177032484827599
    position_rmse_mm: 15.815959367253294
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 8.402400737157668
    deploy_measured_s: 0.5538336291864032
    deploy_predicted_s: 0.5188684420252841
    deploy_error_ms: -34.96518716111907
    overshoot_measured_deg: -0.8012380735788553
    overshoot_predicted_deg: -0.9949616391968498
    position_rmse_mm: 8.653913469424122
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 6.597889900519599
    deploy_measured_s: 0.7866284638343642
    deploy_predicted_s: 0.75143926716599
    deploy_error_ms: -35.18919666837428
    overshoot_measured_deg: -0.7310814309194362
    overshoot_predicted_deg: -0.9937257387524364
    position_rmse_mm: 6.804963484556041
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 4.27363027709494
    deploy_measured_s: 0.7426215794346371
    deploy_predicted_s: 0.7237860859243815
    deploy_error_ms: -18.835493510255596
    overshoot_measured_deg: -0.5436702662828753
    overshoot_predicted_deg: -0.6564159340926987
    position_rmse_mm: 4.463397169096425
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 5.766959851511699
    deploy_measured_s: 0.6097686339193608
    deploy_predicted_s: 0.5908761285862989
    deploy_error_ms: -18.89250533306186
    overshoot_measured_deg: -0.9341262532049552
    overshoot_predicted_deg: -0.9946487654867991
    position_rmse_mm: 5.987377206017506
