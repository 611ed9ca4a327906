"""The per-run function: a diverging or impossible point is a row with its reason; metrics
agree with the run API and with the physics of the run (in this process, no Dask)."""

from __future__ import annotations

import math

import pytest
from origami_sim.simulate import SimOptions, simulate
from origami_twin.sweep.design import design_runs
from origami_twin.sweep.metrics import deployment_metrics
from origami_twin.sweep.runner import build_hinge, run_rows
from origami_twin.sweep.spec import parse_sweep

DURATION = 1.0


def _grid(**params: dict) -> list[dict]:
    spec = parse_sweep({
        "base": {"preset": "cup_down", "options": {"duration": DURATION, "integrator": "adaptive"}},
        "design": {"method": "grid"},
        "parameters": params,
    })
    return run_rows(spec, design_runs(spec))


def test_diverging_and_impossible_points_are_rows_with_reasons() -> None:
    rows = _grid(**{
        "options.energy_guard": {"values": [1e-15, 0.01]},
        "hinge.tape_spring_prototype.peak_moment_equal": {"unit": "N*mm", "values": [10.0, 168.8]},
    })
    by = {(r["options.energy_guard"], r["hinge.tape_spring_prototype.peak_moment_equal_N*mm"]): r
          for r in rows}
    diverged = by[(1e-15, 168.8)]
    assert diverged["status"] == "diverged"
    assert "work-energy balance" in diverged["reason"] and "t = " in diverged["reason"]
    assert math.isnan(diverged["deployment_time_s"])
    for guard in (1e-15, 0.01):
        invalid = by[(guard, 10.0)]  # a peak below the steady moment is no tape spring
        assert invalid["status"] == "invalid" and "peak moment" in invalid["reason"]
    ok = by[(0.01, 168.8)]
    assert ok["status"] == "ok" and ok["reason"] == ""
    assert 0.0 < ok["deployment_time_s"] < DURATION


def test_a_swept_model_is_validated_as_its_file_would_be() -> None:
    rows = _grid(**{"model.parts.panel_mass_kg.P3": {"values": [-1.0, 0.36]}})
    by = {r["model.parts.panel_mass_kg.P3"]: r for r in rows}
    assert by[-1.0]["status"] == "invalid"
    assert "prototype.yaml" in by[-1.0]["reason"] and "mass" in by[-1.0]["reason"]
    assert by[0.36]["status"] == "ok"


def test_base_point_metrics_match_the_run_api() -> None:
    (row,) = _grid(**{"initial.fold_4_3/theta1": {"unit": "deg", "values": [-179.0]}})
    traj = simulate("cup_down", options=SimOptions(duration=DURATION, integrator="adaptive"))
    expected = deployment_metrics(traj, SimOptions().deploy_threshold)
    for name, value in expected.items():
        assert row[name] == value or (math.isnan(row[name]) and math.isnan(value)), name
    assert row["deployment_time_s"] == traj.deployment_time
    # Free-floating and undamped until the stop: the strain energy the tapes release is the
    # kinetic energy the panels reach (both sampled at 100 Hz around the impact).
    assert row["energy_released_J"] == pytest.approx(row["peak_kinetic_energy_J"], rel=0.05)


def test_the_tape_count_reaches_the_law_and_more_tapes_deploy_faster() -> None:
    rows = _grid(**{"hinge.tape_spring_prototype.n_tapes": {"values": [1, 2]}})
    one, two = sorted(rows, key=lambda r: r["hinge.tape_spring_prototype.n_tapes"])
    assert one["status"] == two["status"] == "ok"
    assert 0.0 < two["deployment_time_s"] < DURATION
    assert not one["deployment_time_s"] <= two["deployment_time_s"]  # later, or not in time
    assert two["peak_rate_rad_per_s"] > one["peak_rate_rad_per_s"]
    law_1 = build_hinge("physical", (("tape_spring_prototype.n_tapes", 1),), (None,)).laws[0]
    law_2 = build_hinge("physical", (("tape_spring_prototype.n_tapes", 2),), (None,)).laws[0]
    assert law_2.stiffness == pytest.approx(2 * law_1.stiffness)


def test_rows_sharing_a_model_are_the_same_batched_or_alone() -> None:
    """A task's rows run as one ensemble where they share a model; every row is bit for bit
    the row run alone (so chunking and worker count never change a sweep's results), and a
    row the ensemble did not finish still gets the engine's reason."""
    spec = parse_sweep({
        "base": {"preset": "cup_down", "options": {"duration": 0.3, "integrator": "rk4",
                                                   "step": 1e-3}},
        "design": {"method": "grid"},
        "parameters": {
            "hinge.tape_spring_prototype.thickness": {"unit": "mm", "values": [0.14, 0.16]},
            "initial.fold_4_3/theta1": {"unit": "deg", "values": [-179.0, -175.0]},
            "options.energy_guard": {"values": [1e-15, 0.01]},
        },
    })
    runs = design_runs(spec)
    batched = run_rows(spec, runs)
    alone = [run_rows(spec, [run])[0] for run in runs]
    for a, b in zip(batched, alone, strict=True):
        a.pop("run_wall_s"), b.pop("run_wall_s")
        assert a.keys() == b.keys()
        for key, value in a.items():
            assert value == b[key] or (math.isnan(value) and math.isnan(b[key])), (a, key)
    statuses = {r["options.energy_guard"]: {x["status"] for x in batched
                                            if x["options.energy_guard"] == r["options.energy_guard"]}
                for r in batched}
    assert statuses == {1e-15: {"diverged"}, 0.01: {"ok"}}
    assert all("work-energy balance" in r["reason"] for r in batched if r["status"] == "diverged")
