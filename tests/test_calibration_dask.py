"""The calibration's simulations through the execution layer: a fit whose screening candidates
and Jacobian columns run on a 2-worker Dask LocalCluster gives the same result as the serial fit
(the engine is deterministic, the jobs are independent and their results taken in order).

A small real case: one shipped trial, two unknowns (one shared, one per trial) over a short
window, two screened candidates, a few evaluations; and a held-out band through the same pool.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import psutil
import pytest
from origami_twin.calibration.fit import FitSettings, fit
from origami_twin.calibration.parameters import parameter_set
from origami_twin.calibration.trials import load_trial
from origami_twin.calibration.validation import predict_held_out
from origami_twin.execution import ClusterSettings, open_pool

ROOT = Path(__file__).resolve().parents[1]

pytestmark = [pytest.mark.slow, pytest.mark.timeout(1200)]  # real engine, real processes


def _is_resource_tracker(process: psutil.Process) -> bool:
    try:
        return "resource_tracker" in " ".join(process.cmdline())
    except psutil.Error:  # already gone
        return False


def test_a_two_worker_local_cluster_fit_equals_the_serial_fit() -> None:
    trial = load_trial(ROOT / "bags" / "cup_down_01")
    held = load_trial(ROOT / "bags" / "cup_down_02")
    pset = parameter_set(["tape_modulus_scale", "release_offset"])
    settings = FitSettings(window_s=0.2, screen=2, starts=1, max_nfev=3)
    serial = fit([trial], pset, settings)
    lines: list[str] = []
    with open_pool(ClusterSettings(n_workers=2, progress=False, log=lines.append)) as pool:
        parallel = fit([trial], pset, settings, map_fn=pool.map)
        band_parallel = predict_held_out(parallel, held, window_s=1.2, map_fn=pool.map)
    # The cluster's worker processes are told to exit on close; wait (bounded) until they have,
    # so the session's no-process-left check does not meet one half-way through its exit.
    psutil.wait_procs([p for p in psutil.Process().children(recursive=True)
                       if not _is_resource_tracker(p)], timeout=60)  # the tracker: stopped below
    # LocalCluster's process workers start multiprocessing's resource tracker in this process;
    # it would live until pytest exits, so stop it (private API: the stdlib has no public one).
    from multiprocessing import resource_tracker

    resource_tracker._resource_tracker._stop()
    assert any("2 workers" in line for line in lines), lines
    assert parallel.evaluations == serial.evaluations > 4  # screening + Jacobian columns ran
    np.testing.assert_array_equal(parallel.x, serial.x)
    np.testing.assert_array_equal(parallel.residuals, serial.residuals)
    np.testing.assert_array_equal(parallel.jacobian, serial.jacobian)
    assert parallel.cost == serial.cost
    band_serial = predict_held_out(serial, held, window_s=1.2)
    assert np.isfinite(band_serial.deploy_band_s).all()
    assert band_parallel.deploy_band_s == band_serial.deploy_band_s
    np.testing.assert_array_equal(band_parallel.sim.states, band_serial.sim.states)
