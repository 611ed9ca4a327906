"""The packed multibody system: a numba-friendly NamedTuple of arrays, and its builder.

Topology: body 0 is the free-floating root; body ``i > 0`` hangs from ``parent[i] < i`` through
one hinge joint (:mod:`origami_sim.dynamics.joints`). Optionally one cut joint closes a loop
between bodies ``cut_bodies = (a, b)``: a revolute about the x axis of the cut frames ``F_a``
(on a) and ``F_b`` (on b), which coincide when the loop is closed.

Coordinates (all SI):

- configuration ``q = [sigma (3, MRP of the root), r (3, root origin in world, m), joint coords]``
- velocity ``v = [omega (3, rad/s), v (3, m/s)`` root spatial velocity in root-body coordinates,
  ``joint rates]``; ``len(q) == len(v) == nv``.
- integrator state ``y = [q, v, W]``: ``W`` (J) is the work done by all hinge loads on the bodies.

Hinges are numbered ``h = i - 1`` for the tree joint of body ``i`` and ``h = nb - 1`` for the cut
joint. Hinge ``h`` owns the packed laws ``law_kinds[k0:k1]``, ``law_offsets[o0:o1]`` (relative to
its own parameter block) and ``law_params[p0:p1]`` with ``(k0, k1) = hinge_kinds[h]`` etc.
(:func:`origami_sim.hinges.kernel.hinge_load` format).
"""

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from origami_sim.dynamics.spatial import xform_to_pose


class System(NamedTuple):
    """Packed arrays of one multibody system (see module docstring for the conventions)."""

    parent: np.ndarray
    """int64[nb]: parent body index, -1 for the root."""
    pred_rot: np.ndarray
    """float64[nb, 3, 3]: predecessor joint frame (A0) axes in the parent body."""
    pred_pos: np.ndarray
    """float64[nb, 3]: predecessor joint frame origin in the parent body (m)."""
    succ_rot: np.ndarray
    """float64[nb, 3, 3]: successor joint frame (A1) axes in the child body."""
    succ_pos: np.ndarray
    """float64[nb, 3]: successor joint frame origin in the child body (m)."""
    X_succ: np.ndarray
    """float64[nb, 6, 6]: motion transform child body <- successor frame."""
    inertia: np.ndarray
    """float64[nb, 6, 6]: spatial inertia about the body origin, body coordinates."""
    mass: np.ndarray
    """float64[nb]: body mass (kg)."""
    com: np.ndarray
    """float64[nb, 3]: centre of mass in body coordinates (m)."""
    dof_start: np.ndarray
    """int64[nb]: index of the body's first joint velocity in v (root: 0)."""
    dof_count: np.ndarray
    """int64[nb]: number of free joint components (root: 6)."""
    dof_comp: np.ndarray
    """int64[nb, 6]: hinge-state component (0..5) of each free joint coordinate, -1 unused."""
    q_frozen: np.ndarray
    """float64[nb, 6]: values of the frozen hinge-state components (rad, m)."""
    law_kinds: np.ndarray
    law_offsets: np.ndarray
    law_params: np.ndarray
    hinge_kinds: np.ndarray
    """int64[nh, 2]: slice of law_kinds per hinge."""
    hinge_offsets: np.ndarray
    """int64[nh, 2]: slice of law_offsets per hinge."""
    hinge_params: np.ndarray
    """int64[nh, 2]: slice of law_params per hinge."""
    cut_bodies: np.ndarray
    """int64[2]: bodies (a, b) of the cut joint; (-1, -1) for an open tree."""
    cut_rot: np.ndarray
    """float64[2, 3, 3]: cut frame axes in body a and in body b."""
    cut_pos: np.ndarray
    """float64[2, 3]: cut frame origins in body a and in body b (m)."""
    cut_length: float
    """Length (m) of the cut fold edge: scales translational closure rows, far-end gap point."""
    gravity: np.ndarray
    """float64[3]: gravitational acceleration in world (m/s²); zeros for free-floating."""
    offload_anchor: np.ndarray
    """float64[nb, 3]: world anchor point of each body's offload line (m)."""
    offload_tension: np.ndarray
    """float64[nb]: constant line tension (N), 0 for no line; pulls the CoM towards the anchor."""

    @property
    def n_bodies(self) -> int:
        """Number of bodies."""
        return int(self.parent.shape[0])

    @property
    def nv(self) -> int:
        """Number of generalized velocities (= configuration coordinates)."""
        return int(self.dof_start[-1] + self.dof_count[-1])

    @property
    def has_cut(self) -> bool:
        """True when a cut joint closes a loop."""
        return bool(self.cut_bodies[0] >= 0)


