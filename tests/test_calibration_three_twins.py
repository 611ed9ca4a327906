"""The demo's calibrated twins (``fits/demo/cup_down_01``): shipped with provenance of the shipped
bags, loadable as hinge sets, refused when stale, shown as a table and a Rerun recording in which
the self-fit twin tracks the trial better than the leave-one-out one, and that better than the
a-priori one; and the shipped files are what their documented command makes now (slow)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from origami_sim.hinges.registry import load_hinge_model
from origami_twin.calibration import three_twins
from origami_twin.calibration.parameters import CATALOGUE
from origami_twin.calibration.trials import load_trial

ROOT = Path(__file__).resolve().parents[1]
BAGS = ROOT / "bags"
TRIAL = BAGS / "cup_down_01"
SHIPPED = ROOT / "fits" / "demo" / "cup_down_01"

pytestmark = pytest.mark.timeout(900)


def _doc(key: str, folder: Path = SHIPPED) -> dict:
    return yaml.safe_load((folder / key / three_twins.FILE).read_text())


def _quantity(value: object) -> tuple[float, str] | None:
    """``"3810.02 N*m/rad"`` -> ``(3810.02, "N*m/rad")``; None for anything else."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        return None
    number, _, unit = str(value).partition(" ")
    try:
        return float(number), unit
    except ValueError:
        return None


def _assert_same_document(made: object, shipped: object, where: str) -> None:
    """Equal structure, keys, units and strings; numbers equal to a relative 1 %."""
    if isinstance(shipped, dict):
        assert isinstance(made, dict) and made.keys() == shipped.keys(), where
        for key in shipped:
            _assert_same_document(made[key], shipped[key], f"{where}.{key}")
    elif isinstance(shipped, list):
        assert isinstance(made, list) and len(made) == len(shipped), where
        for index, (a, b) in enumerate(zip(made, shipped, strict=True)):
            _assert_same_document(a, b, f"{where}[{index}]")
    elif (b := _quantity(shipped)) is not None and (a := _quantity(made)) is not None:
        assert a[1] == b[1], (where, made, shipped)
        assert a[0] == pytest.approx(b[0], rel=1e-2, abs=1e-12), (where, made, shipped)
    else:
        assert made == shipped, (where, made, shipped)


def test_the_shipped_twins_carry_the_provenance_of_the_shipped_bags() -> None:
    for key in ("leave_one_out", "self_fit"):
        path = SHIPPED / key / three_twins.FILE
        doc = _doc(key)
        three_twins.check_provenance(path, doc, BAGS)  # every trial present, same sha256
        assert "SYNTHETIC" in doc["provenance"]["note"]
        assert doc["provenance"]["software_version"] and doc["provenance"]["created_utc"]
        assert load_hinge_model(path).lab_loads is not None  # a hinge set every tool loads
    names = [t["name"] for t in _doc("leave_one_out")["provenance"]["trials"]]
    assert sorted(names) == sorted(p.name for p in three_twins.other_trials(TRIAL, BAGS))
    assert "cup_down_01" not in names
    assert [t["name"] for t in _doc("self_fit")["provenance"]["trials"]] == ["cup_down_01"]
    assert "python -m origami_twin.calibration.three_twins" in (
        three_twins.__doc__ or "")  # the documented command that makes them


def test_a_stale_or_dishonest_twin_file_is_refused(tmp_path: Path) -> None:
    trial = load_trial(TRIAL)
    folder = tmp_path / "twins"
    shutil.copytree(SHIPPED, folder)
    path = folder / "leave_one_out" / three_twins.FILE
    doc = _doc("leave_one_out", folder)
    doc["provenance"]["trials"][0]["sha256"] = "0" * 64
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(three_twins.TwinFilesError, match="sha256 differs"):
        three_twins.load_twins(trial, folder, BAGS)
    shutil.copy(SHIPPED / "self_fit" / three_twins.FILE, path)  # a "held-out" twin fitted to it
    with pytest.raises(three_twins.TwinFilesError, match="cannot be fitted to"):
        three_twins.load_twins(trial, folder, BAGS)
    shutil.copy(SHIPPED / "leave_one_out" / three_twins.FILE, path)
    shutil.rmtree(folder / "self_fit")
    with pytest.raises(three_twins.TwinFilesError, match="make it with"):
        three_twins.load_twins(trial, folder, BAGS)


