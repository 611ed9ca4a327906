# One-sided stiff, damped contact at the deployed stop of fold 4-3 (the panels' edges meet
# when flat). Fold coordinate x = -theta1 (x > 0 folded), stop at x = 0: the contact acts only
# past flat (x < 0). Stiffness ~10 x the tapes' pre-buckling stiffness (2 x 11.0 N·m/rad);
# damping gives a restitution of roughly 0.2 for a panel inertia of order 0.01 kg·m^2.
# These are ASSUMED values, not measured: tune them against the settling seen in the bags.
name: deployed-stop
law: contact_stop
component: theta1
sign_map:
  theta1: -1
stop: 0 deg
stiffness: 200 N*m/rad
damping: 1.0 N*m*s/rad
