"""Rerun logging: panel meshes and hinge frames from the model file (drawn from each panel's
first pose on), columnar chunked sends, display units, the two timelines, the instant marks,
every blueprint view matching logged entities, the palette, escaped Markdown, the Summary and
the provenance property, and a file that `rerun rrd verify` accepts even when closed early."""

from __future__ import annotations

import colorsys
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from origami_msgs_py import palette
from origami_msgs_py.contract import HINGE_STATES, PANELS
from origami_msgs_py.provenance import Provenance, escape_markdown
from origami_sim.compare.geometry import scene_geometry
from origami_sim.compare.rerun_log import (
    COLORS,
    RELEASE_TIMELINE,
    TABS,
    TIMELINE,
    RerunLog,
    blueprint,
    display_unit,
    framing_eye,
)
from origami_sim.compare.rrd_read import read_rrd
from origami_sim.compare.summary import format_markdown
from origami_sim.model.hinge_states import FOLD_PANELS
from origami_sim.model.prototype import load_model

RERUN = Path(sys.executable).parent / "rerun"
T0 = 1_700_000_000_000_000_000


IDENTITY = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0])


def test_meshes_and_hinge_frames_come_from_the_model_file(tmp_path: Path) -> None:
    model = load_model()
    log = RerunLog(tmp_path / "scene.rrd", geometry=scene_geometry(None))
    for source in ("measured", "predicted"):
        for panel in PANELS:
            log.panel_pose(source, panel, T0, IDENTITY)
    log.close()
    contents = read_rrd(tmp_path / "scene.rrd")
    for source in ("measured", "predicted"):
        for panel in PANELS:
            _, meshes = contents.series(f"/world/{source}/{panel}/mesh", "Mesh3D:vertex_positions")
            vertices = np.array(meshes[0])
            np.testing.assert_allclose(vertices[:, :2], model.outlines[panel], atol=1e-7)
            np.testing.assert_allclose(vertices[:, 2], 0.0)
        for fold, (inbound, outbound) in FOLD_PANELS.items():
            _, a0 = contents.series(
                f"/world/{source}/{inbound}/{fold}/A0", "Transform3D:translation"
            )
            np.testing.assert_allclose(np.ravel(a0[0]), model.hinge_frame(fold).origin, atol=1e-7)
            assert (
                f"/world/{source}/{outbound}/{fold}/A1",
                "TransformAxes3D:axis_length",
            ) in contents.temporal
    colors = {
        contents.series(f"/world/{s}/P1/mesh", "Mesh3D:albedo_factor")[1][0][0]
        for s in ("measured", "predicted")
    }
    assert len(colors) == 2  # measured and predicted are told apart


def test_a_panel_is_not_drawn_before_its_first_pose(tmp_path: Path) -> None:
    """Before the prediction starts nothing predicted is drawn (not a mesh at the origin)."""
    log = RerunLog(tmp_path / "late.rrd", geometry=scene_geometry(None))
    log.panel_pose("measured", "P1", T0, IDENTITY)
    log.panel_pose("predicted", "P1", T0 + 500_000_000, IDENTITY)
    log.close()
    contents = read_rrd(tmp_path / "late.rrd")
    assert not any(entity.endswith("/mesh") for entity, _ in contents.static)
    times, _ = contents.series("/world/predicted/P1/mesh", "Mesh3D:vertex_positions")
    assert list(times) == [T0 + 500_000_000]
    times, _ = contents.series("/world/measured/P1/mesh", "Mesh3D:vertex_positions")
    assert list(times) == [T0]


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


def test_time_since_release_runs_beside_bag_time(tmp_path: Path) -> None:
    log = RerunLog(tmp_path / "timeline.rrd", chunk_rows=1)
    log.energy(T0, 0.1, 0.2, 0.3)  # before the release is known: bag time only
    log.release(T0 + 10_000_000, HINGE_STATES, np.zeros(7))
    log.energy(T0 + 30_000_000, 0.1, 0.2, 0.3)
    log.close()
    from rerun.chunk import RrdReader

    durations = []
    for chunk in RrdReader(tmp_path / "timeline.rrd").stream():
        if chunk.entity_path == "/energy/total" and not chunk.is_static:
            batch = chunk.to_record_batch()
            if RELEASE_TIMELINE in batch.schema.names:
                durations += batch.column(RELEASE_TIMELINE).cast("int64").to_pylist()
            assert TIMELINE in batch.schema.names
    assert durations == [20_000_000]  # ns after the release


def test_release_and_deployments_are_marked_on_the_hinge_state_plots(tmp_path: Path) -> None:
    log = RerunLog(tmp_path / "marks.rrd")
    release = np.radians(np.array([-170.0, 1.0, 0.0, 0.0, 10.0, 20.0, 30.0]))
    release[2:4] = 0.001
    log.release(T0, HINGE_STATES, release)
    log.hinge_states("measured", T0 + 400_000_000, HINGE_STATES, np.full(7, 0.01))
    log.deployment("measured", T0 + 400_000_000)
    log.close()
    contents = read_rrd(tmp_path / "marks.rrd")
    times, values = contents.scalars("/hinge_states/fold_4_3/theta1/release")
    assert list(times) == [T0] and values[0] == pytest.approx(-170.0)  # deg
    times, values = contents.scalars("/hinge_states/fold_4_3/delta2/release")
    assert values[0] == pytest.approx(1.0)  # mm
    times, values = contents.scalars("/hinge_states/fold_4_3/theta1/deployed_measured")
    assert list(times) == [T0 + 400_000_000]
    assert values[0] == pytest.approx(math.degrees(0.01))
    _, events = contents.series("/events", "TextLog:text")
    assert any("0.400 s" in str(e) for e in events)


