"""Hinge laws: compiled kernel = Python path = interpreted maths; potentials are consistent with
loads; the tape-spring law reproduces the theory it is built from; contact is one-sided."""

import math

import numpy as np
import pytest
from origami_sim.hinges import HingeModel, hinge_sets, load_hinge_model
from origami_sim.hinges.contact import ContactStop
from origami_sim.hinges.kernel import hinge_load
from origami_sim.hinges.primary_moment import PrimaryMomentEq5
from origami_sim.hinges.spring_damper import LinearSpringDamper
from origami_sim.hinges.tape_spring import TapeGeometry, TapeSpringLaw
from scipy.integrate import quad

RNG = np.random.default_rng(20261213)


def random_states(n: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Hinge states across folded, near-flat and opposite-sense fold angles."""
    out = []
    for _ in range(n):
        q = np.concatenate([RNG.uniform(-3.1, 0.3, 1), RNG.uniform(-0.1, 0.1, 2),
                            RNG.uniform(-0.03, 0.03, 3)])
        out.append((q, RNG.normal(size=6)))
    return out


@pytest.mark.parametrize("name", list(hinge_sets()))
def test_kernel_python_and_interpreted_paths_agree(name: str) -> None:
    model = load_hinge_model(name)
    packed = model.pack()
    for q, qd in random_states(50):
        out = np.zeros(6)
        energy = hinge_load(*packed, q, qd, out)
        py = model.load(q, qd)
        interp = np.zeros(6)
        for law in model.laws:
            type(law).evaluate.py_func(law.params(), q, qd, interp)
        np.testing.assert_allclose(out, py, rtol=1e-13, atol=1e-300)
        np.testing.assert_allclose(out, interp, rtol=1e-12, atol=1e-300)
        v = model.potential(q)
        assert (v is None and math.isnan(energy)) or energy == pytest.approx(v, rel=1e-13)


def tape() -> TapeSpringLaw:
    g = TapeGeometry()
    return TapeSpringLaw(g, peak_moment_equal=3 * g.steady_moment(True),
                         peak_moment_opposite=3 * g.steady_moment(False))


CONSERVATIVE = {
    "tape": tape,
    "eq5-a1": lambda: load_hinge_model("table_a1", "rad").laws[0],
    "spring": lambda: LinearSpringDamper([1.0, 2.0, 3.0, 4e3, 5e3, 6e3], [0.3] * 6,
                                         [0.1, -0.1, 0.0, 1e-3, 0.0, -1e-3]),
    "contact": lambda: ContactStop(component=0, stiffness=200.0, damping=1.0),
}


@pytest.mark.parametrize("law_name", list(CONSERVATIVE))
def test_potential_gradient_is_minus_the_load(law_name: str) -> None:
    law = CONSERVATIVE[law_name]()
    for q, _ in random_states(30):
        if law_name == "eq5-a1" and abs(q[0]) < 0.05:
            continue  # Eq. 5 jumps at flat (inverse terms); away from it V is smooth
        grad = np.empty(6)
        for i in range(6):
            h = 1e-6 * max(1.0, abs(q[i]))
            dq = np.zeros(6)
            dq[i] = h
            grad[i] = (law.potential(q + dq) - law.potential(q - dq)) / (2 * h)
        load = law.load(q)  # zero rates: elastic part only
        scale = np.max(np.abs(load)) + 1e-9
        np.testing.assert_allclose(-grad, load, atol=1e-6 * scale + 1e-9)


def test_eq5_potential_is_continuous_through_flat() -> None:
    law = PrimaryMomentEq5(dict(a2=1.0, a3=0.0, a4=0.0, a5=0.0, a6=0.0, b1=0.0, b2=0.0, b3=0.0,
                                b4=0.0, c1=-2.0, c2=0.5), angle_scale=1.0, moment_scale=1.0)
    for t in (1e-12, -1e-12):
        q = np.array([t, 0, 0, 0, 0, 0.0])
        assert abs(law.potential(q)) < 1e-20


def test_tape_law_follows_seffen_pellegrino_theory() -> None:
    g = TapeGeometry()
    law = tape()
    # independent figures: D, alpha, steady moments (MODEL.md: ~56 and ~105 N·mm per tape)
    d = 200e9 * 0.15e-3**3 / (12 * (1 - 0.3**2))
    alpha = 29.21 / 22.46
    m_eq, m_op = 2 * 0.7 * d * alpha, 2 * 1.3 * d * alpha
    assert 55e-3 < m_eq / 2 < 57e-3 and 104e-3 < m_op / 2 < 106e-3
    # second moment of the arc section by quadrature about its centroid
    r, t, half = 22.46e-3, 0.15e-3, alpha / 2
    yc = quad(lambda p: r * math.cos(p), -half, half)[0] / (2 * half)
    inertia = quad(lambda p: t * r * (r * math.cos(p) - yc) ** 2, -half, half)[0]
    k_theory = 2 * 200e9 * inertia / 0.150
    fold = np.linspace(-math.pi, math.pi, 20001)
    m = np.array([law.load([-x, 0, 0, 0, 0, 0])[0] for x in fold])  # theta1 = -fold
    # deploying (restoring) everywhere, steady at large folds, peaks as requested
    assert np.all(m[fold > 0] > 0) and np.all(m[fold < 0] < 0)
    assert m[-1] == pytest.approx(m_eq, rel=1e-9)
    assert -m[0] == pytest.approx(m_op, rel=1e-9)
    assert m.max() == pytest.approx(2 * 3 * g.steady_moment(True), rel=1e-4)
    assert -m.min() == pytest.approx(2 * 3 * g.steady_moment(False), rel=1e-4)
    # pre-buckling stiffness at flat, the same from both sides
    h = 1e-7  # the tanh^3 term adds M* h^2 / w^3, negligible here
    k_plus = law.load([-h, 0, 0, 0, 0, 0])[0] / h
    k_minus = -law.load([h, 0, 0, 0, 0, 0])[0] / h
    assert k_plus == pytest.approx(k_theory, rel=1e-6)
    assert k_minus == pytest.approx(k_theory, rel=1e-6)


def test_tape_width_scales_exactly_with_the_steady_moment_over_the_stiffness() -> None:
    # The branch peak depends on K, w and M* only through K w / M*, so for one peak ratio the
    # width is M* / K times one number: a finite difference of the stiffness (a calibration's
    # Jacobian column) sees the law change smoothly, with no root-finder noise in it.
    g = TapeGeometry()
    laws = [TapeSpringLaw(g, peak_moment_equal=2.5 * g.steady_moment(True),
                          peak_moment_opposite=2.5 * g.steady_moment(False),
                          linear_stiffness=k) for k in (3.0, 3.0 * (1 + 1e-5), 6.0)]
    w = np.array([law.params()[[2, 4]] for law in laws])
    np.testing.assert_allclose(w[1], w[0] / (1 + 1e-5), rtol=1e-15)
    np.testing.assert_allclose(w[2], w[0] / 2, rtol=1e-15)
    # and the peak is still the requested one
    x = np.linspace(0.0, 0.2, 20001)  # the peak is near 0.036 rad
    m = np.array([laws[2].load([-xi, 0, 0, 0, 0, 0])[0] for xi in x])
    assert m.max() == pytest.approx(2 * 2.5 * g.steady_moment(True), rel=1e-6)


@pytest.mark.parametrize("ratio", [1.001, 1.05, 1.6, 2.5, 6.0, 40.0])
def test_tape_bump_peaks_at_the_requested_ratio_by_brute_force(ratio: float) -> None:
    # The width comes from a closed-form peak condition; the law itself, sampled densely out to
    # eight widths on the equal-sense branch, must reach the requested peak, once, with no other
    # local maximum (near a ratio of 1 the peak sits far out, at 2.3 widths).
    g = TapeGeometry()
    m_star = g.steady_moment(True)
    law = TapeSpringLaw(g, peak_moment_equal=ratio * m_star,
                        peak_moment_opposite=ratio * g.steady_moment(False), n_tapes=2)
    w, m_star_all = law.params()[2:4]  # width (rad) and M* of all the tapes (N·m)
    x = np.linspace(0.0, 8.0 * w, 200001)
    m = np.array([law.load([-xi, 0, 0, 0, 0, 0])[0] for xi in x])  # as in the test above
    assert m_star_all == pytest.approx(2 * m_star)
    assert m.max() == pytest.approx(ratio * m_star_all, rel=1e-9)
    interior_maxima = (m[1:-1] > m[:-2]) & (m[1:-1] >= m[2:])
    assert int(interior_maxima.sum()) == 1


def test_contact_is_one_sided_and_never_pulls() -> None:
    stop = ContactStop(component=0, stiffness=200.0, damping=1.0)  # engaged for theta1 > 0
    model = HingeModel([stop])
    # before the stop (folded side): nothing, whatever the rate
    for theta in (-2.0, -0.1, 0.0):
        assert not model.load([theta, 0, 0, 0, 0, 0], [5.0, 0, 0, 0, 0, 0]).any()
        assert model.potential([theta, 0, 0, 0, 0, 0]) == 0.0
    # past it: a spring + damper pushing back
    assert model.load([0.01, 0, 0, 0, 0, 0])[0] == pytest.approx(-2.0)
    assert model.load([0.01, 0, 0, 0, 0, 0], [1.0, 0, 0, 0, 0, 0])[0] == pytest.approx(-3.0)
    assert model.potential([0.01, 0, 0, 0, 0, 0]) == pytest.approx(0.5 * 200 * 1e-4)
    # leaving fast: the damper would pull; the contact clamps to zero instead
    assert model.load([0.01, 0, 0, 0, 0, 0], [-10.0, 0, 0, 0, 0, 0])[0] == 0.0
    # it only ever dissipates: load · rate <= d/dt(-V) along any motion past the stop
    for q, qd in random_states(200):
        q[0] = abs(q[0]) * 0.01
        power = model.load(q, qd) @ qd
        dvdt = 200.0 * q[0] * qd[0]
        assert power + dvdt <= 1e-12


def test_spring_damper_sum_and_addition() -> None:
    a = LinearSpringDamper([1.0] * 6)
    b = LinearSpringDamper([2.0] * 6, [0.5] * 6)
    q, qd = np.full(6, 0.1), np.full(6, -1.0)
    np.testing.assert_allclose((a + b).load(q, qd), a.load(q, qd) + b.load(q, qd))
    assert (a + b).potential(q) == pytest.approx(a.potential(q) + b.potential(q))
