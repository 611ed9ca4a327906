"""The sweep file and its design: validation, reproducible rows, stable run ids (no simulation)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from origami_twin.cli.sweep import build_parser, examples
from origami_twin.sweep.design import design_runs, inverse_cdf, run_id
from origami_twin.sweep.spec import Parameter, SweepFileError, load_sweep, parse_sweep


def _doc(method: str = "monte_carlo", runs: int | None = 8, **params: dict) -> dict:
    design = {"method": method, "seed": 7}
    if runs is not None:
        design["runs"] = runs
    return {
        "name": "t",
        "base": {"preset": "cup_down", "options": {"duration": 0.2}},
        "design": design,
        "parameters": params or {
            "initial.fold_4_3/theta1": {"unit": "deg", "distribution": "uniform",
                                        "low": -179.0, "high": -178.0},
            "hinge.tape_spring_prototype.thickness": {"unit": "mm", "distribution": "normal",
                                                      "mean": 0.15, "std": 0.003},
        },
    }


def test_examples_parse_and_help_documents_the_file() -> None:
    names = examples()
    assert {"manufacturing_scatter", "sector_angle_design"} <= set(names)
    for path in names.values():
        spec = load_sweep(path)
        assert design_runs(spec)
    text = build_parser().format_help()
    for word in ("THE SWEEP FILE", "monte_carlo", "latin_hypercube", "hinge.<law>.<path>",
                 "initial.<joint>", "lab.gravity_m_per_s2", "deployment_time_s", "--resume",
                 "--scheduler"):
        assert word in text


def test_monte_carlo_row_depends_only_on_its_index_and_the_seed() -> None:
    small = design_runs(parse_sweep(_doc(runs=4)))
    large = design_runs(parse_sweep(_doc(runs=50)))
    assert [r.values for r in small] == [r.values for r in large[:4]]
    assert [r.run_id for r in small] == [r.run_id for r in large[:4]]
    other_seed = _doc(runs=4)
    other_seed["design"]["seed"] = 8
    assert design_runs(parse_sweep(other_seed))[0].values != small[0].values
    theta = [r.values["initial.fold_4_3/theta1"] for r in large]
    assert all(-179.0 <= v <= -178.0 for v in theta)
    thick = np.array([r.values["hinge.tape_spring_prototype.thickness"] for r in large])
    assert abs(thick.mean() - 0.15) < 4 * 0.003 / math.sqrt(50)


def test_latin_hypercube_is_stratified_and_reproducible() -> None:
    doc = _doc(method="latin_hypercube", runs=20)
    runs = design_runs(parse_sweep(doc))
    assert [r.values for r in runs] == [r.values for r in design_runs(parse_sweep(doc))]
    theta = np.array([r.values["initial.fold_4_3/theta1"] for r in runs])
    strata = np.floor((theta + 179.0) * 20).astype(int)
    assert sorted(strata) == list(range(20))  # one sample per equal-probability stratum


def test_grid_is_the_full_factorial_in_file_order() -> None:
    doc = _doc(method="grid", runs=None, **{
        "model.geometry.sector_angle_alpha_deg": {"linspace": [50, 60, 3]},
        "hinge.tape_spring_prototype.n_tapes": {"values": [1, 2]},
    })
    runs = design_runs(parse_sweep(doc))
    got = [(r.values["model.geometry.sector_angle_alpha_deg"],
            r.values["hinge.tape_spring_prototype.n_tapes"]) for r in runs]
    assert got == [(50.0, 1), (50.0, 2), (55.0, 1), (55.0, 2), (60.0, 1), (60.0, 2)]
    assert len({r.run_id for r in runs}) == 6


def test_sobol_design_has_saltelli_size() -> None:
    runs = design_runs(parse_sweep(_doc(method="sobol", runs=8)))
    assert len(runs) == 8 * (2 + 2)


def test_run_id_names_exact_values() -> None:
    assert run_id(3, {"a": 0.1}) == run_id(3, {"a": 0.1})
    assert run_id(3, {"a": 0.1}) != run_id(3, {"a": 0.1 + 1e-17 + 2e-17})
    assert run_id(3, {"a": 0.1}).startswith("r000003-")


@pytest.mark.parametrize(
    ("dist", "args", "lo", "hi"),
    [
        ("uniform", {"low": 1.0, "high": 2.0}, 1.0, 2.0),
        ("truncnormal", {"mean": 0.0, "std": 1.0, "low": -0.5, "high": 0.5}, -0.5, 0.5),
        ("triangular", {"low": 0.0, "mode": 0.2, "high": 1.0}, 0.0, 1.0),
        ("lognormal", {"median": 2.0, "sigma": 0.1}, 0.0, math.inf),
    ],
)
def test_inverse_cdf_stays_in_the_support_and_hits_the_median(dist, args, lo, hi) -> None:
    p = Parameter("options.step", None, distribution=dist, args=args)
    values = [inverse_cdf(p, u) for u in np.linspace(0.0, 0.999, 50)]
    assert all(lo <= v <= hi for v in values)
    if dist == "lognormal":
        assert inverse_cdf(p, 0.5) == pytest.approx(2.0)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: d["parameters"].update({"hinge.nope.thickness": {"unit": "mm", "distribution":
                                           "uniform", "low": 1, "high": 2}}), "<law> one of"),
        (lambda d: d["parameters"].update({"model.geometry.no_such_key": {
            "distribution": "uniform", "low": 1, "high": 2}}), "no such key"),
        (lambda d: d["parameters"]["hinge.tape_spring_prototype.thickness"].pop("unit"),
         "give its unit"),
        (lambda d: d["parameters"]["initial.fold_4_3/theta1"].update(unit="furlong"),
         "unit must be one of"),
        (lambda d: d["parameters"]["initial.fold_4_3/theta1"].update(distribution="cauchy"),
         "distribution"),
        (lambda d: d["design"].update(runs=0), "design.runs"),
        (lambda d: d["base"].update(options={"stepp": 1e-3}), "unknown SimOptions fields"),
        (lambda d: d.update(metrics=["speed"]), "metrics"),
        (lambda d: d.update(parameters={}), "nothing varies"),
        (lambda d: d["parameters"].update({"options.gravity": {"distribution": "uniform",
                                                               "low": 1, "high": 2}}), "lab.*"),
    ],
)
def test_bad_sweep_files_are_refused_with_the_key(edit, message) -> None:
    doc = _doc()
    edit(doc)
    with pytest.raises(SweepFileError, match=message):
        parse_sweep(doc, "bad.yaml")


def test_unreadable_sweep_file(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("parameters: [unclosed")
    with pytest.raises(SweepFileError, match="not valid YAML"):
        load_sweep(path)
    with pytest.raises(SweepFileError, match="cannot read"):
        load_sweep(tmp_path / "missing.yaml")


def test_fingerprint_changes_with_the_design_only() -> None:
    a = parse_sweep(_doc())
    renamed = _doc()
    renamed["name"] = "other"
    assert parse_sweep(renamed).fingerprint() == a.fingerprint()
    reseeded = _doc()
    reseeded["design"]["seed"] = 99
    assert parse_sweep(reseeded).fingerprint() != a.fingerprint()
    assert yaml.safe_dump(_doc())  # the document helper itself is plain YAML
