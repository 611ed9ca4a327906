# Physics-based tape-spring law of the prototype's fold 4-3: two identical steel tapes
# (MODEL.md Table 2) as ONE hinge, classical Seffen-Pellegrino moment-rotation theory.
# Derived by origami_sim.hinges.tape_spring from this geometry (per tape):
#   D = E t^3 / 12(1 - nu^2) = 0.0618 N·m, alpha = arc / radius = 1.3005 rad,
#   steady moment equal sense (1 - nu) D alpha = 56.3 N·mm, opposite (1 + nu) D alpha = 104.5 N·mm,
#   pre-buckling stiffness E I / L = 11.0 N·m/rad (I of the circular-arc section).
# The peak (snap-through) moments are NOT given by the theory in closed form: the values below
# are an ASSUMPTION of 3 x the steady moment per sense (measure or fit them for your tape).
# Sign map: fold coordinate x = -theta1 (the paper's folded joint angle is -180 deg), x > 0 is
# the equal-sense fold that the tapes deploy from.
name: tape-spring-prototype
law: tape_spring
sign_map:
  theta1: -1
n_tapes: 2
youngs_modulus: 200 GPa
poisson_ratio: 0.3
thickness: 0.15 mm
radius: 22.46 mm
arc_length: 29.21 mm
length: 150 mm
peak_moment_equal: 168.8 N*mm
peak_moment_opposite: 313.5 N*mm
