"""Result parts, resume bookkeeping, the final table and the plots (no simulation)."""

from __future__ import annotations

import math
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from helpers.sweep_cases import same_rows
from origami_twin.sweep.design import design_runs
from origami_twin.sweep.metrics import METRICS
from origami_twin.sweep.plots import plot_sweep
from origami_twin.sweep.sensitivity import sobol_indices
from origami_twin.sweep.spec import parse_sweep
from origami_twin.sweep.store import ResultStore, ResultStoreError


def _spec(seed: int = 3):
    return parse_sweep({
        "name": "store",
        "design": {"method": "monte_carlo", "runs": 6, "seed": seed},
        "parameters": {"options.integrator": {"distribution": "choice",
                                              "values": ["rk4", "adaptive"]},
                       "lab.offload_line_length_m": {"distribution": "uniform",
                                                     "low": 1.0, "high": 2.0}},
    })


def _row(spec, run, status="ok"):
    row = {"run_id": run.run_id, "index": run.index}
    row.update({p.column: run.values[p.name] for p in spec.parameters})
    row.update({m: (run.index * 0.1 if status == "ok" else math.nan) for m in spec.metrics})
    row.update(status=status, reason="" if status == "ok" else "diverged at t = 0.1 s",
               run_wall_s=0.01)
    return row


def test_parts_resume_and_final_table(tmp_path: Path) -> None:
    spec = _spec()
    runs = design_runs(spec)
    store = ResultStore(tmp_path, spec, runs, resume=False)
    store.write([_row(spec, r) for r in runs[:2]])
    store.write([_row(spec, runs[1])])  # the same run recorded twice: kept once
    (store.parts / "part-000009-1-cut.tmp").write_bytes(b"half a parquet")  # a cut write
    with pytest.raises(ResultStoreError, match="--resume"):
        ResultStore(tmp_path, spec, runs, resume=False)
    with pytest.raises(ResultStoreError, match="design changed"):
        ResultStore(tmp_path, _spec(seed=4), design_runs(_spec(seed=4)), resume=True)
    again = ResultStore(tmp_path, spec, runs, resume=True)
    assert not list(again.parts.glob("*.tmp"))
    assert again.finished() == {runs[0].run_id, runs[1].run_id}
    again.write([_row(spec, r, "diverged" if r.index == 4 else "ok") for r in runs[2:]])
    table = again.consolidate()
    assert table.column("index").to_pylist() == list(range(6))
    assert same_rows(pq.read_table(tmp_path / "runs.parquet"), table)
    assert table.schema.field("lab.offload_line_length_m").type == "double"
    assert table.column("status").to_pylist().count("diverged") == 1
    (again.parts / "part-000099-1-bad.parquet").write_bytes(b"not parquet")
    with pytest.raises(ResultStoreError, match="delete it"):
        again.finished()


def test_plots_of_a_table(tmp_path: Path) -> None:
    spec = _spec()
    runs = design_runs(spec)
    store = ResultStore(tmp_path, spec, runs, resume=False)
    store.write([_row(spec, r, "diverged" if r.index == 2 else "ok") for r in runs])
    paths = plot_sweep(spec, store.consolidate(), tmp_path / "plots")
    names = sorted(p.name for p in paths)
    assert names == ["distributions.png", "vs_lab.offload_line_length_m.png",
                     "vs_options.integrator.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)
    assert set(spec.metrics) == set(METRICS)


def test_sobol_indices_of_a_known_function(tmp_path: Path) -> None:
    """y = a (+ nothing of b): S1 and ST of a are 1, of b 0; rows with a NaN skip the metric."""
    spec = parse_sweep({
        "name": "sobol",
        "design": {"method": "sobol", "runs": 64, "seed": 5},
        "parameters": {"lab.gravity_m_per_s2": {"distribution": "uniform", "low": 0, "high": 1},
                       "lab.offload_line_length_m": {"distribution": "uniform",
                                                     "low": 1, "high": 2}},
        "metrics": ["deployment_time_s", "overshoot_rad"],
    })
    runs = design_runs(spec)
    store = ResultStore(tmp_path, spec, runs, resume=False)
    rows = []
    for r in runs:
        row = _row(spec, r)
        row["deployment_time_s"] = r.values["lab.gravity_m_per_s2"]
        row["overshoot_rad"] = math.nan if r.index == 3 else 1.0
        rows.append(row)
    store.write(rows)
    result = sobol_indices(spec, store.consolidate())
    dep = result["deployment_time_s"]
    assert dep["S1"]["lab.gravity_m_per_s2"] == pytest.approx(1.0, abs=0.1)
    assert dep["ST"]["lab.offload_line_length_m"] == pytest.approx(0.0, abs=0.05)
    assert "1 of 256 rows" in result["overshoot_rad"]["skipped"]
    paths = plot_sweep(spec, store.consolidate(), tmp_path / "plots", result)
    assert tmp_path / "plots" / "sobol.png" in paths
