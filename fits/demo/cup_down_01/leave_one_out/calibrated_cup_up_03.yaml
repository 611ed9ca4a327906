# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated_cup_up_03
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, values of cup_up_03
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 210228651633.48682 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.14657217975522038 N*m
  peak_moment_opposite: 0.2722054766882664 N*m
  linear_stiffness: 11.585390482541118 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 2047.5925352462596 N*m/rad
  damping: 1.5218064245697758 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.004107499864195169 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.0550722320469856 rad
  stiffness: 30.90670499148867 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.001003807213344243 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.001003807213344243 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.001003807213344243 N*m*s/rad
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
  created_utc: '2026-12-24T02:00:14+00:00'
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
  value: 2.4779278556771223
  sigma: 0.011957887068817334
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 175.04274500390437
  sigma: 0.0006312154364617858
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 30.90670499148867
  sigma: 0.045233776775722205
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 2047.5925352462596
  sigma: 4.472731107353482
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 1.5218064245697758
  sigma: 0.002027689353880411
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 0.8617550992967986
  sigma: 0.00046333994339212316
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 3.5858704869213773
  sigma: 0.015468765136164127
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 1.1234649799709762
  sigma: 0.006639884306927036
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.77340899970164
  sigma: 0.0028828490948663616
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -1.02226869944997
  sigma: 0.045576623312765296
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 0.9378250258557774
  sigma: 0.0006169789626729297
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 5.15079962809751
  sigma: 0.020294080355742865
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.7661670055684621
  sigma: 0.009179861401564435
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.652070099103
  sigma: 0.0027087514867077723
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -1.0544458621761996
  sigma: 0.051459646904391004
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 0.9770602821047436
  sigma: 0.0006399908060839159
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 4.3020916652406385
  sigma: 0.014918098831102112
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 1.1685167536315917
  sigma: 0.008176812904867947
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 176.05095639733406
  sigma: 0.001278146024907968
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -1.8107875594193732
  sigma: 0.08628473630524028
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 0.9400990452505862
  sigma: 0.0005213264498055698
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 4.420872069075161
  sigma: 0.013446885415693305
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 1.030476982192911
  sigma: 0.006196001647068576
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.52333446320696
  sigma: 0.001282006472390785
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: -1.0886537525424191
  sigma: 0.06573600766576451
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.051143258167434
  sigma: 0.0005982378980588679
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 4.107499864195169
  sigma: 0.016942406613695445
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 1.003807213344243
  sigma: 0.007868300984258818
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.58743859546325
  sigma: 0.0019914366613245395
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -0.39086220002007566
  sigma: 0.0535489242400497
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.099485513674088 rad
  release_offset: -0.00039086220002007566 s
fit:
  cost: 1110.9444407754254
  reduced_chi2: 1.2425411946429907
  dof: 1858
  sigma_includes_fixed: []
  simulations: 6380
  penalised_candidates: 0
  wall_s: 117.76866661700001
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 0.04515223707018091
    deploy_measured_s: 0.5589657044781837
    deploy_predicted_s: 0.5590052508687118
    deploy_error_ms: 0.03954639052805575
    overshoot_measured_deg: -0.556476109670727
    overshoot_predicted_deg: -0.5930054629109294
    position_rmse_mm: 0.11945832616848644
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 0.03649114036409946
    deploy_measured_s: 0.5538336291864032
    deploy_predicted_s: 0.5538024904709665
    deploy_error_ms: -0.031138715436695996
    overshoot_measured_deg: -0.8012380735788553
    overshoot_predicted_deg: -0.8599790466072357
    position_rmse_mm: 0.10662812762170143
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 0.033116960225141184
    deploy_measured_s: 0.7866284638343642
    deploy_predicted_s: 0.786570643880884
    deploy_error_ms: -0.057819953480198194
    overshoot_measured_deg: -0.7310814309194362
    overshoot_predicted_deg: -0.7310108884579726
    position_rmse_mm: 0.10715026414906637
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 0.03166346735045005
    deploy_measured_s: 0.7426215794346371
    deploy_predicted_s: 0.7426292719109359
    deploy_error_ms: 0.00769247629872627
    overshoot_measured_deg: -0.5436702662828753
    overshoot_predicted_deg: -0.537455499461327
    position_rmse_mm: 0.09583665482938815
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 0.03765731438888387
    deploy_measured_s: 0.6097686339193608
    deploy_predicted_s: 0.609764960335115
    deploy_error_ms: -0.003673584245800221
    overshoot_measured_deg: -0.9341262532049552
    overshoot_predicted_deg: -0.9767978885343687
    position_rmse_mm: 0.09441628265651807
