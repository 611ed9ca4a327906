"""Calibration of the twin from deployment tests (ROS-free; console script ``origami_calibrate``).

Modules, in the order data flows:

- :mod:`.parameters`: the estimable parameters (unit, bounds, prior, shared or per trial) and
  parameter files.
- :mod:`.trials`: a bag as measured hinge states on its 100 Hz stamps, noise, release, rig.
- :mod:`.twin`: parameter values -> hinge-set laws; :func:`.twin.simulate_trial`, the one place
  the engine runs.
- :mod:`.fit`: the robust, bounded, multi-start weighted least squares over several trials.
- :mod:`.uncertainty`: Gauss-Newton covariance, correlation, identifiability.
- :mod:`.posterior`: optional emcee posterior and its prediction band.
- :mod:`.validation`: per-trial metrics, held-out prediction band, leave-one-out, transfer.
- :mod:`.outputs`, :mod:`.diagnostics`: the calibrated hinge-set file, JSON, tables, PNGs, Rerun.
- :mod:`.run`: :func:`.run.calibrate` (all of it) and :func:`.run.demo_twins` (for the demo).
"""
