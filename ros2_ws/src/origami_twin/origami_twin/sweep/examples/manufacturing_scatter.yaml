# Monte Carlo of manufacturing scatter: how much do the deployment time, peak rate and released
# energy of the cup-down prototype scatter with the tapes' tolerances, the panel mass and the
# initial fold angle at release? 1,000 runs of 1.5 s, 4-DOF model, physical hinge law.
# The spreads are ASSUMED tolerances (not measured): edit them for your tapes.
name: manufacturing_scatter
description: >-
  Tape thickness, radius and snap-through peak moment, panel P3 mass (measured range
  350-369 g) and the released fold angle scattered; cup-down preset, 4-DOF, physical law.
base:
  preset: cup_down
  hinge_set: physical
  options: {duration: 1.5, integrator: adaptive, rtol: 1.0e-8}
design:
  method: monte_carlo
  runs: 1000
  seed: 20261217
parameters:
  hinge.tape_spring_prototype.thickness:
    unit: mm
    distribution: normal
    mean: 0.15
    std: 0.003
  hinge.tape_spring_prototype.radius:
    unit: mm
    distribution: normal
    mean: 22.46
    std: 0.25
  hinge.tape_spring_prototype.peak_moment_equal:
    unit: N*mm
    distribution: truncnormal
    mean: 168.8
    std: 15.0
    low: 120.0
    high: 220.0
  model.parts.panel_mass_kg.P3:
    distribution: uniform
    low: 0.350
    high: 0.369
  initial.fold_4_3/theta1:
    unit: deg
    distribution: uniform
    low: -179.5
    high: -177.5
metrics:
  - deployment_time_s
  - peak_rate_rad_per_s
  - peak_kinetic_energy_J
  - energy_released_J
  - overshoot_rad
  - closure_gap_max_m
