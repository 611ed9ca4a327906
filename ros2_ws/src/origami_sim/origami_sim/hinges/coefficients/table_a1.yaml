# Eq. 5 primary moment, Table A1 of doi:10.2514/1.A34938 (nominal symmetric fold, 1-DOF model).
# Values exactly as printed. Readings chosen for the paper's ambiguities (MODEL.md section 2):
# - units: moments N·mm (as the paper states); the angle unit of the fit is not stated, so
#   both readings ship: `rad` (default, the one an independent check used) and `deg`.
# - sign map: the paper's initial fold-4-3 joint angle is -180 deg while the deploying branch
#   of Eq. 5 is theta1 > 0, so the table angle is the MIRRORED hinge theta1 (theta1: -1).
# - load sign: the table moment is read as the moment on the outbound body conjugate to the
#   table angle (negative drives the fold towards deployed): the only reading under which the
#   tapes deploy the structure from 179 deg.
# - eps = 0.001 is the paper's numerical buffer, in the table's angle unit.
# - c1, c2 are kept as printed although they are orders of magnitude below any plausible
#   opposite-sense stiffness (the energy-budget check and the physics-based law say so).
name: table-A1
law: eq5_primary_moment
source: "doi:10.2514/1.A34938, Table A1 (static FEA of the prototype tape pair)"
units:
  moment: N*mm
  angle: rad
sign_map:
  theta1: -1
load_sign: 1
eps: 0.001
coefficients:
  a2: 2.24e-2
  a3: 1.43e-2
  a4: 0.0
  a5: -18.54
  a6: -3.43
  b1: -21.26
  b2: 4.08
  b3: 0.16
  b4: -1.62e-4
  c1: -3.10e-5
  c2: 1.02e-5
default_reading: rad
readings:
  rad:
    note: "fit angle in radians (default; the reading of the independent check in MODEL.md)"
  deg:
    note: "fit angle in degrees (eps = 0.001 deg); releases far more energy than rad"
    units:
      angle: deg
