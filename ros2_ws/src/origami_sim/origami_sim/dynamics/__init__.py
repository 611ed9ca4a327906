"""Spatial algebra, joints, articulated-body dynamics, loop closure and integrators (SI units)."""
