"""Ctrl-C while the execution layer waits for jobs: deferred, raised between Dask calls.

A KeyboardInterrupt raised at an arbitrary point inside the Dask client can leave one of its
locks held, after which the client hangs (an interrupted sweep printed nothing for 240 s in a
soak under load). The layer therefore turns SIGINT into a flag while it waits and raises the
interrupt itself; the client must still work afterwards and the previous handler be back.
The cluster is in this process (one thread worker), so the job can send the signal itself
once it runs: no timer decides when the interrupt lands.
"""

from __future__ import annotations

import os
import signal
import threading
from typing import Any

import pytest
from origami_twin.execution import ClusterSettings, DaskPool, map_jobs, open_client

GATE = threading.Event()
"""Held shut so the jobs are still running when the interrupt arrives."""
SEEN: dict[str, Any] = {}


def interrupt_then_wait(k: int) -> int:
    """Job 0 records the SIGINT handler in force and interrupts this process; all wait at GATE."""
    if k == 0:
        SEEN["handler"] = signal.getsignal(signal.SIGINT)
        os.kill(os.getpid(), signal.SIGINT)
    GATE.wait(timeout=60.0)
    return k


@pytest.fixture
def client() -> Any:
    GATE.clear()
    SEEN.clear()
    with open_client(ClusterSettings(n_workers=0, warm_engine=False, progress=False)) as c:
        yield c
    GATE.set()


@pytest.mark.parametrize("caller", ["map_jobs", "DaskPool.map"])
def test_ctrl_c_is_raised_by_the_layer_and_the_client_still_works(client: Any, caller: str) -> None:
    before = signal.getsignal(signal.SIGINT)
    with pytest.raises(KeyboardInterrupt):
        if caller == "map_jobs":
            list(map_jobs(client, interrupt_then_wait, [0, 1, 2], progress=False))
        else:
            DaskPool(client).map(interrupt_then_wait, [0, 1, 2])
    # while the layer waited, SIGINT was its flag, not Python's immediate KeyboardInterrupt
    assert SEEN["handler"] not in (signal.default_int_handler, signal.SIG_DFL, before)
    assert signal.getsignal(signal.SIGINT) is before  # and the caller's handler is back
    GATE.set()  # the cancelled jobs' thread finishes; the client answers as before
    assert client.submit(interrupt_then_wait, 1, pure=False).result(timeout=60) == 1
