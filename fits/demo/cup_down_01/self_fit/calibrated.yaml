# Calibrated hinge set written by origami_calibrate: load it with --hinge-set <this file> or hinge_set:=<this file>.
name: calibrated
description: calibrated twin (tape_spring, 4dof) from cup_down_01, values of cup_down_01
laws:
- law: tape_spring
  sign_map:
    theta1: -1
  n_tapes: 2
  youngs_modulus: 202155139336.77466 Pa
  poisson_ratio: 0.3
  thickness: 0.00015 m
  radius: 0.02246 m
  arc_length: 0.02921 m
  length: 0.15 m
  peak_moment_equal: 0.1893231465294191 N*m
  peak_moment_opposite: 0.3516001292689212 N*m
  linear_stiffness: 11.140471144495434 N*m/rad
- law: contact_stop
  component: theta1
  sign_map:
    theta1: -1
  stop: 0.017453292519943295 rad
  stiffness: 4161.086340958904 N*m/rad
  damping: 2.8102094395227404 N*m*s/rad
- law: spring_damper
  damping:
    theta1: 0.002014787205830827 N*m*s/rad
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
      theta1: 0.000495867012483185 N*m*s/rad
  fold_2_1:
  - law: spring_damper
    damping:
      theta1: 0.000495867012483185 N*m*s/rad
  fold_3_2:
  - law: spring_damper
    damping:
      theta1: 0.000495867012483185 N*m*s/rad
lab_loads:
  gravity: 9.81 m/s^2
  offload_line_length: 1.83 m
provenance:
  generator: origami_calibrate (origami_twin.calibration)
  software: origami_twin 0.1.0, origami_sim 0.1.0
  created_utc: '2026-12-17T09:29:28+00:00'
  command: origami_twin.calibration.run.demo_twins
  variant: 4dof
  law: tape_spring
  trials:
  - name: cup_down_01
    bag: bags/cup_down_01
    sha256: 9ecbbc5dbbd0e95c591a5c34c35228108f96c9abf310857675188ce9bfab0b68
    orientation: cup_down
  note: fitted to SYNTHETIC trials (origami_synth, labelled in each bag); the parameters have a known
    truth, see bags/README.md
parameters:
- parameter: tape_modulus_scale
  unit: '1'
  value: 1.0107756966838732
  sigma: 0.0004923218755361493
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_4_3
  unit: N*mm*s/rad
  value: 2.0147872058308267
  sigma: 0.010117387008804365
  identifiable: true
  reason: null
  at_bound: false
- parameter: damping_kapton
  unit: N*mm*s/rad
  value: 0.49586701248318504
  sigma: 0.008101450054863688
  identifiable: true
  reason: null
  at_bound: false
- parameter: initial_fold[cup_down_01]
  unit: deg
  value: 178.74488433875325
  sigma: 0.0036042754872702937
  identifiable: true
  reason: null
  at_bound: false
- parameter: release_offset[cup_down_01]
  unit: ms
  value: -10.905902967506742
  sigma: 0.31531547428448803
  identifiable: true
  reason: null
  at_bound: false
trial_start:
  initial_fold: 3.1196867528076915 rad
  release_offset: -0.010905902967506743 s
fit:
  cost: 48717.32477576478
  reduced_chi2: 556.0294668820097
  dof: 323
  simulations: 32
  penalised_candidates: 0
  wall_s: 24.79196092499842
  trials:
  - trial: cup_down_01
    orientation: cup_down
    theta1_rmse_deg: 1.4196730711336583
    deploy_measured_s: 0.5166453505531322
    deploy_predicted_s: 0.51400255592138
    deploy_error_ms: -2.64279463175221
    overshoot_measured_deg: -0.4406183447360343
    overshoot_predicted_deg: -0.9955012227462958
    position_rmse_mm: 1.3185452444376848
