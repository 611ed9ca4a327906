"""Multibody deployment model, hinge laws, simulator and comparator of the origami twin.

The compiled engine (:mod:`origami_sim.dynamics`, the kernels of :mod:`origami_sim.hinges`)
caches its numba code keyed on the sources' content, not their path
(:mod:`origami_sim.numba_cache`), so every install of the same sources shares one compile.
"""
