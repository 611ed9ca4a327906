"""Initial states: presets, the Miura closed form, and assembly onto the closure constraint.

The closed loop has one kinematic degree of freedom (for both variants: 1-DOF spherical
vertex; 4-DOF hinge with 5 independent closure rows), so a requested hinge state is made
consistent by holding fold 4-3's theta1 and solving the closure for the other joint
coordinates, starting from the Miura-motion closed form (``branch="miura"``, the default: the
flat-folded stack is a bifurcation and a solver started near it could otherwise land on the
"fold in half" branch) or from the requested values (``branch="guess"``). The result reports
what was requested, what was assembled and the notes a user must see (perturbed starts,
published values that the rigid closed loop cannot honour).
"""

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from origami_sim.dynamics.closure import closure_jacobian, closure_residual, cut_transforms
from origami_sim.dynamics.equations import project
from origami_sim.dynamics.kinematics import body_jacobians, forward_kinematics
from origami_sim.dynamics.spatial import rot_axis
from origami_sim.dynamics.system import System
from origami_sim.model.prototype import HINGE_COMPONENTS, PrototypeModel

JOINT_NAMES = {
    "fold_1_4/angle": (1, 0),
    "fold_2_1/angle": (2, 0),
    "fold_4_3/theta1": (3, 0),
    "fold_4_3/theta2": (3, 1),
    "fold_4_3/theta3": (3, 2),
    "fold_4_3/delta1": (3, 3),
    "fold_4_3/delta2": (3, 4),
    "fold_4_3/delta3": (3, 5),
}
"""Joint-coordinate name -> (body index, hinge component)."""


def miura_rho(theta1: float, alpha: float) -> float:
    """Fold 1-4 / 3-2 angle (rad) of the Miura motion: ``tan(rho/2) = cos(alpha) tan(|theta1|/2)``."""
    return 2.0 * np.arctan(np.cos(alpha) * np.tan(abs(theta1) / 2.0))


@dataclass
class InitialState:
    """An assembled initial state of one variant."""

    variant: str
    y0: np.ndarray
    """Integrator state [q, v, W] (SI, see :mod:`origami_sim.dynamics.system`)."""
    requested: dict[str, float]
    """Requested joint coordinates (rad, m) by name."""
    assembled: dict[str, float]
    """Assembled joint coordinates (rad, m) by name."""
    notes: list[str] = field(default_factory=list)


def coordinate_index(system: System, name: str) -> int:
    """Index in q (and v) of a named joint coordinate, ValueError if frozen in this variant."""
    body, comp = JOINT_NAMES[name]
    comps = list(system.dof_comp[body, : system.dof_count[body]])
    if comp not in comps:
        raise ValueError(f"{name} is frozen in this variant")
    return int(system.dof_start[body] + comps.index(comp))


def joint_names(system: System) -> list[str]:
    """Names of the joint coordinates q[6:] of a prototype system, in order."""
    out = []
    for name, (body, comp) in JOINT_NAMES.items():
        if comp in system.dof_comp[body, : system.dof_count[body]]:
            out.append((coordinate_index(system, name), name))
    return [n for _, n in sorted(out)]


def _miura_guess(model: PrototypeModel, variant: str, theta1: float) -> dict[str, float]:
    rho = miura_rho(theta1, model.alpha)
    guess = {"fold_1_4/angle": rho, "fold_2_1/angle": -theta1, "fold_4_3/theta1": theta1}
    off = model.variant(variant).a0_offset
    R = rot_axis(0, theta1)[1:, 1:]
    delta = (R - np.eye(2)) @ off  # rotation about the fold line seen from the offset A0
    guess.update({"fold_4_3/theta2": 0.0, "fold_4_3/delta2": delta[0], "fold_4_3/delta3": delta[1]})
    return guess


