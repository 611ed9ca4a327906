# Design sweep: which sector angle, tape count and tape width (arc length of the tape's
# cross-section) deploy reliably, how fast, and how hard do they hit the deployed stop?
# Full factorial grid, 5 x 3 x 3 = 45 runs of 1.5 s, cup-down preset, 4-DOF, physical law.
name: sector_angle_design
description: >-
  Sector angle alpha 50-70 deg x 1-3 tapes x tape arc length 25-33 mm (width of the tape's
  curved section); everything else the shipped prototype.
base:
  preset: cup_down
  hinge_set: physical
  options: {duration: 1.5, integrator: adaptive, rtol: 1.0e-8}
design:
  method: grid
parameters:
  model.geometry.sector_angle_alpha_deg:
    linspace: [50.0, 70.0, 5]
  hinge.tape_spring_prototype.n_tapes:
    values: [1, 2, 3]
  hinge.tape_spring_prototype.arc_length:
    unit: mm
    values: [25.0, 29.21, 33.0]
