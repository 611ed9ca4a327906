"""The compiled hinge kernel against the Python path, and the linear spring-damper law by hand."""

import numpy as np
from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.kernel import hinge_load
from origami_sim.hinges.spring_damper import LinearSpringDamper, spring_damper_load


def test_spring_damper_by_hand_and_kernel_agree() -> None:
    k = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    c = np.full(6, 0.1)
    r = np.full(6, 0.5)
    model = HingeModel([LinearSpringDamper(k, c, r), LinearSpringDamper(np.ones(6))])
    q = np.arange(6.0) * 0.1
    qd = np.ones(6)
    expected = -k * (q - r) - c * qd - q
    expected_energy = 0.5 * np.sum(k * (q - r) ** 2) + 0.5 * np.sum(q**2)
    out = np.full(6, 99.0)  # the kernel must overwrite, not accumulate into, its output
    energy = hinge_load(*model.pack(), q, qd, out)
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-15)
    np.testing.assert_allclose(model.load(q, qd), expected, rtol=0, atol=1e-15)
    assert abs(energy - expected_energy) < 1e-15
    assert abs(model.potential(q) - expected_energy) < 1e-15
    # the interpreted maths (numba .py_func) is the same as the compiled one
    interp = np.zeros(6)
    spring_damper_load.py_func(model.laws[0].params(), q, qd, interp)
    np.testing.assert_allclose(interp, -k * (q - r) - c * qd, atol=1e-15)


def test_empty_model_is_zero_load_zero_energy() -> None:
    out = np.ones(6)
    assert hinge_load(*HingeModel().pack(), np.ones(6), np.ones(6), out) == 0.0
    assert not out.any()
