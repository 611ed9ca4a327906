"""Multibody deployment model, hinge laws, simulator and comparator of the origami twin."""
