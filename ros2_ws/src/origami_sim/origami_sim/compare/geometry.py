"""The 3D scene's geometry from the model file: panel meshes and hinge frames.

One definition: the panel outlines and hinge-frame placements come from
:mod:`origami_sim.model` (the file the simulator and the replay's hinge-state derivation use);
this module only turns them into :class:`~origami_sim.compare.rerun_log.SceneGeometry`.
Outlines are convex polygons in the panel frame (m), drawn as triangle fans.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from origami_sim.compare.rerun_log import HingeFrame, PanelMesh, SceneGeometry


def fan_mesh(outline: np.ndarray) -> PanelMesh:
    """A convex outline ``(n, 3)`` (m, panel frame) as ``n - 2`` triangles sharing vertex 0."""
    outline = np.asarray(outline, dtype=np.float64)
    if outline.ndim != 2 or outline.shape[1] != 3 or len(outline) < 3:
        raise ValueError(f"a panel outline needs at least 3 vertices (n, 3), got {outline.shape}")
    n = len(outline)
    triangles = np.array([[0, k, k + 1] for k in range(1, n - 1)], dtype=np.int64)
    return PanelMesh(vertices=outline, triangles=triangles)


def geometry_from_model(model: Any) -> SceneGeometry:
    """Meshes from ``model.panel_outlines()`` and frames from ``model.hinge_frames()``.

    ``panel_outlines()`` maps a panel name to its outline vertices (m, panel frame);
    ``hinge_frames()`` maps a frame name (e.g. ``fold_4_3/A0``) to ``(panel, translation (m),
    quaternion (x, y, z, w))`` in that panel's frame.
    """
    outlines: Mapping[str, np.ndarray] = model.panel_outlines()
    frames: Mapping[str, tuple[str, Any, Any]] = model.hinge_frames()
    return SceneGeometry(
        meshes={panel: fan_mesh(outline) for panel, outline in outlines.items()},
        hinge_frames=tuple(
            HingeFrame(
                name, panel, np.asarray(t, dtype=np.float64), np.asarray(q, dtype=np.float64)
            )
            for name, (panel, t, q) in frames.items()
        ),
    )


def scene_geometry(model_path: str | None, warn: Callable[[str], Any] = print) -> SceneGeometry:
    """The scene of the model file ``model_path`` (None: the default model).

    Without a loadable model the 3D view still shows the panel frames and markers; ``warn``
    says why the meshes are missing.
    """
    try:
        from origami_sim.model import load_model

        model = load_model(model_path) if model_path else load_model()
        return geometry_from_model(model)
    except (ImportError, AttributeError, OSError, ValueError, KeyError, TypeError) as exc:
        warn(f"3D view without panel meshes: model {model_path or '(default)'} unusable ({exc})")
        return SceneGeometry()