def _views(container):
    for item in container.contents:
        if hasattr(item, "origin"):
            yield item
        else:
            yield from _views(item)


def test_every_time_series_view_shows_logged_entities(tmp_path: Path) -> None:
    """The views' origins and contents name entities a comparison logs (an empty view, such as
    a wildcard in the middle of a path, which Rerun's filters do not expand, fails here)."""
    from origami_sim.compare.session import ComparisonSession
    from test_compare_session import synthetic_trial

    rrd = tmp_path / "session.rrd"
    log = RerunLog(rrd, geometry=scene_geometry(None))
    session = ComparisonSession(log=log)
    for topic, sample in synthetic_trial(duration_s=0.6):
        session.on_sample(topic, sample)
    session.finish()
    log.metrics_document(format_markdown(session.values()))  # as the comparator and trial do
    log.close()
    entities = read_rrd(rrd).entities
    tabs = blueprint().root_container.contents[1]
    assert [t.name for t in tabs.contents] == list(TABS)
    views = list(_views(blueprint().root_container))
    assert len(views) > 30
    for view in views:
        origin = str(view.origin)
        contents = view.contents if isinstance(view.contents, list) else [view.contents]
        for rule in contents:
            rule = str(rule).replace("$origin", origin)
            prefix = rule.removesuffix("/**")
            assert "*" not in prefix, f"{view.name}: Rerun filters expand only a trailing /**"
            drawn = {e for e in entities if e == prefix or e.startswith(prefix + "/")}
            assert drawn, f"view {view.name!r} ({rule}) shows no logged entity"


def test_one_palette_for_every_role() -> None:
    roles = list(palette.ROLES.values())
    assert len(set(roles)) == 4  # measured, a-priori, calibrated, residual: each its own
    hues = sorted(360.0 * colorsys.rgb_to_hsv(*(c / 255.0 for c in rgb))[0] for rgb in roles)
    gaps = np.diff([*hues, hues[0] + 360.0])
    assert gaps.min() > 30.0  # four hues at least 30 deg apart on the colour wheel
    assert COLORS == {"measured": palette.MEASURED, "predicted": palette.A_PRIORI}
    assert "measured blue" in palette.legend() and "residual purple" in palette.legend()
    names = [v.name for v in _views(blueprint().root_container)]
    assert any("measured (blue) vs predicted (orange)" in str(n) for n in names)
    calibrated = [
        v.name
        for v in _views(
            blueprint(
                {"measured": palette.MEASURED, "predicted": palette.CALIBRATED}
            ).root_container
        )
    ]
    assert any("predicted (green)" in str(n) for n in calibrated)


def test_markdown_is_escaped_wherever_generated() -> None:
    assert escape_markdown("max |error|") == "max \\|error\\|"
    assert escape_markdown("a_b *c* [d](e) <f>") == "a\\_b \\*c\\* \\[d\\](e) \\<f\\>"
    table = format_markdown({}, "Comparison summary: my_trial")
    header = next(line for line in table.splitlines() if "RMSE" in line)
    assert header.count("|") - header.count("\\|") == 6  # five cells, "max |error|" is one
    assert "my\\_trial" in table


def test_summary_and_provenance_are_in_the_recording(tmp_path: Path) -> None:
    provenance = Provenance.of_process(source="bags/cup_down_01", data="synthetic")
    log = RerunLog(tmp_path / "summary.rrd", recording_name="cup_down_01", provenance=provenance)
    log.summary_document({"measured/deployment_time_s": 0.61, "predicted/deployment_time_s": 0.58})
    log.close()
    contents = read_rrd(tmp_path / "summary.rrd")
    text = str(contents.static[("/summary", "TextDocument:text")][0])
    assert "cup\\_down\\_01 (SYNTHETIC)" in text and "0.610" in text and "0.580" in text
    assert "bags/cup\\_down\\_01" in text and "software version" in text
    from rerun.chunk import RrdReader

    properties: dict[str, object] = {}
    for chunk in RrdReader(tmp_path / "summary.rrd").stream():
        if chunk.entity_path == "/__properties/provenance":
            batch = chunk.to_record_batch()
            properties |= {n: batch.column(n).to_pylist()[-1] for n in batch.schema.names}
    assert properties["source"] == ["bags/cup_down_01"] and properties["data"] == ["synthetic"]
    assert set(provenance.as_dict()) - {"source_sha256", "model", "hinge_set"} <= set(properties)


def test_the_3d_eye_frames_every_pose() -> None:
    lower, upper = np.array([-0.2, -0.1, 0.5]), np.array([0.4, 0.3, 1.2])
    eye = framing_eye(lower, upper)
    target, position = np.array(eye.look_target), np.array(eye.position)
    np.testing.assert_allclose(target, 0.5 * (lower + upper))
    radius = 0.5 * np.linalg.norm(upper - lower) + 0.25
    distance = np.linalg.norm(position - target)
    assert math.degrees(2 * math.asin(radius / distance)) == pytest.approx(60.0)
    assert position[2] > target[2]  # from above
