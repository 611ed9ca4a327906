"""The twin's orchestration, top of the package stack.

``origami_msgs_py`` (contract) <- ``origami_sim`` (model, engine, hinges, comparison core, nodes)
<- ``vicon_replay`` (replay, importers, the measured side) <- ``origami_twin`` (this package: what
spans the suite). Nothing imports this package.
"""
