"""Published coefficient sets evaluate to hand-computed values in the units their files declare.

The table numbers below are transcribed independently from MODEL.md (Tables A1, A2, A3) and the
expected values computed here term by term, not with the library's polynomial code.
"""

import math

import numpy as np
import pytest
from origami_sim.hinges import load_hinge_model

A1 = dict(a2=2.24e-2, a3=1.43e-2, a4=0.0, a5=-18.54, a6=-3.43,
          b1=-21.26, b2=4.08, b3=0.16, b4=-1.62e-4, c1=-3.10e-5, c2=1.02e-5)
A3 = dict(a2=194.77, a3=120.18, a4=0.0, a5=-14.78, a6=-2.66,
          b1=-23.93, b2=3.70, b3=0.15, b4=-1.50e-4, c1=-3.10e-5, c2=1.02e-5)
EPS = 0.001


def eq5_by_hand(c: dict[str, float], x: float) -> float:
    """Eq. 5 in table units, written out term by term."""
    if x < 0:
        return c["c1"] * x + c["c2"] * x**2
    return (c["a2"] * x**2 + c["a3"] * x**3 + c["a4"] * x**4 + c["a5"] * x**5 + c["a6"] * x**6
            + c["b1"] / (x + EPS) + c["b2"] / (x + EPS) ** 2 + c["b3"] / (x + EPS) ** 3
            + c["b4"] / (x + EPS) ** 4)


def hinge_state(theta1_deg: float) -> np.ndarray:
    q = np.zeros(6)
    q[0] = math.radians(theta1_deg)
    return q


CASES = [
    # (set or file, reading, coefficients, angle unit of the table, a2/a3 scale)
    ("table_a1", "rad", A1, "rad", 1.0),
    ("table_a1", "deg", A1, "deg", 1.0),
    ("table_a3", "printed-rad", A3, "rad", 1.0),
    ("table_a3", "printed-deg", A3, "deg", 1.0),
    ("table_a3", "scaled-rad", A3, "rad", 1e-4),
    ("table_a3", "scaled-deg", A3, "deg", 1e-4),
]


@pytest.mark.parametrize(("name", "reading", "coef", "unit", "scale"), CASES)
@pytest.mark.parametrize("fold_deg", [179.0, 150.0, 90.0, 30.0, 5.0, 0.5, -3.0, -40.0])
def test_eq5_sets_match_hand_computation(
    name: str, reading: str, coef: dict[str, float], unit: str, scale: float, fold_deg: float
) -> None:
    c = dict(coef, a2=coef["a2"] * scale, a3=coef["a3"] * scale)
    x = math.radians(fold_deg) if unit == "rad" else fold_deg
    expected_nmm = eq5_by_hand(c, x)
    law = load_hinge_model(name, reading).laws[0]
    assert law.table_moment(x) == pytest.approx(expected_nmm, rel=1e-12, abs=1e-300)
    # sign map theta1 = -fold; N·mm -> N·m; M01 conjugate to theta1 = -(table moment)
    m01 = load_hinge_model(name, reading).load(hinge_state(-fold_deg))
    assert m01[0] == pytest.approx(-expected_nmm * 1e-3, rel=1e-12, abs=1e-300)
    assert not m01[1:].any()


def test_published_a1_rad_magnitude_matches_model_md() -> None:
    """MODEL.md: |M| of about 8.7 N·m at 179 deg under the rad / N·mm reading."""
    m = load_hinge_model("published-A1-rad").load(hinge_state(-179.0))[0]
    assert 8.6 < m < 8.8


# Table A2 columns, in the table's own row order: a1..a6, b11 b22 b33 b44 b55 b66, b12..b56
A2_ROWS = ["a1", "a2", "a3", "a4", "a5", "a6", "b11", "b22", "b33", "b44", "b55", "b66",
           "b12", "b13", "b14", "b15", "b16", "b23", "b24", "b25", "b26", "b34", "b35", "b36",
           "b45", "b46", "b56"]
A2_N03 = [723.68e-3, 173.97, -528.02, 3.10, -164.95e-3, 333.49e-3, -599.31e-3, -1.97e-3,
          -1.07e-3, -5.80, 4.58e-3, 2.54e-3, -89.76, -248.77, 500.11e-3, -49.82e-3, 85.93e-3,
          2.34e-3, 200.22, 5.16, 7.30, -157.63, 1.35, 1.84, 80.53e-3, -219.37e-3, -1.33e-3]
A2_M02 = [105.29e-3, -318.17e-3, -18.99e-3, 22.12e-3, 7.75, -17.48, 91.77, -4.20e-6, -1.83e-6,
          -15.33e-3, 216.17e-3, 208.16e-3, -198.66e-3, 6.30e-3, 10.26e-3, -7.34, -707.44e-3,
          5.46e-6, 497.43e-3, 6.37e-3, 12.70e-3, -342.40e-3, -2.15e-3, -2.42e-3, -251.78,
          -644.11, -334.05e-3]


def eq4_by_hand(column: list[float], x: list[float]) -> float:
    c = dict(zip(A2_ROWS, column, strict=True))
    total = sum(c[f"a{i + 1}"] * x[i] for i in range(6))
    for j in range(6):
        for k in range(j, 6):
            total += c[f"b{j + 1}{k + 1}"] * x[j] * x[k]
    return total


STATES = [  # hinge states: theta (deg), delta (mm) - the paper's 4-DOF starts and a generic one
    ([-176.4, 5.4, 0.0], [0.0, -3.5, -24.6]),
    ([-179.0, 1.0, 0.0], [0.0, -3.3, -12.1]),
    ([-60.0, -2.0, 1.5], [0.7, 1.2, -5.0]),
]


@pytest.mark.parametrize("unit", ["rad", "deg"])
@pytest.mark.parametrize(("theta_deg", "delta_mm"), STATES)
def test_table_a2_matches_hand_computation(
    unit: str, theta_deg: list[float], delta_mm: list[float]
) -> None:
    q = np.array([math.radians(t) for t in theta_deg] + [d * 1e-3 for d in delta_mm])
    angles = [math.radians(t) if unit == "rad" else t for t in theta_deg]
    x = [-angles[0], angles[1], angles[2], *delta_mm]  # sign map: theta1 mirrored
    load = load_hinge_model("table_a2", unit).load(q)
    # N03 in N conjugate to delta3 (sign +1); M02 in N·mm -> N·m conjugate to theta2 (sign +1)
    assert load[5] == pytest.approx(eq4_by_hand(A2_N03, x), rel=1e-12)
    assert load[1] == pytest.approx(eq4_by_hand(A2_M02, x) * 1e-3, rel=1e-12)
    assert load[0] == 0.0


def test_published_4dof_set_sums_its_two_files() -> None:
    q = np.array([math.radians(-176.4), math.radians(5.4), 0.0, 0.0, -3.5e-3, -24.6e-3])
    total = load_hinge_model("published-A3-printed-rad").load(q)
    parts = load_hinge_model("table_a3", "printed-rad").load(q) + load_hinge_model(
        "table_a2", "rad").load(q)
    np.testing.assert_array_equal(total, parts)
    assert load_hinge_model("published-A3-printed-rad").potential(q) is None
