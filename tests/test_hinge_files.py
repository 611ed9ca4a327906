"""Coefficient files and the hinge-set registry: units declared and converted, clear errors,
and the energy-budget check (flags the published Table A1, passes the physics-based law)."""

import math
from pathlib import Path

import numpy as np
import pytest
from origami_sim.hinges import HingeFileError, default_hinge_set, hinge_sets, load_hinge_model
from origami_sim.hinges.energy_budget import energy_budget
from origami_sim.hinges.loader import COEFFICIENT_DIR


def test_registry_lists_the_physical_default_and_every_published_reading() -> None:
    sets = hinge_sets()
    assert default_hinge_set() == "physical"
    assert load_hinge_model("physical-conservative").conservative
    assert load_hinge_model("physical-conservative").laws[1].params()[4] == 0.0  # elastic stop
    assert load_hinge_model("physical").laws[1].params()[4] > 0.0  # damped stop
    assert not sets["physical"].published
    published = {n for n, s in sets.items() if s.published}
    assert published == {"published-A1-rad", "published-A1-deg", "published-A3-printed-rad",
                         "published-A3-printed-deg", "published-A3-scaled-rad",
                         "published-A3-scaled-deg"}
    for name in sets:
        assert load_hinge_model(name).laws


def test_every_packaged_table_declares_its_units_and_sign_map() -> None:
    import yaml

    for path in COEFFICIENT_DIR.glob("table_*.yaml"):
        spec = yaml.safe_load(path.read_text())
        assert {"moment", "angle"} <= set(spec["units"]), path
        assert "theta1" in spec["sign_map"], path
        assert all("note" in r for r in spec["readings"].values()), path


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "law.yaml"
    path.write_text(text)
    return path


SPRING = """law: spring_damper
stiffness: {theta1: 2 N*mm/rad, delta3: 3 N/mm}
damping: {theta1: 0.5 N*m*s/rad}
rest: {theta1: 10 deg, delta3: 2 mm}
"""


def test_units_are_converted_to_si_at_the_file_edge(tmp_path: Path) -> None:
    model = load_hinge_model(write(tmp_path, SPRING))
    q = np.zeros(6)
    q[0], q[5] = math.radians(11.0), 3e-3
    qd = np.zeros(6)
    qd[0] = 2.0
    load = model.load(q, qd)
    assert load[0] == pytest.approx(-2e-3 * math.radians(1.0) - 0.5 * 2.0)
    assert load[5] == pytest.approx(-3e3 * 1e-3)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (SPRING.replace("N*mm/rad", "lbf*in/rad"), "unknown rotational_stiffness unit"),
        (SPRING.replace("2 N*mm/rad", "2"), "has no unit"),
        ("law: eq5_primary_moment\nunits: {moment: N*mm, angle: grad}\nsign_map: {theta1: -1}\n"
         "load_sign: 1\neps: 0.001\ncoefficients: {a2: 1}\n", "coefficients missing"),
        ("law: eq5_primary_moment\nunits: {moment: kN*mm, angle: rad}\nsign_map: {theta1: -1}\n"
         "load_sign: 1\neps: 0.001\ncoefficients: {a2: 1, a3: 0, a4: 0, a5: 0, a6: 0, b1: 0,"
         " b2: 0, b3: 0, b4: 0, c1: 0, c2: 0}\n", "unknown moment unit"),
        ("law: eq4_secondary_loads\nunits: {angle: rad, length: mm, moment: N*mm, force: N}\n"
         "load_sign: 1\nloads: {N03: {a1: 1}}\n", "missing key 'sign_map'"),
        ("law: warp_drive\n", "unknown law"),
        ("just text", "expected a mapping"),
    ],
)
def test_bad_files_get_errors_naming_file_and_reason(
    tmp_path: Path, text: str, message: str
) -> None:
    path = write(tmp_path, text)
    with pytest.raises(HingeFileError, match=message) as err:
        load_hinge_model(path)
    assert str(path) in str(err.value)


def test_unknown_name_and_reading_are_refused() -> None:
    with pytest.raises(HingeFileError, match="neither a hinge set"):
        load_hinge_model("published-A9")
    with pytest.raises(HingeFileError, match="unknown reading"):
        load_hinge_model("table_a1", "furlongs")


def test_energy_budget_flags_published_a1_and_passes_the_physical_law() -> None:
    a1 = energy_budget(load_hinge_model("published-A1-rad"))
    phys = energy_budget(load_hinge_model("physical"))
    # capacity of two tapes over 179 deg from the geometry (MODEL.md: about 0.35-0.66 J)
    d = 200e9 * 0.15e-3**3 / (12 * (1 - 0.09))
    m_star = d * 29.21 / 22.46
    fold = math.radians(179.0)
    assert a1.capacity_equal_j == pytest.approx(2 * 0.7 * m_star * fold)
    assert a1.capacity_opposite_j == pytest.approx(2 * 1.3 * m_star * fold)
    # MODEL.md's independent check: Table A1 (rad, N·m) releases about 4.3 J, rests near 13 deg
    assert a1.released_j == pytest.approx(4.3, abs=0.1)
    assert 11.0 < a1.rest_deg < 15.0
    assert not a1.plausible and "capacity" in a1.verdict
    # the numerical work integral agrees with the law's closed-form potential
    model = load_hinge_model("published-A1-rad")
    q_start, q_rest = np.zeros(6), np.zeros(6)
    q_start[0], q_rest[0] = -math.radians(179.0), -math.radians(a1.rest_deg)
    assert a1.released_j == pytest.approx(model.potential(q_start) - model.potential(q_rest),
                                          rel=1e-5)
    # the physical law releases its steady moment times the fold plus a small snap-through bump
    assert phys.plausible and 0.9 < phys.rest_deg < 1.0  # on the deployed stop (1 deg)
    assert a1.capacity_equal_j < phys.released_j < 1.1 * a1.capacity_equal_j
    # an independent route for the conservative law: its potential at the start
    q, q_rest = np.zeros(6), np.zeros(6)
    q[0], q_rest[0] = -fold, -math.radians(phys.rest_deg)
    physical = load_hinge_model("physical")
    assert phys.released_j == pytest.approx(physical.potential(q) - physical.potential(q_rest),
                                            rel=1e-4)


def test_energy_budget_flags_table_a3_as_printed_for_not_deploying() -> None:
    a3 = energy_budget(load_hinge_model("published-A3-printed-rad"))
    assert not a3.plausible and a3.rest_deg > 100.0


def test_listing_prints_every_set_with_its_verdict(capsys: pytest.CaptureFixture[str]) -> None:
    from origami_sim.hinges.__main__ import main

    assert main([]) == 0
    out = capsys.readouterr().out
    for name in hinge_sets():
        assert name in out
    assert out.count("IMPLAUSIBLE") == 6 and "physical (default)" in out
