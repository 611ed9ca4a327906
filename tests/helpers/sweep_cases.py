"""Tiny sweep files for the tests, and their single-process reference rows."""

from __future__ import annotations

import struct
from pathlib import Path

import pyarrow as pa
import yaml
from origami_twin.sweep.design import design_runs
from origami_twin.sweep.runner import run_rows
from origami_twin.sweep.spec import load_sweep
from origami_twin.sweep.store import row_schema


def write_monte_carlo(folder: Path, runs: int, duration_s: float, name: str = "tiny") -> Path:
    """A small Monte Carlo of short 4-DOF deployments (initial angle and tape thickness)."""
    doc = {
        "name": name,
        "base": {"preset": "cup_down", "options": {"duration": duration_s, "integrator": "rk4",
                                                   "step": 1e-3}},
        "design": {"method": "monte_carlo", "runs": runs, "seed": 11},
        "parameters": {
            "initial.fold_4_3/theta1": {"unit": "deg", "distribution": "uniform",
                                        "low": -179.5, "high": -170.0},
            "hinge.tape_spring_prototype.thickness": {"unit": "mm", "distribution": "normal",
                                                      "mean": 0.15, "std": 0.003},
        },
    }
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def reference_rows(path: Path) -> pa.Table:
    """Every row of the sweep computed in this process, one after the other (no Dask)."""
    spec = load_sweep(path)
    runs = design_runs(spec)
    return pa.Table.from_pylist(run_rows(spec, runs), schema=row_schema(spec, runs))


def _same(x: object, y: object) -> bool:
    if isinstance(x, float) and isinstance(y, float):
        return struct.pack("<d", x) == struct.pack("<d", y)  # bit for bit, NaN included
    return x == y


def same_rows(a: pa.Table, b: pa.Table) -> bool:
    """Equal parameters, metrics, statuses and reasons, bit for bit (wall time aside)."""
    cols = [c for c in a.column_names if c != "run_wall_s"]
    if cols != [c for c in b.column_names if c != "run_wall_s"] or a.num_rows != b.num_rows:
        return False
    return all(
        all(_same(x, y) for x, y in zip(a.column(c).to_pylist(), b.column(c).to_pylist(),
                                        strict=True))
        for c in cols
    )


GATE_PRELOAD = '''\
"""Dask worker preload of the sweep tests: a sweep task waits while its first row's index is
not below the number in {gate} (the test opens the gate, so where a sweep stands never depends
on the engine's speed); a waiting task first writes waiting-<worker>-<row> beside the gate."""
import time
from pathlib import Path

import origami_twin.sweep.runner as runner
from distributed import get_worker

GATE = Path({gate!r})
# dask may import a preload twice (from its scratch copy too): wrap the original only once
ORIGINAL = getattr(runner, "ungated_run_rows", runner.run_rows)
runner.ungated_run_rows = ORIGINAL


def gated_run_rows(spec, runs):
    first = min(r.index for r in runs)
    if first >= int(GATE.read_text()):
        (GATE.parent / f"waiting-{{get_worker().name}}-{{first}}").touch()
    deadline = time.monotonic() + 600.0
    while first >= int(GATE.read_text()):
        if time.monotonic() > deadline:
            raise TimeoutError(f"the test never opened {{GATE}} to row {{first}}")
        time.sleep(0.02)
    return ORIGINAL(spec, runs)


runner.run_rows = gated_run_rows
'''


class RowGate:
    """The test's side of :data:`GATE_PRELOAD`: sweep tasks run only for the rows below a limit."""

    def __init__(self, folder: Path, limit: int) -> None:
        self.folder = folder / "gate"
        self.folder.mkdir()
        self.path = self.folder / "limit"
        self.open_to(limit)
        self.preload = self.folder / "row_gate.py"
        self.preload.write_text(GATE_PRELOAD.format(gate=str(self.path)))

    def open_to(self, limit: int) -> None:
        """Let the rows below ``limit`` run (atomic rewrite: a reader never sees it empty)."""
        tmp = self.path.with_suffix(".tmp")
        tmp.write_text(str(limit))
        tmp.replace(self.path)

    def waiting(self) -> set[str]:
        """Names of the workers that have had a task waiting at the gate."""
        return {p.name.split("-")[1] for p in self.folder.glob("waiting-*")}
