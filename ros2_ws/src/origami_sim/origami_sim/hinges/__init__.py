"""Hinge load laws: the plugin interface, the published fits, physics-based and linear laws."""
