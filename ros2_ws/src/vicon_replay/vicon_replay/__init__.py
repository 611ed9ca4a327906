"""Replay of recorded Vicon bags and import of C3D, Nexus CSV and TRC files."""
