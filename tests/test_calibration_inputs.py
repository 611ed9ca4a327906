"""Calibration inputs: parameter files (units), refused bags, the monotone moment law, hinge sets
carrying the other folds and the lab loads. No fit runs here."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from origami_msgs_py.bag import ContractBagWriter, read_samples
from origami_msgs_py.samples import PanelPose
from origami_sim.hinges.loader import HingeFileError, load_hinge_file
from origami_sim.hinges.monotone_moment import MonotoneMomentLaw
from origami_twin.calibration.parameters import (
    CATALOGUE,
    ParameterError,
    parameter_set,
    read_parameter_file,
)
from origami_twin.calibration.trials import TrialRefusedError, load_trial

ROOT = Path(__file__).resolve().parents[1]
BAG = ROOT / "bags" / "cup_up_01"


def test_parameter_file_units_are_converted_and_a_wrong_unit_is_refused(tmp_path: Path) -> None:
    good = tmp_path / "good.yaml"
    good.write_text(
        "estimate:\n"
        "  damping_4_3: {start: 3 N*mm*s/rad, lower: 0 N*mm*s/rad, upper: 20 N*mm*s/rad}\n"
        "  tape_modulus_scale: {start: 1.1, prior_sd: 0.1, per_trial: true}\n"
        "fixed:\n  stop_angle: 2 deg\n")
    pset = read_parameter_file(good)
    by = {p.name: p for p in pset.estimate}
    assert by["damping_4_3"].nominal == pytest.approx(3e-3)
    assert by["damping_4_3"].upper == pytest.approx(0.02)
    assert by["tape_modulus_scale"].scope == "trial"
    assert pset.fixed["stop_angle"] == pytest.approx(math.radians(2.0))
    bad = tmp_path / "bad.yaml"
    bad.write_text("estimate:\n  damping_4_3: {start: 3 N*m/rad}\n")
    with pytest.raises(ParameterError, match=r"damping_4_3.*N\*m/rad.*accepted.*N\*m\*s/rad"):
        read_parameter_file(bad)
    bare = tmp_path / "bare.yaml"
    bare.write_text("estimate:\n  stop_angle: {start: 1}\n")
    with pytest.raises(ParameterError, match=r"stop_angle.*no unit"):
        read_parameter_file(bare)
    unknown = tmp_path / "unknown.yaml"
    unknown.write_text("estimate:\n  tape_colour: {}\n")
    with pytest.raises(ParameterError, match=r"unknown parameter .tape_colour."):
        read_parameter_file(unknown)


def test_parameter_sets_refuse_inconsistent_declarations() -> None:
    with pytest.raises(ParameterError, match="do not belong"):
        parameter_set(["tape_modulus_scale"], law="monotone_spline")
    with pytest.raises(ParameterError, match="lower < upper"):
        parameter_set(["damping_4_3"], overrides={"damping_4_3": {"lower": 0.1, "upper": 0.01}})
    for p in CATALOGUE.values():  # every declaration is usable and names a convertible unit
        assert p.lower < p.upper and p.lower <= p.nominal <= p.upper, p.name
        assert p.display(p.display_scale) == pytest.approx(1.0)


def _copy_bag(src: Path, dst: Path, last_s: float) -> None:
    """The panel poses of ``src`` up to ``last_s`` after its first stamp, as a new bag."""
    samples = [(t, s) for t, _, s in read_samples(src) if isinstance(s, PanelPose)]
    first = min(s.stamp_ns for _, s in samples)
    with ContractBagWriter(dst) as writer:
        for topic, s in sorted(samples, key=lambda x: x[1].stamp_ns):
            if s.stamp_ns - first <= last_s * 1e9:
                writer.write(s, topic=topic)


def test_a_bag_with_no_release_is_refused(tmp_path: Path) -> None:
    _copy_bag(BAG, tmp_path / "clamped", 0.4)  # the clamped segment only
    with pytest.raises(TrialRefusedError, match="no clamp release"):
        load_trial(tmp_path / "clamped")


def test_a_trial_with_no_deployment_is_refused(tmp_path: Path) -> None:
    _copy_bag(BAG, tmp_path / "partial", 0.9)  # released at ~0.53 s, deploys ~0.8 s later
    with pytest.raises(TrialRefusedError, match="never deploys"):
        load_trial(tmp_path / "partial")


def test_monotone_moment_law_is_monotone_restoring_and_conservative() -> None:
    knots = np.radians([0.0, 30.0, 90.0, 180.0])
    law = MonotoneMomentLaw(knots, [0.0, 0.1, 0.12, 0.2], angle_sign=-1.0)
    x = np.radians(np.linspace(-5.0, 185.0, 400))
    # theta1 = -x: a positive M01 drives theta1 toward 0, so +M01 is the restoring magnitude.
    m = np.array([law.load([-xi, 0, 0, 0, 0, 0])[0] for xi in x])
    assert np.all(np.diff(m) >= -1e-12)  # monotone
    assert np.all(m[x > 0] > 0) and np.all(m[x < 0] < 0)  # restoring on both sides
    # Load = -dV/dq (central differences of the potential).
    h = 1e-6
    for xi in np.radians([-2.0, 10.0, 30.0, 60.0, 120.0, 179.0, 184.0]):
        q = np.array([-xi, 0, 0, 0, 0, 0])
        step = np.array([h, 0, 0, 0, 0, 0])
        dv = (law.potential(q + step) - law.potential(q - step)) / 2 / h
        assert law.load(q)[0] == pytest.approx(-dv, rel=1e-5, abs=1e-9)
    with pytest.raises(ValueError, match="non-decreasing"):
        MonotoneMomentLaw(knots, [0.0, 0.2, 0.1, 0.3])


def test_a_hinge_set_file_carries_other_folds_and_lab_loads(tmp_path: Path) -> None:
    path = tmp_path / "set.yaml"
    path.write_text(
        "laws:\n"
        "  - {law: monotone_moment, sign_map: {theta1: -1}, knots: [0 deg, 90 deg, 180 deg],"
        " moments: [0 N*m, 0.1 N*m, 0.15 N*m]}\n"
        "other_folds:\n"
        "  fold_2_1: [{law: spring_damper, damping: {theta1: 1 N*mm*s/rad}}]\n"
        "lab_loads: {gravity: 9.81 m/s^2, offload_line_length: 1.83 m}\n"
        "provenance: {note: ignored by the loader}\n")
    model = load_hinge_file(path)
    assert [type(law).__name__ for law in model.laws] == ["MonotoneMomentLaw"]
    assert model.other_folds["fold_2_1"].load([0, 0, 0, 0, 0, 0], [1, 0, 0, 0, 0, 0])[0] == \
        pytest.approx(-1e-3)
    assert model.lab_loads is not None and model.lab_loads.gravity_m_per_s2 == pytest.approx(9.81)
    assert model.lab_loads.offload_line_length_m == pytest.approx(1.83)
    path.write_text(path.read_text().replace("9.81 m/s^2", "9.81 N"))
    with pytest.raises(HingeFileError, match="acceleration unit 'N'"):
        load_hinge_file(path)
