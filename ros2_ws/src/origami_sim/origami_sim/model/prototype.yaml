# The deployment-test prototype of MODEL.md section 1: one flat-foldable Miura-ori vertex,
# four acrylic panels P1..P4, three Kapton folds and the two-tape-spring fold 4-3.
# Units: every key names its unit (_m, _kg, _deg, _mm); the loader converts to SI.
#
# PATTERN FRAME (all body frames): origin at the vertex, z normal to the flat (deployed) sheet,
# x along fold 1-4. Fold rays from the vertex, in the sheet: fold 1-4 at 0 deg, fold 2-1 at
# +alpha, fold 3-2 at 180 deg (collinear with 1-4: the layout that reproduces the published sign
# pattern), fold 4-3 at -alpha. Panels between the rays: P1 [0, alpha] (sector alpha),
# P2 [alpha, 180] (180 - alpha), P3 [180, 360 - alpha] (180 - alpha), P4 [-alpha, 0] (alpha),
# i.e. the Miura sector angles (alpha, pi - alpha, pi - alpha, alpha) in order around the vertex.
# Every panel's body frame coincides with the pattern frame in the deployed state.
#
# HINGE FRAMES: each fold has A0 on its inbound panel and A1 on its outbound panel, coincident
# when deployed. a01 = axis_sign * (unit vector along the fold ray, away from the vertex),
# a02 = +z (the sheet normal; for the tape hinge: normal to the tape's chord plane), a03 =
# a01 x a02 (in the sheet, for fold 4-3 pointing from P4 across the fold into P3). The joint
# angle is the rotation of A1 about a01 (right-handed), zero when deployed. The axis signs below
# make the Miura motion follow the published sign pattern of MODEL.md section 3: folds 1-4 and
# 2-1 positive, fold 4-3 negative (theta1 -> -180 deg folded). Along the Miura motion:
# fold_2_1 = -theta1, fold_1_4 = fold_3_2 = rho, tan(rho / 2) = cos(alpha) tan(|theta1| / 2).
# The sign map from this physical theta1 to the Eq. 5 table angle belongs to the coefficient files.
name: miura_vertex_prototype

geometry:
  # Not published. 60 deg is the nominal value: a 292 mm rhombus panel of 3.2 mm acrylic then
  # weighs ~0.28 kg, the figure MODEL.md quotes for it. A model parameter: override freely.
  sector_angle_alpha_deg: 60.0
  fold_edge_length_m: 0.292
  panel_thickness_m: 0.0032
  # Panel outline: "parallelogram" = the two fold edges of each panel (fold_edge_length_m each)
  # spanning a parallelogram (a rhombus here). Alternatively give `panel_outlines_m` with a
  # polygon [[x, y], ...] (pattern frame, m) per panel.
  panel_outline: parallelogram

parts:
  # Measured range 350-369 g (MODEL.md); the per-panel assignment is not published, so every
  # panel takes the mid-range value. The mass is spread uniformly over the outline (the real
  # panels carry targets and hardware beyond the bare acrylic).
  panel_mass_kg: {P1: 0.3595, P2: 0.3595, P3: 0.3595, P4: 0.3595}
  # Four PLA plates, one per tape end: two on P4 (A0 side), two on P3 (A1 side).
  hinge_plate_mass_kg: 0.0078
  # Two steel tapes; half of each tape's mass is lumped with the plate at either end.
  tape_mass_kg: 0.0046
  # Tape centre lines along fold 4-3 from the vertex (not published: the quarter points).
  tape_positions_along_fold_m: [0.073, 0.219]
  # Plate + half-tape lumped point mass: distance from the fold line into its panel.
  plate_offset_from_fold_m: 0.015

folds:
  fold_1_4: {inbound: P4, outbound: P1, ray: "0", axis_sign: -1}
  fold_2_1: {inbound: P1, outbound: P2, ray: "+alpha", axis_sign: 1}
  fold_4_3: {inbound: P4, outbound: P3, ray: "-alpha", axis_sign: 1}
  # The loop is cut here: a revolute cut joint, closed by the constraint.
  fold_3_2: {inbound: P2, outbound: P3, ray: "180", axis_sign: 1}

# The tape-spring hinge frames of fold 4-3 (both tapes as ONE hinge).
tape_hinge:
  # Where the single equivalent hinge sits along the fold (the midpoint of the two tapes).
  along_fold_m: 0.146

variants:
  "1dof":
    description: fold 4-3 is a revolute about the fold line (Eq. 5 / Table A1 moment)
    fold_4_3_free: [theta1]
    # A0 origin relative to the fold line, [a02, a03] components in A0 (mm).
    a0_offset_mm: [0.0, 0.0]
  "4dof":
    description: fold 4-3 has q = [theta1, theta2, delta2, delta3]; theta3, delta1 frozen at 0
    fold_4_3_free: [theta1, theta2, delta2, delta3]
    # A0's origin (a point fixed to P4) is off the geometric fold line: 1.70 mm along a02 (about
    # half the panel thickness, on the tape side) and 6.04 mm along a03 (across the edge gap,
    # towards P3). The closed loop rotates P3 about the fold line, so
    # delta = (R1(theta1) - I) offset, which reproduces the published cup-down state exactly
    # (delta2 = -3.3 mm, delta3 = -12.1 mm at theta1 = -179.0 deg, to 0.01 mm). Cup-up's published
    # delta3 (-24.6 mm) is not reachable by this rigid kinematics (-12.2 mm).
    a0_offset_mm: [1.70, 6.04]

# Published initial states (MODEL.md section 3), all rates zero, root P4 at rest at the origin.
# Only theta1 of fold 4-3 is held when the state is assembled onto the closure constraint: the
# closed loop has one kinematic degree of freedom, so the other published values are not
# independent (the assembled values and their differences are reported).
initial_states:
  idealised:
    variant: "1dof"
    fold_1_4_deg: 180.0
    fold_2_1_deg: 180.0
    fold_4_3: {theta1_deg: -180.0}
    # The exact flat-folded stack is a bifurcation (the loop loses rank); start this far open.
    perturbation_deg: 0.5
  cup_up:
    variant: "4dof"
    fold_1_4_deg: 176.1
    fold_2_1_deg: 177.5
    fold_4_3: {theta1_deg: -176.4, theta2_deg: 5.4, delta2_mm: -3.5, delta3_mm: -24.6}
  cup_down:
    variant: "4dof"
    fold_1_4_deg: 179.6
    fold_2_1_deg: 178.5
    fold_4_3: {theta1_deg: -179.0, theta2_deg: 1.0, delta2_mm: -3.3, delta3_mm: -12.1}
