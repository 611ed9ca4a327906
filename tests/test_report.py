"""``origami_report`` on a subset and short horizons: rows, verdicts, deployment event, JSON."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from origami_sim.cli import report
from origami_sim.simulate import SimOptions, simulate


def test_plan_covers_every_published_reading_and_the_physical_law() -> None:
    runs = report.plan(report.selected_sets(None), None)
    sets = {name for name, _, _ in runs}
    published = {n for n, info in report.hinge_sets().items() if info.published}
    assert published <= sets and report.default_hinge_set() in sets
    # each set on the variants it is meant for, from the published starts of that variant
    for name, variant, state in runs:
        meant = report.hinge_sets()[name].variant
        assert meant in ("any", variant)
        assert state in report.RUNS[variant]
    assert ("published-A1-rad", "1dof", "idealised") in runs
    assert ("published-A3-printed-rad", "4dof", "cup_up") in runs


def test_deployment_time_is_the_threshold_crossing_of_the_trajectory(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "report.json"
    code = report.main(["--sets", "published-A1-rad", "published-A3-printed-rad",
                        "--initial", "idealised", "cup-down", "--duration", "0.3",
                        "--json", str(out)])
    assert code == 0
    text = capsys.readouterr().out
    rows = json.loads(out.read_text())["rows"]
    assert [(r["hinge_set"], r["initial_state"]) for r in rows] == [
        ("published-A1-rad", "idealised"), ("published-A3-printed-rad", "cup-down")]
    a1, a3 = rows
    # Table A1 read in rad drives the fold flat fast, but releases ~7 x what two tapes store.
    assert a1["outcome"] == "deployed"
    assert a1["energy_verdict"].startswith("IMPLAUSIBLE")
    assert a1["energy_released_j"] > 3 * a1["energy_capacity_j"][1]
    traj = simulate("idealised", "published-A1-rad",
                    options=SimOptions(duration=0.3, integrator="adaptive"))
    theta = np.abs(traj.hinge_states()["fold_4_3/theta1"])
    t_dep = a1["deployment_time_s"]
    # first crossing: every earlier sample is still folded (the A1 barrier near 0.2 deg makes
    # the fold rebound within one 10 ms output interval, so later samples may be open again)
    assert np.all(theta[: int(np.floor(t_dep * 100)) + 1] > np.radians(1.0))
    assert t_dep == pytest.approx(traj.deployment_time, abs=1e-9)
    # Table A3 as printed rests near 165 deg: it never deploys.
    assert a3["outcome"] == "not deployed" and a3["deployment_time_s"] is None
    assert "rests at 165 deg" in a3["energy_verdict"]
    assert "did not deploy within 0.3 s" in text and "IMPLAUSIBLE" in text
    assert a3["max_closure_gap_m"] < 1e-9  # drift-free closure


def test_physical_law_is_plausible_and_json_to_stdout(capsys: pytest.CaptureFixture[str]) -> None:
    code = report.main(["--sets", "physical", "--initial", "cup-up", "--duration", "0.05",
                        "--json", "-"])
    assert code == 0
    (row,) = json.loads(capsys.readouterr().out)["rows"]
    assert row["energy_verdict"] == "plausible"
    assert row["outcome"] == "not deployed" and row["simulated_s"] == pytest.approx(0.05)
    # the tape law releases about its theoretical capacity, within the budget
    assert row["energy_capacity_j"][0] * 0.9 < row["energy_released_j"] < row["energy_capacity_j"][1]


def test_unknown_set_is_refused() -> None:
    with pytest.raises(SystemExit, match="no-such-set"):
        report.main(["--sets", "no-such-set"])
