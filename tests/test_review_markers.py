"""RViz / Foxglove panel meshes: the MarkerArray topics round-trip through the contract
converters, their meshes equal the model file's outlines at the panel poses, the predicted
meshes only exist once the prediction starts, and every marker has a short lifetime."""

from __future__ import annotations

import numpy as np
from origami_msgs_py import contract, palette
from origami_msgs_py.convert import deserialize, from_message, serialize, to_message
from origami_msgs_py.samples import MarkerFrame, PanelMeshes, PanelPose, Pose
from origami_sim.model.prototype import load_model
from origami_sim.panel_markers import PanelMeshFrames
from scipy.spatial.transform import Rotation

T0 = 1_700_000_000_000_000_000


def _pose(k: int, panel: int) -> Pose:
    q = Rotation.from_euler("xyz", [0.1 * panel, 0.2 * k, -0.3]).as_quat()
    return Pose([0.1 * panel, 0.01 * k, 1.0], q)


def test_meshes_round_trip_and_equal_the_model_outlines() -> None:
    model = load_model()
    frames = PanelMeshFrames(model, contract.MEASURED_SOURCE)
    out = []
    for panel_index, panel in enumerate(contract.PANELS):
        out += frames.add(PanelPose(T0, panel, _pose(0, panel_index)))
    assert len(out) == 1  # one array once the four panels of the frame arrived
    meshes = out[0]
    spec = contract.MEASURED_PANEL_MESHES
    back = from_message(deserialize(serialize(meshes), spec.msgtype), spec.msgtype)
    assert isinstance(back, PanelMeshes)
    assert back.color == (*palette.MEASURED, 200) and back.source == "vicon"
    assert back.stamp_ns == T0
    for panel_index, panel in enumerate(contract.PANELS):
        pose = back.poses[panel]
        np.testing.assert_array_equal(pose.translation, _pose(0, panel_index).translation)
        triangles = back.triangles[panel]  # (k, 3, 3), panel frame
        outline = model.outlines[panel]
        # A fan over the outline: every outline vertex is used, every triangle shares vertex 0,
        # and the triangles tile the polygon (areas add up to the shoelace area).
        vertices = {tuple(np.round(v[:2], 12)) for v in triangles.reshape(-1, 3)}
        assert vertices == {tuple(np.round(v, 12)) for v in outline}
        np.testing.assert_array_equal(
            triangles[:, 0], np.tile(triangles[0, 0], (len(triangles), 1))
        )
        np.testing.assert_allclose(triangles[..., 2], 0.0)
        area = (
            0.5
            * np.abs(
                np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])[:, 2]
            ).sum()
        )
        x, y = outline[:, 0], outline[:, 1]
        shoelace = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
        assert abs(area - shoelace) < 1e-12
    markers = to_message(meshes).markers
    assert [m.type for m in markers] == [11] * 4  # TRIANGLE_LIST
    assert [m.ns for m in markers] == [
        contract.panel_child_frame(p, contract.SUBJECT, "vicon") for p in contract.PANELS
    ]
    lifetime = markers[0].lifetime.sec * 10**9 + markers[0].lifetime.nanosec
    assert lifetime == contract.MARKER_LIFETIME_NS


def test_an_occluded_panel_is_left_out_when_the_next_frame_starts() -> None:
    frames = PanelMeshFrames(load_model(), contract.MEASURED_SOURCE)
    out = []
    for panel_index, panel in enumerate(contract.PANELS[:3]):  # P4 occluded at T0
        out += frames.add(PanelPose(T0, panel, _pose(0, panel_index)))
    assert out == []
    out = frames.add(PanelPose(T0 + 10_000_000, "P1", _pose(1, 0)))
    assert len(out) == 1 and set(out[0].poses) == {"P1", "P2", "P3"}
    bad = Pose([np.nan, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0])
    assert frames.add(PanelPose(T0 + 10_000_000, "P2", bad)) == []  # never drawn
    assert [set(f.poses) for f in frames.finish()] == [{"P1"}]


def test_predicted_meshes_take_the_prediction_colour_and_start_with_the_prediction() -> None:
    model = load_model()
    for prediction, rgb in (("a_priori", palette.A_PRIORI), ("calibrated", palette.CALIBRATED)):
        frames = PanelMeshFrames(model, contract.PREDICTED_SOURCE, prediction=prediction)
        assert frames.finish() == []  # no prediction yet: nothing drawn (not at the origin)
        out = []
        for panel_index, panel in enumerate(contract.PANELS):
            out += frames.add(
                PanelPose(T0, panel, _pose(0, panel_index), source=contract.PREDICTED_SOURCE)
            )
        back = from_message(to_message(out[0]), contract.PREDICTED_PANEL_MESHES.msgtype)
        assert back.color[:3] == rgb and back.source == contract.PREDICTED_SOURCE


def test_vicon_markers_vanish_when_occluded() -> None:
    frame = MarkerFrame(T0, ("origami:a", "origami:b"), [[0.0, 0.0, 1.0], [np.nan] * 3])
    markers = to_message(frame).markers
    assert len(markers) == 1  # the occluded one is not sent ...
    lifetime = markers[0].lifetime.sec * 10**9 + markers[0].lifetime.nanosec
    assert 0 < lifetime <= 2 * 10**9 / contract.MARKERS.rate_hz  # ... and expires in two frames
