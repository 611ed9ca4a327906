"""The structured spatial transforms ``(E, r)`` of the ABA passes against dense 6x6 products.

The engine never forms ``Xup_i`` as a 6x6 inside its passes: motion vectors, forces,
inertias and products of transforms go through the ``(E, r)`` pair
(:mod:`origami_sim.dynamics.spatial`). Each kernel is checked against the dense
``X = [[E, 0], [-E [r×], E]]`` on random poses (compiled kernels), and the kinematics pass's
pairs against the dense ``Xup`` / ``FaX`` it also writes.
"""

import numpy as np
import pytest
from origami_sim.dynamics.closure import cut_pose_into
from origami_sim.dynamics.kinematics import kinematics_into
from origami_sim.dynamics.spatial import (
    rot_about,
    skew,
    xform_compose_into,
    xform_force_transpose_cols_into,
    xform_from_pose,
    xform_inertia_into,
    xform_motion_cols_into,
    xform_motion_into,
)
from origami_sim.dynamics.testbeds import synthetic_system
from origami_sim.dynamics.workspace import make_workspace


def _pose(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    axis = rng.normal(size=3)
    return rot_about(axis / np.linalg.norm(axis), rng.uniform(-3.0, 3.0)), rng.normal(size=3)


def _dense(E: np.ndarray, r: np.ndarray) -> np.ndarray:
    X = np.zeros((6, 6))
    X[:3, :3] = X[3:, 3:] = E
    X[3:, :3] = -E @ skew(r)
    return X


@pytest.mark.parametrize("seed", range(5))
def test_structured_transforms_equal_the_dense_products(seed: int) -> None:
    rng = np.random.default_rng(seed)
    R, p = _pose(rng)
    E, r = np.ascontiguousarray(R.T), p.copy()
    X = xform_from_pose(R, p)
    np.testing.assert_allclose(_dense(E, r), X, atol=1e-15)  # (E, r) = (R^T, p) of BX_A
    m = rng.normal(size=6)
    out = np.empty(6)
    xform_motion_into(E, r, m, out)
    np.testing.assert_allclose(out, X @ m, rtol=1e-13, atol=1e-13)
    F = rng.normal(size=(6, 6))
    cols = np.full((6, 6), np.nan)  # columns 1..4 written, the others untouched
    xform_force_transpose_cols_into(E, r, F, 1, 5, cols)
    np.testing.assert_allclose(cols[:, 1:5], X.T @ F[:, 1:5], rtol=1e-13, atol=1e-13)
    assert np.isnan(cols[:, [0, 5]]).all()
    xform_motion_cols_into(E, r, F, 0, 6, cols)
    np.testing.assert_allclose(cols, X @ F, rtol=1e-13, atol=1e-13)
    xform_motion_into(E, r, F[:, 2].copy(), out)
    assert np.array_equal(out, cols[:, 2])  # the same arithmetic, column by column
    A = rng.normal(size=(6, 6))
    inertia = A @ A.T
    res = np.empty((6, 6))
    xform_inertia_into(E, r, inertia, np.empty((6, 6)), res)
    np.testing.assert_allclose(res, X.T @ inertia @ X, rtol=1e-12, atol=1e-12)
    R2, p2 = _pose(rng)
    E12, r12 = np.empty((3, 3)), np.empty(3)
    xform_compose_into(E, r, np.ascontiguousarray(R2.T), p2, E12, r12)
    np.testing.assert_allclose(_dense(E12, r12), X @ xform_from_pose(R2, p2), atol=1e-12)


@pytest.mark.parametrize("branching", [1, 2])
def test_kinematics_pairs_match_the_dense_transforms(branching: int) -> None:
    sys_ = synthetic_system(8, branching=branching, closed=True)
    rng = np.random.default_rng(branching)
    ws = make_workspace(sys_)
    kinematics_into(sys_, ws, rng.normal(size=sys_.nv) * 0.3)
    cut_pose_into(sys_, ws)
    for i in range(sys_.n_bodies):
        np.testing.assert_allclose(_dense(ws.Xup_E[i], ws.Xup_r[i]), ws.Xup[i], atol=1e-13)
    for k in range(2):
        np.testing.assert_allclose(_dense(ws.Xcut_E[k], ws.Xcut_r[k]), ws.Xcut[k], atol=1e-13)
