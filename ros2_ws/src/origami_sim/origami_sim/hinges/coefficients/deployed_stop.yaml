# One-sided stiff contact at the deployed stop of fold 4-3. Fold coordinate x = -theta1
# (x > 0 folded); the contact acts only for x < stop.
# - stop = 1 deg, not 0: the 3.2 mm panels meet at their chamfered edges just short of flat,
#   and, as importantly for the model, the ideal rigid vertex is a bifurcation at the flat
#   state (the closed loop loses rank there, like the flat-folded start): a stop short of flat
#   keeps the model on its Miura branch. Set `stop: 0 deg` to study the ideal flat stop.
# - stiffness: the fold arrives at ~18 rad/s carrying ~0.33 J (effective inertia ~0.002
#   kg·m^2 in the prototype model); 5000 N·m/rad stops that within ~0.7 deg, before flat.
# - damping 2.5 N·m·s/rad gives a damping ratio of ~0.4 (restitution ~0.25) at that inertia.
# These are ASSUMED values, not measured: tune them against the settling seen in the bags.
name: deployed-stop
law: contact_stop
component: theta1
sign_map:
  theta1: -1
stop: 1 deg
stiffness: 5000 N*m/rad
damping: 2.5 N*m*s/rad
default_reading: damped
readings:
  damped:
    note: "penalty with damping (dissipates at every impact)"
  elastic:
    note: "no damping: a conservative stop, for energy-conservation checks"
    damping: 0 N*m*s/rad
