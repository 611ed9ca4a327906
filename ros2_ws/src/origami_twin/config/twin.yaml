# Parameters of the twin's nodes for a full ROS 2 install (used by launch/twin.launch.py).
# Every name below is a declared parameter of its node (checked by tests/test_review_launch.py).
# Units: s, Hz, deg where the name says so; paths are relative to the working directory.
vicon_replay:
  ros__parameters:
    rate: 1.0                 # speed factor (1 = recorded timing)
    start_paused: true        # wait for ~/resume: start the others, then resume (nothing lost)
    clock_frequency: 100.0    # /clock rate (Hz of wall time)
    derive_hinge_states: true # measured hinge states from the panel poses
    subject: origami
origami_sim:
  ros__parameters:
    use_sim_time: true        # follow the replay's /clock
    initial_state: measured   # start from the measured state at the clamp release
    integrator: adaptive
    publish_rate: 100.0       # Hz
    subject: origami
comparator:
  ros__parameters:
    use_sim_time: true
    output_dir: out           # comparison bag, .rrd and summary.json go here
    overwrite: false          # refuse to replace an earlier comparison bag (choose output_dir)
    subject: origami
    deployment_threshold_deg: 5.0
panel_markers:
  ros__parameters:
    use_sim_time: true
    subject: origami
    prediction: a_priori      # colour of the predicted meshes: a_priori (orange), calibrated (green)