def test_the_three_twins_table_and_recording(tmp_path: Path) -> None:
    from rerun.chunk import RrdReader

    table = three_twins.show(TRIAL, SHIPPED, BAGS, tmp_path)
    lines = table.splitlines()
    assert "a-priori" in lines[1] and "leave-one-out" in lines[1] and "self-fit" in lines[1]
    assert [line.split("  ")[0] for line in lines[2:]] == [
        "deployment time (s)", "theta1 RMSE (deg)", "position RMSE (mm)"]
    summary = json.loads((tmp_path / "twins.json").read_text())
    m = {k: v["metrics"] for k, v in summary["twins"].items()}
    assert list(m) == ["a_priori", "leave_one_out", "self_fit"]
    for metric in ("theta1_rmse_deg", "position_rmse_mm"):
        assert m["self_fit"][metric] < m["leave_one_out"][metric] < m["a_priori"][metric], metric
    measured = m["self_fit"]["deploy_measured_s"]
    errors = [abs(m[k]["deploy_predicted_s"] - measured) for k in ("self_fit", "leave_one_out")]
    assert max(errors) < 0.05  # both calibrated twins deploy within 50 ms of the measurement
    late = m["a_priori"]["deploy_predicted_s"]  # 0.3 s late: null when outside the window
    assert late is None or abs(late - measured) > max(errors)
    # The self-fit reproduces the theta1 RMSE its file records (the same simulation).
    recorded = _doc("self_fit")["fit"]["trials"][0]["theta1_rmse_deg"]
    assert m["self_fit"]["theta1_rmse_deg"] == pytest.approx(recorded, rel=1e-6)
    rows: dict[str, int] = {}
    for chunk in RrdReader(tmp_path / "twins.rrd").stream():
        batch = chunk.to_record_batch()
        if not chunk.is_static and "time_since_release" in batch.schema.names:
            rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + batch.num_rows
    for twin in ("measured", "a_priori", "leave_one_out", "self_fit"):
        assert rows.get(f"/twins/fold_4_3/theta1/{twin}", 0) > 50, rows
    assert {f"/twins/position_error/{k}" for k in m} <= set(rows)


@pytest.mark.slow
@pytest.mark.timeout(900)  # about 2 min on two Dask workers (a joint fit of five trials)
def test_the_shipped_twins_are_what_the_documented_command_makes_now(tmp_path: Path) -> None:
    out = tmp_path / "cup_down_01"
    # The documented command in its own process (its Dask cluster's processes end with it).
    done = subprocess.run([sys.executable, "-m", "origami_twin.calibration.three_twins",
                           "--trial", str(TRIAL), "--bags", str(BAGS), "--out", str(out),
                           "--workers", "2"], capture_output=True, text=True, timeout=850,
                          check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    # The same fit, not the same last digits: numba compiles for the host CPU, whose vector width
    # changes the rounding, and the fit stops where a step lowers the cost by less than 1e-5 of
    # it, so a path that differs in the last digits stops at another point of the valley floor.
    # Measured on one machine: two runs of the command 0.24 sigma apart along the stop's
    # stiffness-damping valley (correlation 0.98), costs 1072.049 and 1072.053 (both to xtol;
    # the ftol stop of 1e-5 moved the shipped file by at most 0.17 sigma, cost 1072.043). So each
    # parameter agrees to half its own sigma (the file the previous fit settings made, a
    # forward-difference step of 1e-3 at rtol 1e-8, is up to 7.9 sigma off), every number the
    # laws derive from them to a relative 1 %, and keys, units and strings exactly.
    for key in ("leave_one_out", "self_fit"):
        made, shipped = _doc(key, out), _doc(key)
        for part in ("laws", "other_folds", "lab_loads"):
            _assert_same_document(made[part], shipped[part], f"{key}.{part}")
        for a, b in zip(made["parameters"], shipped["parameters"], strict=True):
            assert a["parameter"] == b["parameter"]
            assert abs(a["value"] - b["value"]) <= 0.5 * b["sigma"], (key, a, b)
        # The trial's start is its estimated initial fold and release offset: compared as the
        # parameters are (a relative 1 % of the offset, -0.77 ms, is a tenth of its sigma); the
        # leave-one-out twin's held-out trial has no estimate of its own: a fitted trial's sigma.
        sigmas = {}  # SI, by parameter name
        for b in shipped["parameters"]:
            name = b["parameter"].split("[")[0]
            if b["sigma"] is not None:
                sigmas[name] = b["sigma"] * CATALOGUE[name].display_scale
        assert made["trial_start"].keys() == shipped["trial_start"].keys()
        for name, value in shipped["trial_start"].items():
            if _quantity(value) is None:  # a word ("measured"): the same word
                assert made["trial_start"][name] == value, (key, name)
                continue
            v_made, u_made = _quantity(made["trial_start"][name])
            v_shipped, u_shipped = _quantity(value)
            assert u_made == u_shipped, (key, name)
            bound = 0.5 * sigmas[name] if name in sigmas else 1e-2 * abs(v_shipped)
            assert abs(v_made - v_shipped) <= bound, (key, name, v_made, v_shipped, bound)
        assert [(t["name"], t["sha256"]) for t in made["provenance"]["trials"]] == [
            (t["name"], t["sha256"]) for t in shipped["provenance"]["trials"]]
