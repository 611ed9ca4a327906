"""Hinge regression tool end to end: CSV with units -> fit -> coefficient file the simulator
loads as is (same loads as the fitted function), PNG plots, and clear refusals.

Data are SYNTHETIC, generated in this file (numpy default_rng, seed 404 unless stated).
"""

from pathlib import Path

import numpy as np
import pytest
from origami_sim.cli.fit import main
from origami_sim.fitting.eq4_fit import select_terms
from origami_sim.fitting.eq5_fit import fit_eq5
from origami_sim.fitting.hinge_csv import HingeDataError, read_hinge_csv
from origami_sim.fitting.linear_fit import FitError, fit_linear
from origami_sim.fitting.pipeline import FitOptions, run_fit
from origami_sim.hinges import load_hinge_model

HEADER = "theta1 [deg],theta2 [deg],delta2 [mm],delta3 [mm],M01 [N*mm],M02 [N*mm],N03 [N],weight"


def write_synthetic_csv(path: Path, seed: int = 404, n: int = 300) -> np.ndarray:
    """SYNTHETIC hinge data in deg / mm / N·mm / N (both fold senses); returns the rows."""
    rng = np.random.default_rng(seed)
    th1 = np.concatenate([rng.uniform(1.0, 179.0, n - 60), rng.uniform(-40.0, -0.5, 60)])
    th2 = rng.uniform(-5, 5, n)
    d2 = rng.uniform(-4, 4, n)
    d3 = rng.uniform(-25, 0, n)
    m01 = np.where(th1 >= 0, -1e-2 * th1 - 1e-5 * th1**2 - 3.0 / (th1 + 1e-3),
                   -2.0 * th1 + 0.01 * th1**2) + rng.normal(0, 0.3, n)
    m02 = 0.4 * th2 + 2e-3 * th1 * th2 - 0.05 * d2 * d3 + rng.normal(0, 0.05, n)
    n03 = 0.3 * d3 + 0.01 * d3**2 + 1e-3 * th1 * d2 + rng.normal(0, 0.02, n)
    rows = np.column_stack([th1, th2, d2, d3, m01, m02, n03, np.ones(n)])
    lines = [f"# SYNTHETIC test data, tests/test_fit_tool.py seed {seed}", HEADER]
    lines += [",".join(f"{v:.17g}" for v in r) for r in rows]
    path.write_text("\n".join(lines) + "\n")
    return rows


def test_fitted_file_loads_and_gives_the_fitted_loads(tmp_path: Path) -> None:
    rows = write_synthetic_csv(tmp_path / "data.csv")
    report = run_fit(read_hinge_csv(tmp_path / "data.csv"), tmp_path / "out",
                     FitOptions(name="mine", eq5_drop=("a4",)))
    model = load_hinge_model(report.coefficient_file)
    assert "SYNTHETIC" in report.coefficient_file.read_text()  # provenance label carried over
    # hinge states from table states: deg -> rad, mm -> m, theta1 mirrored (default sign map)
    q = np.zeros((rows.shape[0], 6))
    q[:, 0] = -np.radians(rows[:, 0])
    q[:, 1] = np.radians(rows[:, 1])
    q[:, 4] = rows[:, 2] * 1e-3
    q[:, 5] = rows[:, 3] * 1e-3
    loads = np.array([model.load(qi) for qi in q])
    eq5 = report.eq5
    m01_fit = np.empty(rows.shape[0])
    m01_fit[rows[:, 0] >= 0] = eq5.equal.fitted
    m01_fit[rows[:, 0] < 0] = eq5.opposite.fitted
    # conjugate-load signs: M01 mirrored with theta1; N·mm -> N·m
    np.testing.assert_allclose(loads[:, 0], -m01_fit * 1e-3, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(loads[:, 1], report.eq4["M02"].fitted * 1e-3, rtol=1e-9,
                               atol=1e-12)
    np.testing.assert_allclose(loads[:, 5], report.eq4["N03"].fitted, rtol=1e-9, atol=1e-12)
    assert not loads[:, [2, 3, 4]].any()
    # the residuals are the synthetic noise (sd 0.02 N, 0.3 N·mm) and the plots are PNG files
    assert 0.018 < report.eq4["N03"].rmse < 0.023
    assert 0.27 < report.eq5.opposite.rmse < 0.36 and 0.27 < report.eq5.equal.rmse < 0.36
    assert len(report.plots) == 3 + 2 * 4  # fit-over-data per load; 2 residual plots per fit
    for p in report.plots:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000


def test_cli_writes_file_and_plots(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write_synthetic_csv(tmp_path / "data.csv")
    rc = main([str(tmp_path / "data.csv"), "--out", str(tmp_path / "o"), "--name", "cli",
               "--eq5-drop", "a4", "--loss", "huber", "--f-scale", "1", "--sign", "theta2=-1"])
    out = capsys.readouterr().out
    assert rc == 0 and "Eq. 5 equal" in out and "N03" in out
    model = load_hinge_model(tmp_path / "o" / "cli.yaml")
    assert model.laws[1].params()[1] == -1.0  # theta2 sign map written and read back
    assert (tmp_path / "o" / "cli_N03_normal_probability.png").exists()


def test_refuses_a_branch_without_data(tmp_path: Path) -> None:
    x = np.linspace(0.1, 3.0, 50)
    with pytest.raises(FitError, match="do not cover the opposite-sense branch"):
        fit_eq5(x, -x)
    fit = fit_eq5(x, -x**2, terms=("a2", "a3", "a5", "a6", "b1", "b2", "b3", "b4"))
    assert fit.opposite is None and fit.coefficients["c1"] == 0.0


def test_refuses_fewer_points_than_coefficients() -> None:
    with pytest.raises(FitError, match="5 points for 9 coefficients"):
        fit_eq5(np.linspace(0.1, 3, 5), np.ones(5), terms=("a2", "a3", "a4", "a5", "a6", "b1",
                                                           "b2", "b3", "b4"))


def test_refuses_a_singular_design() -> None:
    rng = np.random.default_rng(505)
    x = np.zeros((100, 6))
    x[:, 4] = rng.uniform(-1, 1, 100)
    x[:, 5] = 2.0 * x[:, 4]  # delta3 slaved to delta2: a5 and a6 are indistinguishable
    terms = select_terms(("delta2", "delta3"))
    with pytest.raises(FitError, match=r"singular design.*a5.*a6|singular design.*a6.*a5"):
        fit_linear(np.column_stack([x[:, 4], x[:, 5]]), x[:, 4], ("a5", "a6"))
    with pytest.raises(FitError, match="singular design"):
        from origami_sim.fitting.eq4_fit import fit_eq4

        fit_eq4(x, {"N03": x[:, 5]}, terms)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("theta1 [grad],M01 [N*mm]\n1,2\n", "unknown angle unit"),
        ("theta1,M01 [N*mm]\n1,2\n", "is not 'name \\[unit\\]'"),
        ("theta1 [deg],M01 [N*mm]\n1,nan\n", "non-finite value in column 'M01', row 2"),
        ("theta1 [deg],theta2 [rad],M01 [N*mm]\n1,2,3\n", "mixed angle units"),
        ("theta1 [deg],M09 [N*mm]\n1,2\n", "unknown column"),
    ],
)
def test_bad_csv_is_refused_naming_the_file(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(HingeDataError, match=message) as err:
        read_hinge_csv(path)
    assert str(path) in str(err.value)
    assert main([str(path), "--out", str(tmp_path / "o")]) == 2
