"""The prototype as data: geometry, mass properties, hinge frames, variants and initial states."""
