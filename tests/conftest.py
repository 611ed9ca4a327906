"""Shared fixtures: an isolated ROS graph per test, and the location of third-party test data."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from origami_twin.graph import RosGraph, claim_domain

REPO = Path(__file__).resolve().parents[1]


def external_data() -> Path:
    """``../shared/external-data`` beside the checkout, or ``$ORIGAMI_EXTERNAL_DATA``."""
    return Path(os.environ.get("ORIGAMI_EXTERNAL_DATA", REPO.parent / "shared" / "external-data"))


@pytest.fixture
def external_data_dir() -> Path:
    """The third-party data folder; skips the test with a clear message when it is absent."""
    path = external_data()
    if not path.is_dir():
        pytest.skip(f"third-party test data not found at {path} (set ORIGAMI_EXTERNAL_DATA)")
    return path


@pytest.fixture
def ros_graph(tmp_path: Path) -> Iterator[RosGraph]:
    """An isolated ROS graph for one test (see :class:`RosGraph`)."""
    with claim_domain() as domain:
        graph = RosGraph(domain, tmp_path)
        try:
            yield graph
        finally:
            graph.close()


@pytest.fixture(scope="session", autouse=True)
def no_process_left_behind() -> Iterator[None]:
    """Fail the run if any test left a child process running."""
    import psutil

    yield
    leftovers = [
        p for p in psutil.Process().children(recursive=True)
        if p.is_running() and p.status() != psutil.STATUS_ZOMBIE
    ]
    if leftovers:
        for process in leftovers:
            process.kill()
        pytest.fail(f"tests left processes behind: {[p.cmdline() for p in leftovers]}")


@pytest.fixture
def procs(tmp_path: Path) -> Iterator[Any]:
    """Real Dask processes of one test (:class:`helpers.dask_procs.DaskProcesses`), all killed
    at the end."""
    from helpers.dask_procs import DaskProcesses

    p = DaskProcesses(tmp_path)
    try:
        yield p
    finally:
        p.close()
