"""``origami_calibrate`` end to end on one shipped bag (one parameter, short window), and its
refusals: a parameter file with a wrong unit, a bag with no release, a horizon that is no time."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
import yaml
from origami_msgs_py.provenance import Provenance
from origami_sim.hinges.registry import load_hinge_model
from origami_twin.cli.calibrate import main

ROOT = Path(__file__).resolve().parents[1]
# Each fit is tens of short simulations: well under a minute on a quiet 2-core machine with
# today's engine, several minutes under heavy shared load; the timeout only guards a hang.
pytestmark = pytest.mark.timeout(1200)
BAG = ROOT / "bags" / "cup_down_01"


def test_cli_writes_a_loadable_hinge_set_summary_plots_and_rerun(tmp_path: Path,
                                                                 capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "fits"
    code = main([str(BAG), "--estimate", "tape_modulus_scale", "--window", "0.3", "--screen", "1",
                 "--starts", "1", "--max-nfev", "3", "--out", str(out), "-q"])
    printed = capsys.readouterr().out
    assert code == 0
    assert "tape_modulus_scale" in printed and "a-priori" in printed and "calibrated" in printed
    doc = yaml.safe_load((out / "calibrated.yaml").read_text())
    trial = doc["provenance"]["trials"][0]
    assert trial["name"] == "cup_down_01" and len(trial["sha256"]) == 64
    assert "SYNTHETIC" in doc["provenance"]["note"]
    fields = {f.name for f in dataclasses.fields(Provenance)}
    assert fields <= set(doc["provenance"]) and doc["provenance"]["data"] == "synthetic"
    assert doc["parameters"][0]["parameter"] == "tape_modulus_scale"
    assert doc["parameters"][0]["sigma"] is not None
    assert load_hinge_model(out / "calibrated.yaml").lab_loads is not None
    summary = json.loads((out / "calibration.json").read_text())
    cal, apri = summary["calibrated"][0], summary["uncalibrated"][0]
    assert fields <= set(summary["provenance"])
    assert cal["theta1_rmse_deg"] < apri["theta1_rmse_deg"]
    for name in ("fit_cup_down_01.png", "residuals.png", "correlation.png", "calibration.rrd"):
        assert (out / name).stat().st_size > 1000, name


def test_cli_refuses_a_parameter_file_with_a_wrong_unit(tmp_path: Path,
                                                        capsys: pytest.CaptureFixture) -> None:
    params = tmp_path / "params.yaml"
    params.write_text("estimate:\n  stop_stiffness: {start: 2000 N*m*s/rad}\n")
    assert main([str(BAG), "--parameters", str(params), "--out", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err
    assert "stop_stiffness" in err and "N*m*s/rad" in err and "rotational stiffness" in err
    assert not (tmp_path / "o").exists()


def test_cli_refuses_a_directory_that_is_not_a_bag(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture) -> None:
    (tmp_path / "empty").mkdir()
    assert main([str(tmp_path / "empty"), "--out", str(tmp_path / "o")]) == 1
    assert "empty" in capsys.readouterr().err


def test_cli_refuses_a_horizon_that_is_not_a_finite_time(tmp_path: Path,
                                                         capsys: pytest.CaptureFixture) -> None:
    assert main([str(BAG), "--horizons", "0.03", "nan", "--out", str(tmp_path / "o")]) == 2
    assert "--horizons must be finite times in seconds, got 0.03 nan" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
