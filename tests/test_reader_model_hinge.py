"""Model files, hinge files and hinge CSVs refuse with a reason (issue #16 regressions).

Each fault is rebuilt from its minimal input: a non-UTF-8 byte in a hinge CSV (was a
UnicodeDecodeError traceback of ``hinge_fit``), a model file with a negative panel mass
(accepted, exit 0) or of the wrong shape (tracebacks of ``origami_batch --model``), and a
hinge file that includes itself (recursed until it crashed).
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from origami_sim.cli import batch, fit
from origami_sim.fitting.hinge_csv import HingeDataError, read_hinge_csv
from origami_sim.hinges.loader import MAX_INCLUDE_DEPTH, HingeFileError, load_hinge_file
from origami_sim.model.prototype import (
    DEFAULT_MODEL,
    ModelFileError,
    load_model,
    validate_mass_properties,
)

CSV = "theta1 [deg],M01 [N*mm]\n10,1.5\n20,2.5\n30,3.6\n"


def _one_line(text: str) -> str:
    lines = [line for line in text.splitlines() if line.strip()]
    assert len(lines) == 1, text
    assert "Traceback" not in text
    return lines[0]


def test_non_utf8_hinge_csv_is_refused(tmp_path: Path, capsys) -> None:
    path = tmp_path / "latin1.csv"
    path.write_bytes(CSV.replace("deg", "d\xe9g").encode("latin-1"))
    with pytest.raises(HingeDataError, match="not UTF-8 text"):
        read_hinge_csv(path)
    assert fit.main([str(path), "--out", str(tmp_path / "out"), "--no-plots"]) == 2
    assert "not UTF-8" in _one_line(capsys.readouterr().err)


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("theta1 [deg],M01 [N*mm]\n10,1.5\n20\n", "data row 3 has 1 values"),
        ("theta1 [deg],M01 [N*mm]\n10,1.5\x00\n", "non-numeric|NUL|not a CSV"),
        ("theta1 [deg],M01 [N*mm]\n10,1e999\n", "non-finite"),
        ("theta1 [deg],M01 [N*mm]\n10,-1e308\n",
         r"column 'M01', row 2: -1e\+308 N\*mm is beyond the plausible 1e\+06 N\*mm"),
        ("theta1 [rad],M01 [N*m]\n13,1.5\n", "13 rad is beyond the plausible 12.5664 rad"),
    ],
)
def test_malformed_hinge_csv_rows(tmp_path: Path, text: str, reason: str) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(HingeDataError, match=reason):
        read_hinge_csv(path)


def _model_doc() -> dict:
    return yaml.safe_load(DEFAULT_MODEL.read_text())


def _write_model(tmp_path: Path, document: dict) -> Path:
    path = tmp_path / "model.yaml"
    path.write_text(yaml.safe_dump(document))
    return path


@pytest.mark.parametrize(
    ("edit", "reason"),
    [
        (lambda d: d["parts"]["panel_mass_kg"].update(P2=-1e6), "P2 must be finite and > 0 kg"),
        (lambda d: d["parts"]["panel_mass_kg"].update(P1=float("nan")), "P1 must be finite"),
        (lambda d: d["parts"].update(tape_mass_kg=-0.1), "tape_mass_kg must be finite and >= 0"),
        (lambda d: d["geometry"].update(fold_edge_length_m=float("inf")), "positive finite"),
        (lambda d: d["parts"].update(panel_mass_kg=[1, 2]), "missing key|invalid model file"),
        (lambda d: d.update(folds=None), "invalid model file"),
        (lambda d: d["variants"]["4dof"].update(fold_4_3_free=["theta9"]), "invalid model file"),
        (lambda d: d["parts"].update(tape_positions_along_fold_m="x"), "invalid model file"),
    ],
    ids=["negative-mass", "nan-mass", "negative-tape", "infinite-length", "masses-list",
         "folds-null", "unknown-component", "positions-text"],
)
def test_impossible_or_malformed_models_are_refused(tmp_path: Path, edit, reason: str) -> None:
    document = _model_doc()
    edit(document)
    with pytest.raises(ModelFileError, match=reason) as caught:
        load_model(_write_model(tmp_path, document))
    assert "\n" not in str(caught.value)


def test_origami_batch_refuses_a_negative_mass_in_one_line(tmp_path: Path, capsys) -> None:
    """Was exit 0 with a panel of -1e6 kg."""
    document = _model_doc()
    document["parts"]["panel_mass_kg"]["P1"] = -1e6
    args = ["--model", str(_write_model(tmp_path, document)), "--duration", "0.01",
            "--out", str(tmp_path / "run"), "--no-progress"]
    assert batch.main(args) == 2
    assert "must be finite and > 0 kg" in _one_line(capsys.readouterr().err)
    assert not (tmp_path / "run.csv").exists()


@pytest.mark.parametrize("content", [b"\xff\xfe", b"[1, 2]", b"geometry: {", b"{}"])
def test_origami_batch_refuses_unreadable_models_in_one_line(tmp_path: Path, capsys, content) -> None:
    path = tmp_path / "model.yaml"
    path.write_bytes(content)
    args = ["--model", str(path), "--duration", "0.01", "--out", str(tmp_path / "r"), "--no-progress"]
    assert batch.main(args) == 2
    _one_line(capsys.readouterr().err)


def test_inertia_must_be_positive_definite() -> None:
    model = load_model()
    props = model.masses["P1"]
    model.masses["P1"] = dataclasses.replace(props, inertia_com=np.diag([1e-3, 1e-3, -1e-9]))
    with pytest.raises(ModelFileError, match="not positive definite"):
        validate_mass_properties(model)


def test_a_hinge_file_that_includes_itself_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "loop.yaml"
    path.write_text("name: loop\nlaws:\n  - file: loop.yaml\n")
    with pytest.raises(HingeFileError, match=r"includes itself \(loop.yaml -> loop.yaml\)"):
        load_hinge_file(path)


def test_an_include_cycle_through_two_files_is_refused(tmp_path: Path) -> None:
    (tmp_path / "sub").mkdir()
    (tmp_path / "a.yaml").write_text("laws:\n  - file: sub/../b.yaml\n")
    (tmp_path / "b.yaml").write_text("laws:\n  - file: a.yaml\n")
    with pytest.raises(HingeFileError, match=re.escape("a.yaml -> b.yaml -> a.yaml")):
        load_hinge_file(tmp_path / "a.yaml")


def test_include_depth_is_bounded(tmp_path: Path) -> None:
    for i in range(MAX_INCLUDE_DEPTH + 2):
        (tmp_path / f"f{i}.yaml").write_text(f"laws:\n  - file: f{i + 1}.yaml\n")
    with pytest.raises(HingeFileError, match=f"deeper than {MAX_INCLUDE_DEPTH}"):
        load_hinge_file(tmp_path / "f0.yaml")


@pytest.mark.parametrize(
    "text",
    ["laws:\n  - file: 3\n", "law: [1]\n", "law: spring_damper\nstiffness: 3\n",
     "law: eq5_primary_moment\nreadings: [1]\ndefault_reading: 0\n", b"\xff\xfe".decode("latin-1")],
)
def test_malformed_hinge_files_are_refused(tmp_path: Path, text: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="latin-1")
    with pytest.raises(HingeFileError) as caught:
        load_hinge_file(path)
    assert str(caught.value).strip()


@pytest.mark.parametrize(
    ("column", "reason"),
    [(0, "-1e+308 deg is beyond the plausible 720 deg"),
     (1, "-1e+308 N*mm is beyond the plausible 1e+06 N*mm")],
    ids=["theta1", "moment"],
)
def test_an_overflowing_value_is_a_one_line_error(
    tmp_path: Path, capsys, column: int, reason: str
) -> None:
    """Were a LinAlgError traceback (SVD did not converge; fuzz case 16000099 of
    ``benchmarks/fuzz.py``: one theta1 of the SYNTHETIC seed CSV replaced by -1e308 deg) and
    exit 0 with non-finite coefficients in fitted-hinge.yaml (cases 16000168/178/235: one
    moment replaced by -1e308 N*mm)."""
    from helpers.fuzz_targets import synthetic_hinge_csv

    lines = synthetic_hinge_csv(tmp_path).read_text().splitlines()
    values = lines[28].split(",")
    values[column] = "-1e308"
    lines[28] = ",".join(values)
    path = tmp_path / "overflow.csv"
    path.write_text("\n".join(lines) + "\n")
    assert fit.main([str(path), "--out", str(tmp_path / "out"), "--no-plots"]) == 2
    assert reason in _one_line(capsys.readouterr().err)
    assert not (tmp_path / "out").exists()


def test_a_fit_that_overflows_is_refused_not_written() -> None:
    """Finite data whose sums overflow give no coefficients, never NaN ones."""
    from origami_sim.fitting.linear_fit import FitError, fit_linear

    with np.errstate(all="ignore"), pytest.raises(FitError, match="the fit is not finite"):
        fit_linear(np.ones((45, 1)), np.full(45, 1.7e308), ("c0",), label="M01")


@pytest.mark.parametrize(
    ("key", "value", "reason"),
    [("radius", "0 mm", "tape radius must be a positive number"),
     ("thickness", "-0.1 mm", "tape thickness must be a positive number"),
     ("poisson_ratio", 0.7, "poisson_ratio must be in"),
     ("arc_length", "200 mm", "a full circle or more")],
)
def test_a_tape_no_one_can_make_is_refused_in_one_line(
    tmp_path: Path, capsys, key: str, value: object, reason: str
) -> None:
    """Was a ZeroDivisionError traceback from origami_batch (fuzz case 16000284 of
    ``benchmarks/fuzz.py``: the shipped tape-spring hinge file with its radius mutated to 0)."""
    from helpers.fuzz_targets import COEFFICIENTS

    document = yaml.safe_load((COEFFICIENTS / "tape_spring_prototype.yaml").read_text())
    document[key] = value
    path = tmp_path / "tape.yaml"
    path.write_text(yaml.safe_dump(document))
    code = batch.main(["--hinge-set", str(path), "--duration", "0.02", "--out",
                       str(tmp_path / "run"), "--no-progress"])
    assert code == 2
    assert reason in _one_line(capsys.readouterr().err)
