"""Panel meshes for RViz and Foxglove, ROS-free: panel poses in, ``PanelMeshes`` samples out.

The :mod:`~origami_sim.nodes.panel_markers_node` feeds it the measured (``/vicon/<subject>/<panel>``)
and predicted (``/predicted/<subject>/<panel>``) panel poses. Poses are grouped by stamp (one
capture frame or one prediction sample): a frame is emitted once all four panels arrived at its
stamp, or, when a panel is missing (occluded, invalid), as soon as a newer stamp starts, with
the panels it has. Each emitted :class:`~origami_msgs_py.samples.PanelMeshes` carries the model
file's outlines (:func:`~origami_sim.compare.geometry.panel_triangles`) and the suite palette's
colour of its source (measured blue; prediction orange a-priori, green calibrated).
:data:`PARAMETERS` is the node's parameter table (``python -m origami_sim.panel_markers``
prints it as the README's table).
"""

from __future__ import annotations

from origami_msgs_py import contract, palette
from origami_msgs_py.parameters import ParameterSpec, markdown_table
from origami_msgs_py.samples import PanelMeshes, PanelPose, Pose

from origami_sim.compare.geometry import panel_triangles
from origami_sim.model.prototype import PrototypeModel

MESH_ALPHA = 200
"""Opacity (0..255) of the panel meshes: the other source stays visible through them."""
PREDICTION_COLORS = {"a_priori": palette.A_PRIORI, "calibrated": palette.CALIBRATED}

NODE_NAME = "panel_markers"
SUMMARY = ("Publishes the measured and predicted panels as MarkerArray meshes for RViz and "
           "Foxglove.")
PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec("subject", "string", contract.SUBJECT, "Vicon subject of the panel-pose topics"),
    ParameterSpec("model", "string", "", "Model file whose panel outlines are drawn; empty = the "
                  "shipped prototype"),
    ParameterSpec("prediction", "string", "a_priori", "Colour of the predicted meshes",
                  choices=tuple(PREDICTION_COLORS)),
)


def source_color(source: str, prediction: str = "a_priori") -> tuple[int, int, int, int]:
    """RGBA (0..255) of a source's meshes: measured blue, predicted per ``prediction``."""
    if source == contract.MEASURED_SOURCE:
        rgb = palette.MEASURED
    elif prediction in PREDICTION_COLORS:
        rgb = PREDICTION_COLORS[prediction]
    else:
        raise ValueError(
            f"prediction must be one of {sorted(PREDICTION_COLORS)}, got {prediction!r}"
        )
    return (*rgb, MESH_ALPHA)


class PanelMeshFrames:
    """Groups one source's panel poses by stamp into :class:`PanelMeshes` (see the module).

    Args:
        model: Model whose outlines are drawn.
        source: ``vicon`` (measured) or ``predicted``.
        subject: Vicon subject of the topics.
        prediction: ``a_priori`` or ``calibrated`` (colour of the predicted meshes).
    """

    def __init__(
        self,
        model: PrototypeModel,
        source: str,
        subject: str = contract.SUBJECT,
        prediction: str = "a_priori",
    ) -> None:
        self.source = source
        self.subject = subject
        self.color = source_color(source, prediction)
        self.triangles = panel_triangles(model)
        self._stamp: int | None = None
        self._poses: dict[str, Pose] = {}

    def add(self, sample: PanelPose) -> list[PanelMeshes]:
        """Take one panel pose; returns the frames it completes (zero, one or two)."""
        out: list[PanelMeshes] = []
        if not sample.pose.is_valid or sample.panel not in self.triangles:
            return out
        if self._stamp is not None and sample.stamp_ns != self._stamp:
            if sample.stamp_ns < self._stamp:
                return out  # older than the frame being filled: already superseded
            out += self.finish()
        self._stamp = sample.stamp_ns
        self._poses[sample.panel] = sample.pose
        if len(self._poses) == len(self.triangles):
            out += self.finish()
        return out

    def finish(self) -> list[PanelMeshes]:
        """The frame being filled, with the panels it has (empty list when none)."""
        if self._stamp is None or not self._poses:
            self._stamp = None
            return []
        frame = PanelMeshes(
            stamp_ns=self._stamp,
            poses=dict(self._poses),
            triangles={p: self.triangles[p] for p in self._poses},
            color=self.color,
            source=self.source,
            subject=self.subject,
        )
        self._poses.clear()
        self._stamp = None
        return [frame]


if __name__ == "__main__":
    print(markdown_table(PARAMETERS), end="")
