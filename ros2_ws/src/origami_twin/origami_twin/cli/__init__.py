"""Command-line entry points of the twin (console scripts in ``setup.py``)."""
