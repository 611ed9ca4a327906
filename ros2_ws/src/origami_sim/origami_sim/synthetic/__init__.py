"""Synthetic Vicon deployment campaign: SYNTHETIC data labelled as such, made from a known truth.

The real test data of the published prototype is not public, so ``bags/`` holds a campaign
modelled on the published one (MODEL.md section 4). The pipeline, one module per step:

- :mod:`~origami_sim.synthetic.trials`: the truth parameters of each trial, sampled from a
  seeded generator (per-trial seeds derived from the campaign seed);
- :mod:`~origami_sim.synthetic.truth`: the truth model (deliberately NOT the twin's default
  configuration) that produces the panel motion of one trial;
- :mod:`~origami_sim.synthetic.markers`: the 14 mm targets on each panel;
- :mod:`~origami_sim.synthetic.recording`: the Vicon recording emulator (noise, occlusions,
  dropped frames, segment poses fitted to the visible markers with
  :func:`origami_sim.model.rigid_fit.fit_rigid`, 100 Hz stamps);
- :mod:`~origami_sim.synthetic.trial_files`: the bag, its SYNTHETIC label and the truth file;
- :mod:`~origami_sim.synthetic.readme`: ``bags/README.md``;
- :mod:`~origami_sim.synthetic.generator`: one trial or a whole campaign, end to end.
"""
