# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated_cup_up_03
description: calibrated twin (tape_spring, 4dof) from cup_down_02, cup_down_03, cup_up_01, cup_up_02,
  cup_up_03, values of cup_up_03
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 212253189495.6013 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.22793326649284174 N*m
  peak_moment_opposite: 0.4233046377724204 N*m
  linear_stiffness: 11.696959773867674 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 3784.8079516689227 N*m/rad
  damping: 3.1476348757680404 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.002853266727495107 N*m*s/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: 1
  stop: -3.061863497008988 rad
  stiffness: 40.77879013418057 N*m/rad
  damping: 0 N*m*s/rad
other_folds:
  fold_1_4:
  - law: spring_damper
    damping:
      theta1: 0.0008976645356019844 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.0008976645356019844 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.0008976645356019844 N*m*s/rad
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
  created_utc: '2026-12-17T18:20:36+00:00'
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
  value: 3.816651494119533
  sigma: 0.22393635081478655
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_onset
  unit: deg
  value: 175.43185582378217
  sigma: 0.0461721074219709
  identifiable: true
  reason: null
  at_bound: false
- parameter: preload_stiffness
  unit: N*m/rad
  value: 40.77879013418057
  sigma: 2.72891676235996
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_stiffness
  unit: N*m/rad
  value: 3784.8079516689227
  sigma: 621.1577559478739
  identifiable: true
  reason: null
  at_bound: false
- parameter: stop_damping
  unit: N*m*s/rad
  value: 3.1476348757680404
  sigma: 0.30740374280032184
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_02]
  unit: '1'
  value: 1.116124020407256
  sigma: 0.05716974510117592
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_02]
  unit: N*mm*s/rad
  value: 3.0008588667906215
  sigma: 0.6604042510378915
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_02]
  unit: N*mm*s/rad
  value: 1.0501212509306912
  sigma: 0.39095302453718944
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_02]
  unit: deg
  value: 178.75347114224178
  sigma: 0.08212393871850172
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_02]
  unit: ms
  value: -7.697388607171323
  sigma: 1.494051316999563
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_down_03]
  unit: '1'
  value: 1.001705024379669
  sigma: 0.04801573048934433
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_down_03]
  unit: N*mm*s/rad
  value: 2.4819512623754587
  sigma: 0.6801782895258075
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_down_03]
  unit: N*mm*s/rad
  value: 0.692239470674938
  sigma: 0.3765072672207303
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_03]
  unit: deg
  value: 178.57399699952288
  sigma: 0.07825389631978093
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_03]
  unit: ms
  value: -0.4379763616294309
  sigma: 1.5700996097604365
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_01]
  unit: '1'
  value: 1.1473795255670416
  sigma: 0.04111233970150725
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_01]
  unit: N*mm*s/rad
  value: 3.247370793623366
  sigma: 0.5095608738677136
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_01]
  unit: N*mm*s/rad
  value: 0.7584787281921066
  sigma: 0.37825071139885946
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_01]
  unit: deg
  value: 175.88094091017425
  sigma: 0.06440627135561833
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_01]
  unit: ms
  value: -9.851876032783938
  sigma: 3.226077927608277
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_02]
  unit: '1'
  value: 0.9878999495013909
  sigma: 0.04727919411238787
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_02]
  unit: N*mm*s/rad
  value: 2.193346106440813
  sigma: 0.5801814622477862
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_02]
  unit: N*mm*s/rad
  value: 0.5385453540542203
  sigma: 0.44795707899049897
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_02]
  unit: deg
  value: 176.4556599913597
  sigma: 0.04897090115995568
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_02]
  unit: ms
  value: 0.01971421848839458
  sigma: 2.030310698904226
  identifiable: true
  reason: null
  at_bound: false
- parameter: tape_modulus_scale[cup_up_03]
  unit: '1'
  value: 1.0612659474780064
  sigma: 0.052572097308790686
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3[cup_up_03]
  unit: N*mm*s/rad
  value: 2.853266727495107
  sigma: 0.5434123733414761
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton[cup_up_03]
  unit: N*mm*s/rad
  value: 0.8976645356019843
  sigma: 0.4014458402267231
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_up_03]
  unit: deg
  value: 177.6202868646954
  sigma: 0.05503322927308039
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_up_03]
  unit: ms
  value: -3.6362612590446624
  sigma: 1.5324789958082945
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.1000588241257705 rad
  release_offset: -0.0036362612590446625 s
fit:
  cost: 1293856.2663393002
  reduced_chi2: 770.8489873465122
  dof: 1858
  simulations: 235
  penalised_candidates: 0
  wall_s: 23.154136817000108
  engine:
    integrator: adaptive
    rtol: 1.0e-08
    step: 0.00025
    output_rate: 500.0
  trials:
  - trial: cup_down_02
    orientation: cup_down
    theta1_rmse_deg: 15.177673149871815
    deploy_measured_s: 0.5589657044781837
    deploy_predicted_s: 0.49776968059076254
    deploy_error_ms: -61.19602388742118
    overshoot_measured_deg: -0.556476109670727
    overshoot_predicted_deg: -0.9659697809690541
    position_rmse_mm: 15.215759662015174
  - trial: cup_down_03
    orientation: cup_down
    theta1_rmse_deg: 8.065497602464966
    deploy_measured_s: 0.5538336291864032
    deploy_predicted_s: 0.5202652673892265
    deploy_error_ms: -33.568361797176706
    overshoot_measured_deg: -0.8012380735788553
    overshoot_predicted_deg: -0.9947293593736235
    position_rmse_mm: 8.32689852360408
  - trial: cup_up_01
    orientation: cup_up
    theta1_rmse_deg: 6.939857254622806
    deploy_measured_s: 0.7866284638343642
    deploy_predicted_s: 0.7495861253692441
    deploy_error_ms: -37.042338465120174
    overshoot_measured_deg: -0.7310814309194362
    overshoot_predicted_deg: -0.9941901391425637
    position_rmse_mm: 7.1518448431249135
  - trial: cup_up_02
    orientation: cup_up
    theta1_rmse_deg: 4.317014979843701
    deploy_measured_s: 0.7426215794346371
    deploy_predicted_s: 0.7236350902978481
    deploy_error_ms: -18.986489136789018
    overshoot_measured_deg: -0.5436702662828753
    overshoot_predicted_deg: -0.8572141983947908
    position_rmse_mm: 4.518204072615499
  - trial: cup_up_03
    orientation: cup_up
    theta1_rmse_deg: 5.345557974230834
    deploy_measured_s: 0.6097686339193608
    deploy_predicted_s: 0.5941165278263513
    deploy_error_ms: -15.652106093009488
    overshoot_measured_deg: -0.9341262532049552
    overshoot_predicted_deg: -0.9896874303234652
    position_rmse_mm: 5.5838954859328105
