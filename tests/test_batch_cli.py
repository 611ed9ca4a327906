"""``origami_batch``: help with units, outputs, summary, clear errors, divergence handling."""

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from origami_sim.cli.batch import build_parser, main


def test_help_states_units() -> None:
    text = build_parser().format_help()
    for unit in ("(s)", "(1/s)", "(m/s^2)", "(deg)", "(Hz)", "(m, rig: 1.83)"):
        assert unit in text


def test_batch_run_writes_csv_and_npz_and_prints_summary(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    rc = main(["--preset", "cup_down", "--duration", "0.1", "--out", str(out), "--no-progress"])
    assert rc == 0
    printed = capsys.readouterr().out
    assert "first deployment:" in printed and "closure error: max gap" in printed
    assert "note: fold_1_4/angle: requested 179.600 deg" in printed
    with (out.with_suffix(".csv")).open() as fh:
        lines = fh.readlines()
    comments = [line for line in lines if line.startswith("#")]
    assert "# provenance/source: preset cup_down\n" in comments  # the CSV says what made it
    rows = list(csv.reader(line for line in lines if not line.startswith("#")))
    header = rows[0]
    assert {
        "t_s",
        "fold_4_3/theta1_rad",
        "fold_4_3/delta3_m",
        "closure_gap_m",
        "kinetic_energy_J",
    } <= set(header)
    assert len(rows) == 1 + 11  # 0..0.1 s at 100 Hz
    data = np.load(out.with_suffix(".npz"))
    assert data["t"].shape == (11,) and data["hinge_q"].shape == (11, 4, 6)
    assert json.loads(str(data["provenance"]))["data"] == "synthetic"
    th = np.array([float(r[header.index("fold_4_3/theta1_rad")]) for r in rows[1:]])
    np.testing.assert_allclose(th, data["hinge_q"][:, 2, 0])
    assert th[-1] > th[0]  # deploying (theta1 from -179 deg towards 0)


def test_explicit_state_with_units(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(
        [
            "--state",
            "fold_4_3/theta1=-170deg",
            "--variant",
            "1dof",
            "--duration",
            "0.02",
            "--integrator",
            "adaptive",
            "--out",
            str(tmp_path / "s"),
            "--no-progress",
        ]
    )
    assert rc == 0
    data = np.load(tmp_path / "s.npz")
    assert np.degrees(data["hinge_q"][0, 2, 0]) == pytest.approx(-170.0)


def test_bad_input_is_a_clear_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["--state", "fold_9_9/angle=1"])
    assert "expected NAME=VALUE" in capsys.readouterr().err
    assert main(["--hinge-set", "no-such-set", "--out", str(tmp_path / "x"), "--no-progress"]) == 2
    assert "no-such-set" in capsys.readouterr().err


def test_divergence_names_time_and_state_and_keeps_the_samples(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Table A1 read in degrees (moments of 1e11 N·m) is refused; told to try, it diverges at once
    args = ["--preset", "idealised", "--hinge-set", "published-A1-deg", "--duration", "0.2",
            "--out", str(tmp_path / "d"), "--no-progress"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "error: hinge law published-A1-deg releases" in err and "--allow-implausible-law" in err
    assert not (tmp_path / "d.npz").exists()  # refused before anything was computed
    assert main([*args, "--allow-implausible-law"]) == 2
    err = capsys.readouterr().err
    assert "diverged at t =" in err and "fold_4_3/theta1=" in err
    data = np.load(tmp_path / "d.npz")
    assert len(data["t"]) >= 1 and np.all(np.isfinite(data["states"]))


def test_a_stiff_law_at_a_coarse_step_is_integrated_again_finer_and_says_so(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Table A1's barrier (~1e6 N·m/rad near 0.2 deg) with a 5 ms RK4 step breaks the balance
    rc = main(["--preset", "idealised", "--hinge-set", "published-A1-rad", "--step", "5e-3",
               "--duration", "1.0", "--out", str(tmp_path / "d"), "--no-progress"])
    assert rc == 0
    out = capsys.readouterr().out
    assert "work-energy balance broke" in out and "integrated again from t =" in out
    assert "deployment" in out


def test_state_values_take_units_and_stay_in_the_physical_range(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from origami_sim.cli.batch import parse_state

    assert parse_state("fold_4_3/theta1=-179deg") == pytest.approx(
        ("fold_4_3/theta1", np.radians(-179.0))
    )
    assert parse_state("fold_4_3/delta2=2mm") == pytest.approx(("fold_4_3/delta2", 0.002))
    assert parse_state("fold_2_1/angle=1.5") == pytest.approx(("fold_2_1/angle", 1.5))  # rad
    for bad, says in (
        ("fold_4_3/theta1=-179", "did you mean -179deg"),  # -179 rad: refused, not taken
        ("fold_4_3/theta1=190deg", "+-180 deg"),
        ("fold_4_3/delta2=2", "did you mean 2mm"),
        ("fold_4_3/theta1=5mm", "not an angle unit"),
    ):
        with pytest.raises(SystemExit):
            main(["--state", bad])
        err = capsys.readouterr().err.strip().splitlines()
        assert says in err[-1], err  # one line naming the state, the value and the range
