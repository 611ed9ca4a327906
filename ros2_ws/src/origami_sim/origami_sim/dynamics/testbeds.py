"""Synthetic multibody systems: chains and trees of any size, with or without a closed loop.

Used by the warm-up (``python -m origami_sim.dynamics`` compiles every kernel on one of these:
the compiled code depends only on the array types of :class:`System`, never on the model),
by the benchmark's cost-versus-size figures and by the tests. Labelled synthetic: bodies
are random (seeded) rigid plates 0.1 m apart; joints alternate revolute folds and 4-DOF tape
hinges; every hinge has a linear spring-damper law; the loop (when asked) is a revolute cut
joint between body 1 and the last body, whose frames coincide at ``q = 0`` so the loop is
closed there.
"""

import numpy as np

from origami_sim.dynamics.kinematics import forward_kinematics
from origami_sim.dynamics.spatial import rot_about, spatial_inertia
from origami_sim.dynamics.system import System, pack_system
from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.spring_damper import LinearSpringDamper


def synthetic_system(
    n_bodies: int, branching: int = 1, closed: bool = True, damping: float = 0.0, seed: int = 0
) -> System:
    """A random system of ``n_bodies`` (root included; ``branching`` 1: a chain, 2: a binary tree).

    Args:
        n_bodies: bodies including the free-floating root (>= 3 when ``closed``).
        branching: children per body (parent of body i is ``(i - 1) // branching``).
        closed: add the cut joint between body 1 and body ``n_bodies - 1``.
        damping: the spring-dampers' damping (N·m·s/rad, N·s/m); 0 keeps the system conservative.
        seed: random seed of frames, inertias and spring rest states.
    """
    if n_bodies < (3 if closed else 2) or branching < 1:
        raise ValueError(f"need n_bodies >= {3 if closed else 2} and branching >= 1")
    rng = np.random.default_rng(seed)
    parent = [-1] + [(i - 1) // branching for i in range(1, n_bodies)]

    def small_rotation() -> np.ndarray:
        a = rng.normal(size=3)
        return rot_about(a / np.linalg.norm(a), rng.uniform(0.0, 0.3))

    pred = [(np.eye(3), np.zeros(3))] + [
        (small_rotation(), np.array([0.1, 0.0, 0.0]) + rng.normal(size=3) * 0.01)
        for _ in range(1, n_bodies)
    ]
    succ = [(np.eye(3), np.zeros(3))] + [
        (small_rotation(), rng.normal(size=3) * 0.01) for _ in range(1, n_bodies)
    ]
    free = [[]] + [[0] if i % 2 else [0, 1, 4, 5] for i in range(1, n_bodies)]
    inertia, mass, com = [], [], []
    for _ in range(n_bodies):
        m = rng.uniform(0.3, 0.4)
        c = rng.normal(size=3) * 0.02
        A = rng.normal(size=(3, 3))
        inertia.append(spatial_inertia(m, c, A @ A.T * 1e-4 + np.eye(3) * 2e-3))
        mass.append(m)
        com.append(c)
    n_hinges = n_bodies - 1 + closed

    def law() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        stiffness = [0.5, 2.0, 2.0, 100.0, 100.0, 100.0]
        rest = np.concatenate([rng.normal(size=3) * 0.2, rng.normal(size=3) * 1e-3])
        return HingeModel([LinearSpringDamper(stiffness, [damping] * 6, rest)]).pack()

    laws = [law() for _ in range(n_hinges)]
    tree = pack_system(parent, pred, succ, free, inertia, mass, com, laws[: n_bodies - 1])
    if not closed:
        return tree
    R, p, _, _ = forward_kinematics(tree, np.zeros(tree.nv))
    a, b = 1, n_bodies - 1
    # F_a = body a's frame; F_b = the same world frame expressed in body b (closed at q = 0)
    Rb_a = R[b].T @ R[a]
    pb_a = R[b].T @ (p[a] - p[b])
    cut = (a, b, (np.eye(3), np.zeros(3)), (Rb_a, pb_a), 0.1)
    return pack_system(parent, pred, succ, free, inertia, mass, com, laws, cut=cut)
