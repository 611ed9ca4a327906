"""Rerun logging: panel meshes and hinge frames from the model file, columnar chunked sends,
display units, and a file that `rerun rrd verify` accepts even when closed early."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
from origami_msgs_py.contract import HINGE_STATES, PANELS
from origami_sim.compare.geometry import scene_geometry
from origami_sim.compare.rerun_log import RerunLog, display_unit
from origami_sim.compare.rrd_read import read_rrd
from origami_sim.model.hinge_states import FOLD_PANELS
from origami_sim.model.prototype import load_model

RERUN = Path(sys.executable).parent / "rerun"
T0 = 1_700_000_000_000_000_000


def test_meshes_and_hinge_frames_come_from_the_model_file(tmp_path: Path) -> None:
    model = load_model()
    log = RerunLog(tmp_path / "scene.rrd", geometry=scene_geometry(None))
    log.close()
    contents = read_rrd(tmp_path / "scene.rrd")
    for source in ("measured", "predicted"):
        for panel in PANELS:
            vertices = np.array(
                contents.static[(f"/world/{source}/{panel}/mesh", "Mesh3D:vertex_positions")]
            )
            np.testing.assert_allclose(vertices[:, :2], model.outlines[panel], atol=1e-7)
            np.testing.assert_allclose(vertices[:, 2], 0.0)
        for fold, (inbound, outbound) in FOLD_PANELS.items():
            a0 = contents.static[
                (f"/world/{source}/{inbound}/{fold}/A0", "Transform3D:translation")
            ]
            np.testing.assert_allclose(np.ravel(a0), model.hinge_frame(fold).origin, atol=1e-7)
            assert (
                f"/world/{source}/{outbound}/{fold}/A1",
                "TransformAxes3D:axis_length",
            ) in contents.static
    colors = {
        contents.static[(f"/world/{s}/P1/mesh", "Mesh3D:albedo_factor")][0]
        for s in ("measured", "predicted")
    }
    assert len(colors) == 2  # measured and predicted are told apart


def test_history_is_sent_in_columnar_chunks_not_per_sample(tmp_path: Path) -> None:
    log = RerunLog(tmp_path / "chunks.rrd", chunk_rows=50)
    n = 230
    for k in range(n):
        log.hinge_states("measured", T0 + k * 10_000_000, HINGE_STATES, np.full(7, 0.001 * k))
    log.close()
    assert log.column_sends == len(HINGE_STATES) * math.ceil(n / 50)
    contents = read_rrd(tmp_path / "chunks.rrd")
    times, values = contents.scalars("/hinge_states/fold_4_3/delta2/measured")
    np.testing.assert_array_equal(times, T0 + np.arange(n) * 10_000_000)
    np.testing.assert_allclose(values, 1000.0 * 0.001 * np.arange(n))  # mm
    _, angles = contents.scalars("/hinge_states/fold_4_3/theta1/measured")
    np.testing.assert_allclose(angles, np.degrees(0.001 * np.arange(n)))


def test_a_file_closed_after_a_few_samples_verifies(tmp_path: Path) -> None:
    log = RerunLog(tmp_path / "short.rrd", chunk_rows=1000)
    log.energy(T0, 0.1, 0.2, 0.3)
    log.close()
    log.close()  # idempotent
    assert (
        subprocess.run(
            [RERUN, "rrd", "verify", tmp_path / "short.rrd"], capture_output=True
        ).returncode
        == 0
    )
    times, total = read_rrd(tmp_path / "short.rrd").scalars("/energy/total")
    assert list(times) == [T0] and total[0] == 0.3


def test_display_units() -> None:
    assert display_unit("rad") == ("deg", 180.0 / math.pi)
    assert display_unit("m") == ("mm", 1000.0)
    assert display_unit("J") == ("J", 1.0)


def test_bag_time_is_the_only_timeline(tmp_path: Path) -> None:
    log = RerunLog(tmp_path / "timeline.rrd")
    log.event(T0, "clamp release (measured)")
    log.energy(T0, 0.1, 0.2, 0.3)
    log.close()
    from rerun.chunk import RrdReader

    timelines = {
        name
        for chunk in RrdReader(tmp_path / "timeline.rrd").stream()
        for name in chunk.timeline_names
    }
    assert timelines == {"bag_time"}