def assemble(
    model: PrototypeModel,
    system: System,
    variant: str,
    requested: Mapping[str, float],
    rates: Mapping[str, float] | None = None,
    branch: str = "miura",
    tol: float = 1e-14,
) -> InitialState:
    """Assemble a consistent initial state holding ``requested["fold_4_3/theta1"]``.

    Args:
        requested: joint coordinates by name (rad, m); must contain ``fold_4_3/theta1``.
        rates: optional joint rates by name (rad/s, m/s); projected onto the velocity constraint.
        branch: "miura" (start from the closed form) or "guess" (start from ``requested``).
        tol: closure residual tolerance (dimensionless rows, see :mod:`origami_sim.dynamics.closure`).
    """
    if "fold_4_3/theta1" not in requested:
        raise ValueError("an initial state needs fold_4_3/theta1 (rad)")
    unknown = set(requested) - set(JOINT_NAMES)
    if unknown:
        raise ValueError(f"unknown joint coordinates {sorted(unknown)}; known: {list(JOINT_NAMES)}")
    theta1 = float(requested["fold_4_3/theta1"])
    names = joint_names(system)
    nv = system.nv
    start = dict(requested) if branch == "guess" else _miura_guess(model, variant, theta1)
    if branch not in ("miura", "guess"):
        raise ValueError(f"branch must be 'miura' or 'guess', got {branch!r}")
    q = np.zeros(nv)
    for n in names:
        q[coordinate_index(system, n)] = float(start.get(n, requested.get(n, 0.0)))
    hold = coordinate_index(system, "fold_4_3/theta1")
    free = [i for i in range(6, nv) if i != hold]
    for _ in range(50):
        R, p, Xup, S = forward_kinematics(system, q)
        phi = closure_residual(system, R, p)
        if np.max(np.abs(phi)) <= tol:
            break
        Xa, Xb = cut_transforms(system, R, p)
        G = closure_jacobian(system, Xa, Xb, body_jacobians(system, Xup, S))[:, free]
        q[free] -= np.linalg.lstsq(G, phi, rcond=1e-12)[0]
    else:
        raise ValueError(
            f"cannot assemble the closed loop at theta1 = {np.degrees(theta1):.3f} deg"
        )
    v = np.zeros(nv)
    for n, r in (rates or {}).items():
        v[coordinate_index(system, n)] = float(r)
    y0, _ = project(system, np.concatenate([q, v, [0.0]]), tol, 5)
    assembled = {n: float(y0[coordinate_index(system, n)]) for n in names}
    notes = []
    for n, val in requested.items():
        if n in assembled and abs(assembled[n] - val) > 1e-9:
            unit, scale = ("deg", 180 / np.pi) if "delta" not in n else ("mm", 1e3)
            notes.append(
                f"{n}: requested {val * scale:.3f} {unit}, assembled {assembled[n] * scale:.3f} {unit} "
                "(the closed loop has one degree of freedom; theta1 of fold 4-3 is held)"
            )
        elif n not in assembled and abs(val) > 0:
            notes.append(f"{n}: frozen in variant {variant}, requested value ignored")
    return InitialState(variant, y0, dict(requested), assembled, notes)


def preset_request(model: PrototypeModel, name: str) -> tuple[str, dict[str, float], list[str]]:
    """``(variant, requested joint coordinates in SI, notes)`` of a preset of the model file."""
    if name not in model.presets:
        raise ValueError(
            f"{model.source}: unknown initial state {name!r}; have {list(model.presets)}"
        )
    spec = model.presets[name]
    req = {
        "fold_1_4/angle": np.radians(spec["fold_1_4_deg"]),
        "fold_2_1/angle": np.radians(spec["fold_2_1_deg"]),
    }
    for key, val in spec["fold_4_3"].items():
        comp, unit = key.rsplit("_", 1)
        if comp not in HINGE_COMPONENTS or unit not in ("deg", "mm"):
            raise ValueError(
                f"{model.source}: initial_states.{name}.fold_4_3.{key}: need <component>_deg|mm"
            )
        req[f"fold_4_3/{comp}"] = np.radians(val) if unit == "deg" else val * 1e-3
    notes = []
    pert = float(spec.get("perturbation_deg", 0.0))
    if pert:
        th = req["fold_4_3/theta1"]
        req["fold_4_3/theta1"] = th - np.sign(th) * np.radians(pert)
        notes.append(
            f"preset {name}: the exact flat-folded start is a bifurcation; theta1 perturbed by "
            f"{pert} deg towards deployed ({np.degrees(req['fold_4_3/theta1']):.2f} deg)"
        )
    return str(spec["variant"]), req, notes
