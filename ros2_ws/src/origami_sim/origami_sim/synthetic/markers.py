"""The 14 mm retro-reflective targets on the panels: labels and positions in each panel frame.

Four targets per panel (one may be occluded and the panel pose still follows from three),
labelled ``<subject>:<panel>_<n>`` as Vicon Tracker names the markers of a subject. Each target
sits on the line from the panel outline's centroid to one outline vertex, at a fraction of the
way that differs per marker and per panel, so every panel carries an asymmetric pattern that a
tracker labels without ambiguity. The target centre stands off the panel mid-plane by half the
panel thickness plus the target radius plus its base, on the side the outline's winding
(right-hand rule) calls the normal.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from origami_msgs_py import contract
from origami_msgs_py.convert import MARKER_DIAMETER_M

FloatArray = NDArray[np.float64]

MARKERS_PER_PANEL = 4
TARGET_BASE_M = 1.0e-3
"""Height of a target's mounting base above the panel surface (m)."""
RADIAL_FRACTIONS: tuple[float, ...] = (0.55, 0.78, 0.42, 0.66)
"""Fraction of the centroid-to-vertex distance at which each target sits (rolled per panel)."""


@dataclass(frozen=True)
class MarkerLayout:
    """Marker labels and their positions in their panel's frame.

    Attributes:
        labels: ``subject:P1_1`` ... in panel order, :data:`MARKERS_PER_PANEL` per panel.
        panels: the panel of each label.
        positions: (n, 3) target centres in their own panel's frame (m).
    """

    labels: tuple[str, ...]
    panels: tuple[str, ...]
    positions: FloatArray

    def of_panel(self, panel: str) -> NDArray[np.bool_]:
        """Mask of the markers on ``panel``."""
        return np.array([p == panel for p in self.panels])


def _plane(outline: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Centroid and unit normal (right-hand rule over the vertex order) of a planar outline."""
    centroid = outline.mean(axis=0)
    rel = outline - centroid
    area_vector = 0.5 * np.sum(np.cross(rel, np.roll(rel, -1, axis=0)), axis=0)
    norm = float(np.linalg.norm(area_vector))
    if norm < 1e-9:
        raise ValueError("panel outline is degenerate (zero area)")
    return centroid, area_vector / norm


def layout_from_outlines(
    outlines: Mapping[str, FloatArray],
    panel_thickness_m: float,
    subject: str = contract.SUBJECT,
) -> MarkerLayout:
    """Place the targets on every panel of :data:`origami_msgs_py.contract.PANELS`.

    Args:
        outlines: per panel, its outline vertices (k >= 3, in order) in the panel frame (m).
        panel_thickness_m: panel thickness (m); targets stand on the panel surface.
        subject: Vicon subject name used in the labels.
    """
    labels: list[str] = []
    panels: list[str] = []
    positions: list[FloatArray] = []
    standoff = 0.5 * panel_thickness_m + TARGET_BASE_M + 0.5 * MARKER_DIAMETER_M
    for p_index, panel in enumerate(contract.PANELS):
        if panel not in outlines:
            raise ValueError(f"no outline for panel {panel}")
        outline = np.asarray(outlines[panel], dtype=np.float64)
        if outline.ndim != 2 or outline.shape[0] < 3 or outline.shape[1] != 3:
            raise ValueError(f"outline of {panel} must be (k >= 3, 3), got {outline.shape}")
        centroid, normal = _plane(outline)
        vertices = np.linspace(0, outline.shape[0], MARKERS_PER_PANEL, endpoint=False).astype(int)
        fractions = np.roll(RADIAL_FRACTIONS, p_index)
        for m, (v, f) in enumerate(zip(vertices, fractions, strict=True), start=1):
            labels.append(f"{subject}:{panel}_{m}")
            panels.append(panel)
            positions.append(centroid + f * (outline[v] - centroid) + standoff * normal)
    return MarkerLayout(tuple(labels), tuple(panels), np.array(positions))
