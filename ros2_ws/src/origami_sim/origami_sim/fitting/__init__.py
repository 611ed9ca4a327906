"""Hinge regression tool: fit Eq. 5 and Eq. 4 to your own torque data, judge, and export.

Pipeline: :func:`~origami_sim.fitting.hinge_csv.read_hinge_csv` (unit-declaring CSV) ->
:func:`~origami_sim.fitting.eq5_fit.fit_eq5` / :func:`~origami_sim.fitting.eq4_fit.fit_eq4`
(weighted, optionally robust least squares on a linear-in-coefficients design) ->
:mod:`~origami_sim.fitting.plots` (residual histogram, normal probability, fit over data) ->
:func:`~origami_sim.fitting.coefficient_file.write_coefficient_file` (a file the hinge loader reads as is).
The console script is ``hinge_fit`` (:mod:`origami_sim.cli.fit`).
"""
