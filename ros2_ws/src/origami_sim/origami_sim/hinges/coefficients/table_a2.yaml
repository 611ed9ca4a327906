# Eq. 4 secondary loads, Table A2 of doi:10.2514/1.A34938 (prototype hinge assembly).
# Values exactly as printed; q order [theta1, theta2, theta3, delta1, delta2, delta3].
# Readings chosen (MODEL.md section 2):
# - units: moments N·mm, forces N (as the paper states), displacements mm; the angle unit of
#   the fit's q is not stated: `rad` (default) and `deg` readings ship.
# - sign map: the same FEA data set as Eq. 5, so the same table fold angle: theta1 mirrored
#   (theta1: -1); the other states are taken as the hinge states unchanged.
# - load sign: as for Eq. 5, table loads are read as loads on the outbound body (load_sign 1).
# - the loads are used as generalized loads conjugate to the hinge state (exact for the
#   displacements, a small-angle identity for M02, M03 about the Euler-angle axes).
name: table-A2
law: eq4_secondary_loads
source: "doi:10.2514/1.A34938, Table A2"
units:
  angle: rad
  length: mm
  moment: N*mm
  force: N
sign_map:
  theta1: -1
  theta2: 1
  theta3: 1
  delta1: 1
  delta2: 1
  delta3: 1
load_sign: 1
default_reading: rad
readings:
  rad:
    note: "angles of q in radians (default)"
  deg:
    note: "angles of q in degrees"
    units:
      angle: deg
loads:
  M02: {a1: 105.29e-3, a2: -318.17e-3, a3: -18.99e-3, a4: 22.12e-3, a5: 7.75, a6: -17.48,
        b11: 91.77, b22: -4.20e-6, b33: -1.83e-6, b44: -15.33e-3, b55: 216.17e-3, b66: 208.16e-3,
        b12: -198.66e-3, b13: 6.30e-3, b14: 10.26e-3, b15: -7.34, b16: -707.44e-3,
        b23: 5.46e-6, b24: 497.43e-3, b25: 6.37e-3, b26: 12.70e-3,
        b34: -342.40e-3, b35: -2.15e-3, b36: -2.42e-3, b45: -251.78, b46: -644.11, b56: -334.05e-3}
  M03: {a1: -69.86, a2: -123.21e-3, a3: -207.82e-3, a4: 15.40e-3, a5: 14.29, a6: -32.86,
        b11: 34.04, b22: -3.60e-6, b33: -1.71e-6, b44: -13.44e-3, b55: -11.03e-3, b66: -104.07e-3,
        b12: -105.69e-3, b13: -95.52e-3, b14: 5.02e-3, b15: 418.17e-3, b16: -15.65,
        b23: 4.99e-6, b24: 431.36e-3, b25: 2.49e-3, b26: 14.99e-3,
        b34: -314.80e-3, b35: -288.38, b36: -2.48e-3, b45: -13.29, b46: -698.39, b56: 395.28e-3}
  N01: {a1: -129.75e-3, a2: 207.75, a3: -890.34, a4: 60.89, a5: -7.19e-3, a6: -23.56e-3,
        b11: -109.58e-3, b22: -2.08e-3, b33: -481.68, b44: -5.83, b55: 178.22e-6, b66: 61.87e-6,
        b12: -292.91, b13: -397.31, b14: 27.98, b15: 547.87e-6, b16: -18.69e-3,
        b23: 2.03e-3, b24: 220.90, b25: 9.77, b26: 18.64,
        b34: -106.69, b35: -7.46, b36: 1.55, b45: -601.34e-3, b46: -384.07e-3, b56: 812.43e-6}
  N02: {a1: -768.48e-3, a2: -94.46, a3: 288.94, a4: -4.33, a5: 151.34e-3, a6: -334.97e-3,
        b11: 343.78e-3, b22: 1.25e-3, b33: 557.51, b44: 3.59, b55: 656.73e-6, b66: 1.41e-3,
        b12: 61.40, b13: 133.37, b14: -2.49, b15: -5.14e-3, b16: -143.05e-3,
        b23: -1.31e-3, b24: -127.77, b25: -3.78, b26: -3.34,
        b34: 85.12, b35: -480.06e-3, b36: -1.22, b45: 65.04e-3, b46: 89.92e-3, b56: 2.64e-3}
  N03: {a1: 723.68e-3, a2: 173.97, a3: -528.02, a4: 3.10, a5: -164.95e-3, a6: 333.49e-3,
        b11: -599.31e-3, b22: -1.97e-3, b33: -1.07e-3, b44: -5.80, b55: 4.58e-3, b66: 2.54e-3,
        b12: -89.76, b13: -248.77, b14: 500.11e-3, b15: -49.82e-3, b16: 85.93e-3,
        b23: 2.34e-3, b24: 200.22, b25: 5.16, b26: 7.30,
        b34: -157.63, b35: 1.35, b36: 1.84, b45: 80.53e-3, b46: -219.37e-3, b56: -1.33e-3}
