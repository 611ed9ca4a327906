# Named hinge sets for fold 4-3 (the `hinge_set` parameter of the simulator and the batch
# command). Each set is a sum of laws from the files in this folder, under a named reading.
# `variant`: which multibody variant the set is meant for (1dof, 4dof or any).
# `published: true` marks the paper's coefficient sets (reproduction runs, flagged by the
# energy-budget check); the default, `physical`, is the one to trust for a new run.
# The physical sets load only theta1 (M01): in the 4-DOF variant the closed loop slaves the
# secondary states (theta2, delta2, delta3) to theta1, so they need no law of their own there.
default: physical
sets:
  physical:
    description: "physics-based tape-spring law (2 tapes, from geometry) + damped stop 1 deg short of flat"
    variant: any
    published: false
    laws:
      - {file: tape_spring_prototype.yaml}
      - {file: deployed_stop.yaml}
  physical-conservative:
    description: "physics-based tape-spring law + elastic (undamped) stop 1 deg short of flat: conservative"
    variant: any
    published: false
    laws:
      - {file: tape_spring_prototype.yaml}
      - {file: deployed_stop.yaml, reading: elastic}
  tape-only:
    description: "physics-based tape-spring law alone (no stop: the fold can reach flat)"
    variant: any
    published: false
    laws:
      - {file: tape_spring_prototype.yaml}
  physical-damped:
    description: "physics-based tape-spring law + damped stop 1 deg short of flat + light viscous damping"
    variant: any
    published: false
    laws:
      - {file: tape_spring_prototype.yaml}
      - {file: deployed_stop.yaml}
      - {file: structural_damping.yaml}
  published-A1-rad:
    description: "Eq. 5 / Table A1, angle in rad (the 1-DOF model as published)"
    variant: 1dof
    published: true
    laws:
      - {file: table_a1.yaml, reading: rad}
  published-A1-deg:
    description: "Eq. 5 / Table A1, angle in deg"
    variant: 1dof
    published: true
    laws:
      - {file: table_a1.yaml, reading: deg}
  published-A3-printed-rad:
    description: "Eq. 5 / Table A3 as printed + Eq. 4 / Table A2, angles in rad (4-DOF as published)"
    variant: 4dof
    published: true
    laws:
      - {file: table_a3.yaml, reading: printed-rad}
      - {file: table_a2.yaml, reading: rad}
  published-A3-printed-deg:
    description: "Eq. 5 / Table A3 as printed + Eq. 4 / Table A2, angles in deg"
    variant: 4dof
    published: true
    laws:
      - {file: table_a3.yaml, reading: printed-deg}
      - {file: table_a2.yaml, reading: deg}
  published-A3-scaled-rad:
    description: "Eq. 5 / Table A3 with a2, a3 x 1e-4 + Eq. 4 / Table A2, angles in rad"
    variant: 4dof
    published: true
    laws:
      - {file: table_a3.yaml, reading: scaled-rad}
      - {file: table_a2.yaml, reading: rad}
  published-A3-scaled-deg:
    description: "Eq. 5 / Table A3 with a2, a3 x 1e-4 + Eq. 4 / Table A2, angles in deg"
    variant: 4dof
    published: true
    laws:
      - {file: table_a3.yaml, reading: scaled-deg}
      - {file: table_a2.yaml, reading: deg}
