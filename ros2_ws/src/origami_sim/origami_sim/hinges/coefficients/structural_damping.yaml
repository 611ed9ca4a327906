# Light viscous damping on the fold angle of fold 4-3 (tape and air losses). ASSUMED value:
# at the ~6 rad/s peak deployment rate it dissipates a few percent of the tapes' 0.36 J.
name: structural-damping
law: spring_damper
damping:
  theta1: 0.002 N*m*s/rad
