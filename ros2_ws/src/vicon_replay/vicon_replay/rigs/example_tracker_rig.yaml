# Rig description (vicon_replay.rig): how one test rig's Vicon recordings map onto the model.
# Written once per rig, reused for every trial recorded on it. `vicon_register <bag> --rig
# <this file>` fills in `registration` from one deployment trial; every later trial of the rig
# reuses it (re-register when a Vicon object is re-created or a target moves). Every tool reads
# recordings through it: `origami_campaign <folder> --rig <this file>`, the demo's `--rig`,
# `vicon_replay --ros-args -p rig:=<this file>` (without a stored registration they register
# from the trial's own motion, and say so).
#
# This example: Vicon Tracker with one subject per panel (vicon_bridge topics
# /vicon/panel1/panel1 ...), each object's origin at its markers' centroid and its axes along
# the world axes at the moment it was created: the segment frames are NOT the model's panel
# frames, so the registration is needed.
rig: example_tracker_rig
description: Vicon Tracker 3, one subject per panel, TransformStamped via vicon_bridge.

model:
  # The model file (geometry, fold layout, hinge frames). null: origami_sim's shipped
  # prototype.yaml. A relative path is relative to this file.
  file: null
  # Whose fold-4-3 hinge frame A0 defines the deltas: "4dof" or "1dof".
  variant: 4dof
  # Optional override of the model file's sector angle (deg), e.g. the one vicon_register
  # measured on this build (`--adopt-sector-angle` writes it here). null: the model file's.
  sector_angle_deg: null

# Optional: the orientation relative to gravity of the trials of this rig (cup_up, cup_down).
orientation: cup_down

# Which recorded topic carries which MODEL panel (P1..P4 of the model file; label your own
# panels by where they sit in the model's layout). `type` is one of:
#   TransformStamped  geometry_msgs/msg/TransformStamped (vicon_bridge: /vicon/<subject>/<segment>)
#   PoseStamped       geometry_msgs/msg/PoseStamped (vrpn_mocap: /vrpn_mocap/<tracker>/pose)
#   tf                a child frame of tf2_msgs/msg/TFMessage on `topic` (default /tf); give
#                     child_frame, e.g. panel1/panel1 (the ROS 2 vicon bridge's <subject>/<segment>)
#   markers           labelled markers (visualization_msgs/msg/MarkerArray, e.g. /vicon/markers);
#                     give `markers: {label: [x, y, z]}` in the MODEL panel frame (m): the pose is
#                     their rigid fit and needs no registration (see vicon_article)
# Optional per panel: reference_point_m: [x, y, z], a point ON the panel in the segment frame (m)
# that tells the registration on which side of the vertex the panel lies. Default: the segment
# origin (Tracker's markers' centroid, on the panel). Give it if an origin was moved off the panel.
panels:
  P1: {type: TransformStamped, topic: /vicon/panel1/panel1}
  P2: {type: TransformStamped, topic: /vicon/panel2/panel2}
  P3: {type: TransformStamped, topic: /vicon/panel3/panel3}
  P4: {type: TransformStamped, topic: /vicon/panel4/panel4}

# Written by vicon_register: per panel, the model panel frame in the segment frame
# (translation_m, quaternion_xyzw; model pose = segment pose * X, after the reflection
# y -> -y of world and segment when layout is "mirror"), with residuals (mm, deg), conditioning
# and provenance (bag, tool, time). null: not registered yet.
registration: null