def pack_system(
    parent: Sequence[int],
    pred: Sequence[tuple[np.ndarray, np.ndarray]],
    succ: Sequence[tuple[np.ndarray, np.ndarray]],
    free_components: Sequence[Sequence[int]],
    inertia: Sequence[np.ndarray],
    mass: Sequence[float],
    com: Sequence[np.ndarray],
    hinge_laws: Sequence[tuple[np.ndarray, np.ndarray, np.ndarray]],
    cut: tuple[int, int, tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray], float]
    | None = None,
    gravity: np.ndarray | None = None,
    offload_anchor: np.ndarray | None = None,
    offload_tension: np.ndarray | None = None,
    q_frozen: np.ndarray | None = None,
) -> System:
    """Build a :class:`System` from per-body Python data.

    Args:
        parent: parent index per body (``parent[0] == -1``, ``parent[i] < i``).
        pred: per body, pose ``(R, p)`` of the joint's A0 frame in the parent body (root: ignored).
        succ: per body, pose ``(R, p)`` of the joint's A1 frame in the body itself (root: ignored).
        free_components: per body, the free hinge-state components (root: ignored).
        inertia, mass, com: per body spatial inertia (6x6, about the body origin), kg, m.
        hinge_laws: per hinge (tree joints of bodies 1.., then the cut joint if any) the packed
            ``(kinds, offsets, params)`` of :meth:`origami_sim.hinges.base.HingeModel.pack`.
        cut: ``(a, b, pose of F_a in a, pose of F_b in b, fold length m)`` or None.
        gravity: world gravity (m/s²), default zero.
        offload_anchor, offload_tension: per body anchor (m, world) and tension (N), default none.
        q_frozen: per body the values of the frozen hinge components, default zero.
    """
    nb = len(parent)
    if parent[0] != -1 or any(not 0 <= parent[i] < i for i in range(1, nb)):
        raise ValueError(f"parent must start with -1 and list earlier bodies, got {list(parent)}")
    nh = nb - 1 + (cut is not None)
    if len(hinge_laws) != nh:
        raise ValueError(f"expected {nh} hinge law packs, got {len(hinge_laws)}")
    dof_count = np.zeros(nb, np.int64)
    dof_comp = -np.ones((nb, 6), np.int64)
    dof_count[0] = 6
    dof_comp[0] = np.arange(6)
    for i in range(1, nb):
        comps = sorted(set(int(c) for c in free_components[i]))
        if not comps or comps[0] < 0 or comps[-1] > 5:
            raise ValueError(f"body {i}: free components must be a subset of 0..5, got {comps}")
        dof_count[i] = len(comps)
        dof_comp[i, : len(comps)] = comps
    dof_start = np.concatenate([[0], np.cumsum(dof_count)[:-1]]).astype(np.int64)
    eye = (np.eye(3), np.zeros(3))
    pred_rot = np.array([np.asarray(p[0], float) if i else eye[0] for i, p in enumerate(pred)])
    pred_pos = np.array([np.asarray(p[1], float) if i else eye[1] for i, p in enumerate(pred)])
    succ_rot = np.array([np.asarray(s[0], float) if i else eye[0] for i, s in enumerate(succ)])
    succ_pos = np.array([np.asarray(s[1], float) if i else eye[1] for i, s in enumerate(succ)])
    X_succ = np.array([xform_to_pose(succ_rot[i], succ_pos[i]) for i in range(nb)])
    kinds, offsets, params = [], [], []
    hk, ho, hp = (
        np.zeros((nh, 2), np.int64),
        np.zeros((nh, 2), np.int64),
        np.zeros((nh, 2), np.int64),
    )
    nk = no = npar = 0
    for h, (k, o, p) in enumerate(hinge_laws):
        k, o, p = np.asarray(k, np.int64), np.asarray(o, np.int64), np.asarray(p, np.float64)
        if o.shape != (k.size + 1,):
            raise ValueError(f"hinge {h}: offsets must have len(kinds) + 1 entries")
        hk[h], ho[h], hp[h] = (nk, nk + k.size), (no, no + o.size), (npar, npar + p.size)
        nk, no, npar = nk + k.size, no + o.size, npar + p.size
        kinds.append(k)
        offsets.append(o)
        params.append(p)
    if cut is None:
        cut_bodies = np.array([-1, -1], np.int64)
        cut_rot, cut_pos, cut_length = np.array([np.eye(3)] * 2), np.zeros((2, 3)), 1.0
    else:
        a, b, (Ra, pa), (Rb, pb), cut_length = cut
        cut_bodies = np.array([a, b], np.int64)
        cut_rot = np.array([Ra, Rb], float)
        cut_pos = np.array([pa, pb], float)
    return System(
        parent=np.asarray(parent, np.int64),
        pred_rot=pred_rot,
        pred_pos=pred_pos,
        succ_rot=succ_rot,
        succ_pos=succ_pos,
        X_succ=X_succ,
        inertia=np.asarray(inertia, float),
        mass=np.asarray(mass, float),
        com=np.asarray(com, float),
        dof_start=dof_start,
        dof_count=dof_count,
        dof_comp=dof_comp,
        q_frozen=np.zeros((nb, 6)) if q_frozen is None else np.asarray(q_frozen, float),
        law_kinds=np.concatenate(kinds) if kinds else np.zeros(0, np.int64),
        law_offsets=np.concatenate(offsets) if offsets else np.zeros(0, np.int64),
        law_params=np.concatenate(params) if params else np.zeros(0),
        hinge_kinds=hk,
        hinge_offsets=ho,
        hinge_params=hp,
        cut_bodies=cut_bodies,
        cut_rot=cut_rot,
        cut_pos=cut_pos,
        cut_length=float(cut_length),
        gravity=np.zeros(3) if gravity is None else np.asarray(gravity, float),
        offload_anchor=np.zeros((nb, 3))
        if offload_anchor is None
        else np.asarray(offload_anchor, float),
        offload_tension=np.zeros(nb)
        if offload_tension is None
        else np.asarray(offload_tension, float),
    )


def with_fields(system: System, **changes: object) -> System:
    """A copy of ``system`` with some fields replaced (e.g. gravity or hinge laws)."""
    return system._replace(**changes)
