"""Sweeps of the deployment model: a YAML sweep file in, one Parquet row per run out.

- :mod:`~origami_twin.sweep.spec`: the sweep file (schema, validation): :func:`load_sweep`.
- :mod:`~origami_twin.sweep.design`: the rows (grid, Monte Carlo, Latin hypercube, Sobol).
- :mod:`~origami_twin.sweep.runner`: the per-run function (a diverging run is a row).
- :mod:`~origami_twin.sweep.metrics`: deployment time, peak, overshoot, energy, closure error.
- :mod:`~origami_twin.sweep.store`: incremental Parquet parts, resume, the final table.
- :mod:`~origami_twin.sweep.driver`: :func:`run_sweep` on the execution layer
  (:mod:`origami_twin.execution`).
- :mod:`~origami_twin.sweep.plots`, :mod:`~origami_twin.sweep.sensitivity`: PNGs, Sobol indices.

The command line is ``origami_sweep`` (:mod:`origami_twin.cli.sweep`); example sweep files are
in ``examples/``.
"""
