"""The prototype as data: geometry, mass properties, hinge frames, variants and initial states.

- :func:`origami_sim.model.prototype.load_model` ``(path=None, **overrides) -> PrototypeModel``:
  reads ``prototype.yaml`` (its comments define the pattern frame, the fold rays, the hinge frames
  A0/A1 and the sign conventions); ``PrototypeModel.system(variant, hinge_laws, ...)`` packs the
  multibody system.
- :mod:`origami_sim.model.assembly`: presets (:func:`preset_request`), the Miura closed form
  (:func:`miura_rho`) and :func:`assemble` (consistent initial states holding fold 4-3's theta1).
- :func:`origami_sim.model.hinge_states.hinge_states_from_panel_poses` ``(model, poses,
  variant="4dof") -> {contract name: value}``: hinge states from four panel poses in world,
  with the same frame definitions as the simulator.
"""
