# Eq. 5 primary moment, Table A3 of doi:10.2514/1.A34938 (equal-sense fold fitted to the
# asymmetric data set, 4-DOF model). Values as printed. Readings chosen (MODEL.md section 2):
# - units: the table footnote says "N/mm"; read as N·mm (a moment), like Table A1.
# - the fit covers table angles 100-180 deg only; outside that range it is an extrapolation.
# - the opposite-sense branch (c1, c2) is not in Table A3: the paper's 4-DOF model reuses
#   Table A1's c1, c2, copied here with that provenance.
# - a2 and a3 are ~8,700 x Table A1's while the other terms are within 20 %: a lost 1e-4
#   exponent is suspected. `printed-*` readings use the table as printed (the paper's model as
#   published; it drives the fold AWAY from deployed over most of 20-165 deg); `scaled-*`
#   readings multiply a2 and a3 by 1e-4 (then it behaves like Table A1).
# - angle unit rad or deg, sign map and load sign exactly as for Table A1 (table_a1.yaml).
name: table-A3
law: eq5_primary_moment
source: "doi:10.2514/1.A34938, Table A3 (a2..b4); c1, c2 from Table A1"
units:
  moment: N*mm
  angle: rad
sign_map:
  theta1: -1
load_sign: 1
eps: 0.001
valid_range_deg: [100, 180]
coefficients:
  a2: 194.77
  a3: 120.18
  a4: 0.0
  a5: -14.78
  a6: -2.66
  b1: -23.93
  b2: 3.70
  b3: 0.15
  b4: -1.50e-4
  c1: -3.10e-5   # Table A1
  c2: 1.02e-5    # Table A1
default_reading: printed-rad
readings:
  printed-rad:
    note: "as printed, angle in radians (the paper's 4-DOF model as published)"
  printed-deg:
    note: "as printed, angle in degrees"
    units:
      angle: deg
  scaled-rad:
    note: "a2, a3 scaled by 1e-4 (suspected lost exponent), angle in radians"
    coefficient_scale: {a2: 1.0e-4, a3: 1.0e-4}
  scaled-deg:
    note: "a2, a3 scaled by 1e-4 (suspected lost exponent), angle in degrees"
    coefficient_scale: {a2: 1.0e-4, a3: 1.0e-4}
    units:
      angle: deg
