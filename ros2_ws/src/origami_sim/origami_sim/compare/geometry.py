"""The 3D scene's geometry from the model file: panel meshes and hinge frames.

One definition: the panel outlines and hinge-frame placements come from
:mod:`origami_sim.model` (the file the simulator and the replay's hinge-state derivation use);
this module only turns them into :class:`~origami_sim.compare.rerun_log.SceneGeometry` (Rerun)
and into triangle lists (RViz / Foxglove markers, :func:`panel_triangles`).
Outlines are convex polygons in the panel frame (m), drawn as triangle fans; the hinge frames
are drawn as axes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from origami_sim.compare.rerun_log import HingeFrame, PanelMesh, SceneGeometry
from origami_sim.model.hinge_states import FOLD_PANELS
from origami_sim.model.prototype import PrototypeModel, load_model


def fan_mesh(outline: np.ndarray) -> PanelMesh:
    """A convex outline ``(n, 3)`` (m, panel frame) as ``n - 2`` triangles sharing vertex 0."""
    outline = np.asarray(outline, dtype=np.float64)
    if outline.ndim != 2 or outline.shape[1] != 3 or len(outline) < 3:
        raise ValueError(f"a panel outline needs at least 3 vertices (n, 3), got {outline.shape}")
    n = len(outline)
    triangles = np.array([[0, k, k + 1] for k in range(1, n - 1)], dtype=np.int64)
    return PanelMesh(vertices=outline, triangles=triangles)


def panel_triangles(model: PrototypeModel) -> dict[str, np.ndarray]:
    """Each panel's outline (model file) as triangle vertices ``(k, 3, 3)`` in its frame (m):
    the fan of :func:`fan_mesh`, expanded for ``visualization_msgs`` TRIANGLE_LIST markers."""
    triangles = {}
    for panel, outline in model.outlines.items():
        mesh = fan_mesh(np.column_stack([outline, np.zeros(len(outline))]))
        triangles[panel] = mesh.vertices[mesh.triangles]
    return triangles


def geometry_from_model(model: PrototypeModel, variant: str = "4dof") -> SceneGeometry:
    """Panel meshes from ``model.outlines`` and the A0/A1 frames of every fold.

    The outlines are polygons in the pattern frame, which is each panel's body frame (the frame
    whose pose the panel topics carry), so they are drawn at z = 0 of their panel. Each fold's
    A0 sits on its inbound panel and A1 on its outbound one, at the same pattern-frame
    placement (they coincide when deployed).
    """
    meshes = {
        panel: fan_mesh(np.column_stack([outline, np.zeros(len(outline))]))
        for panel, outline in model.outlines.items()
    }
    frames: list[HingeFrame] = []
    for fold, (inbound, outbound) in FOLD_PANELS.items():
        frame = model.hinge_frame(fold, variant)
        quaternion = Rotation.from_matrix(frame.rot).as_quat()
        for name, panel in (("A0", inbound), ("A1", outbound)):
            frames.append(HingeFrame(f"{fold}/{name}", panel, frame.origin, quaternion))
    return SceneGeometry(meshes=meshes, hinge_frames=tuple(frames))


def scene_geometry(
    model_path: str | None, variant: str = "4dof", warn: Callable[[str], Any] = print
) -> SceneGeometry:
    """The scene of the model file ``model_path`` (None: the default model).

    Without a loadable model the 3D view still shows the panel frames and markers; ``warn``
    says why the meshes are missing.
    """
    try:
        model = load_model(model_path) if model_path else load_model()
        return geometry_from_model(model, variant)
    except (OSError, ValueError, KeyError) as exc:
        warn(f"3D view without panel meshes: model {model_path or '(default)'} unusable ({exc})")
        return SceneGeometry()
