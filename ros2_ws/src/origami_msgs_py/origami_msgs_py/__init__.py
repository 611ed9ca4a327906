"""The topic contract of the origami deployment twin.

One place says what crosses a process boundary: topic names, message types (standard
common_interfaces only), frame ids, units, QoS profiles and hinge-state naming
(:mod:`origami_msgs_py.contract`); typed, ROS-free data classes
(:mod:`origami_msgs_py.samples`); converters between those and ROS messages
(:mod:`origami_msgs_py.convert`); and rosbags helpers to write and read the same topics in
bags (:mod:`origami_msgs_py.bag`).
"""
