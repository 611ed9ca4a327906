"""The comparator's numpy quaternion helpers agree with scipy's Rotation (an independent
implementation) on random rotations, including both signs and tiny angles."""

from __future__ import annotations

import numpy as np
import pytest
from origami_sim.compare import quaternion as qt
from scipy.spatial.transform import Rotation

RNG = np.random.default_rng(11)
ROTATIONS = Rotation.random(50, random_state=12)


@pytest.mark.parametrize("k", range(0, 50, 7))
def test_products_angles_mrp_and_rotvec_match_scipy(k: int) -> None:
    a, b = ROTATIONS[k], ROTATIONS[(k + 1) % 50]
    qa, qb = a.as_quat(), -b.as_quat()  # the other sign of b on purpose
    np.testing.assert_allclose(
        Rotation.from_quat(qt.multiply(qa, qb)).as_matrix(), (a * b).as_matrix(), atol=1e-12
    )
    assert qt.angle_between(qa, qb) == pytest.approx((a.inv() * b).magnitude(), abs=1e-12)
    np.testing.assert_allclose(
        qt.rotvec(qt.relative(qa, qb)), (a.inv() * b).as_rotvec(), atol=1e-12
    )
    mrp = a.as_mrp()
    np.testing.assert_allclose(qt.to_mrp(qa), mrp, atol=1e-12)
    np.testing.assert_allclose(qt.to_mrp(-qa), mrp, atol=1e-12)
    assert np.linalg.norm(qt.to_mrp(qa)) <= 1.0 + 1e-12


def test_slerp_walks_the_geodesic() -> None:
    a, b = ROTATIONS[3], ROTATIONS[4]
    total = (a.inv() * b).magnitude()
    for w in (0.0, 0.3, 1.0):
        q = qt.slerp(a.as_quat(), b.as_quat(), w)
        assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-12)
        assert qt.angle_between(a.as_quat(), q) == pytest.approx(w * total, abs=1e-12)


def test_tiny_rotations_keep_their_angle() -> None:
    small = Rotation.from_rotvec([1e-9, -2e-9, 0.5e-9])
    q = small.as_quat()
    assert qt.angle_between(np.array([0.0, 0, 0, 1]), q) == pytest.approx(
        small.magnitude(), rel=1e-9
    )
    np.testing.assert_allclose(qt.rotvec(q), small.as_rotvec(), rtol=1e-9)
