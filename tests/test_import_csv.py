"""Vicon Nexus CSV import: the current and the older TRAJECTORIES layouts, and refusals.

Real files from ../shared/external-data/mocap (SOURCES.md 2b, 2c); the small malformed files
are synthetic, written by the tests themselves from the real headers.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from vicon_replay.importers import MocapImportError, read_capture, read_recording
from vicon_replay.importers.nexus_csv import read_nexus_csv
from vicon_replay.importers.segments import NoSegmentsError, read_nexus_segments

PYOMECA = "mocap/pyomeca__pyomeca/3594512/tests/data"
PYCGM = "mocap/cadop__pyCGM/1750a62/SampleData"
EZC3D = "mocap/pyomeca__ezc3d-testFiles/e40a8f8"


def test_current_layout_matches_sources_and_the_c3d(external_data_dir: Path) -> None:
    """markers.csv: 51 markers, 580 frames at 100 Hz, 915 empty cells = 305 gaps, CRLF, padded."""
    path = external_data_dir / PYOMECA / "markers.csv"
    assert b"\r\n" in path.read_bytes()[:400]
    recording = read_recording(path)
    assert recording.format == "nexus_csv"
    assert (recording.n_markers, recording.n_frames, recording.rate_hz) == (51, 580, 100.0)
    assert np.array_equal(recording.frames, np.arange(1, 581))
    assert recording.missing_samples == 305
    assert int(np.isnan(recording.positions).sum()) == 915
    assert recording.units.startswith("mm")
    assert recording.labels[0] == "boite:gauche_ext"
    assert recording.subjects == ("boite", "Daphnee")
    assert recording.defects == []

    c3d = read_recording(external_data_dir / EZC3D / "Vicon.c3d")  # the same trial
    assert recording.labels == c3d.labels
    np.testing.assert_array_equal(recording.visible, c3d.visible)
    assert np.nanmax(np.abs(recording.positions - c3d.positions)) <= 0.005e-3 + 1e-9  # rounding


def test_line_endings_do_not_matter(external_data_dir: Path, tmp_path: Path) -> None:
    original = external_data_dir / PYOMECA / "markers.csv"
    lf = tmp_path / "markers_lf.csv"
    lf.write_bytes(original.read_bytes().replace(b"\r\n", b"\n"))
    a, b = read_nexus_csv(original), read_nexus_csv(lf)
    np.testing.assert_array_equal(a.positions, b.positions)
    assert a.labels == b.labels


def test_older_trajectories_layout(external_data_dir: Path) -> None:
    """Sample_Static.csv: Field #, '100,Hz', no units row, 141 channels identical to the C3D."""
    recording = read_recording(external_data_dir / PYCGM / "ROM" / "Sample_Static.csv")
    assert (recording.n_markers, recording.n_frames, recording.rate_hz) == (141, 275, 100.0)
    assert recording.missing_samples == 0
    assert "assumed" in recording.units
    assert any("26 channels are named like model outputs" in note for note in recording.notes)
    c3d = read_recording(external_data_dir / PYCGM / "ROM" / "Sample_Static.c3d")
    columns = [recording.index(label) for label in c3d.labels]  # the C3D's 115 markers
    assert np.max(np.abs(recording.positions[:, columns] - c3d.positions)) < 1e-6


@pytest.mark.parametrize(
    ("name", "reason"),
    [
        ("markers_without_header.csv", "headerless export has no rate"),
        ("Movement_trial.csv", r"no Trajectories section \(sections found: Model Outputs\)"),
    ],
)
def test_files_without_trajectories_are_refused(
    external_data_dir: Path, name: str, reason: str
) -> None:
    folder = PYOMECA if name.startswith("markers") else f"{PYCGM}/Test_Files"
    path = external_data_dir / folder / name
    with pytest.raises(MocapImportError, match=reason) as error:
        read_nexus_csv(path)
    assert error.value.path == path


# Synthetic CSV files (written here, not from a lab): header variants around two markers.
HEADER = (
    "Trajectories\n100\n,,s:a,,,s:b,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n,,{u},{u},{u},{u},{u},{u}\n"
)
ROWS = "1,0,1,2,3,4,5,6\n2,0,,,,4,5,6\n"


def _write(tmp_path: Path, text: str, name: str = "synthetic.csv") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_units_row_in_metres_and_gaps(tmp_path: Path) -> None:
    recording = read_nexus_csv(_write(tmp_path, HEADER.format(u="m") + ROWS))
    np.testing.assert_array_equal(recording.positions[0], [[1, 2, 3], [4, 5, 6]])
    assert recording.missing_samples == 1
    assert np.all(np.isnan(recording.positions[1, 0]))
    mm = read_nexus_csv(_write(tmp_path, HEADER.format(u="mm") + ROWS, "mm.csv"))
    np.testing.assert_allclose(mm.positions, recording.positions * 1e-3)


def test_sections_before_and_after_trajectories(tmp_path: Path) -> None:
    devices = "Devices\n1000\n,,Force\nFrame,Sub Frame,Fx\n,,N\n1,0,3.5\n\n"
    text = devices + HEADER.format(u="mm") + ROWS + "\nJoints\n100\n"
    recording = read_nexus_csv(_write(tmp_path, text))
    assert recording.n_frames == 2 and recording.n_markers == 2
    assert any("Devices" in note and "Joints" in note for note in recording.notes)


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        (
            "Trajectories\nfast\n,,s:a,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,2,3\n",
            "no frame rate",
        ),
        (
            "Trajectories\n100\n,,s:a,,\nFrame,Sub Frame,X,Y\n,,mm,mm\n1,0,1,2\n",
            "inconsistent header",
        ),
        (
            "Trajectories\n100\n,,s:a,,\nFrame,Sub Frame,X,Y,Z\n,,in,in,in\n1,0,1,2,3\n",
            "unknown length unit",
        ),
        (
            "Trajectories\n100\n,,s:a,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,oops,3\n",
            "not a number",
        ),
        ("Trajectories\n100\n,,s:a,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n", "no data rows"),
        ("Trajectories\n100\n,,s:a,,\nTime,X,Y,Z\n", "should start with 'Frame,Sub Frame'"),
    ],
)
def test_malformed_headers_are_refused(tmp_path: Path, text: str, reason: str) -> None:
    path = _write(tmp_path, text)
    with pytest.raises(MocapImportError, match=reason) as error:
        read_nexus_csv(path)
    assert str(path) in str(error.value)


# Segment poses (RX..TZ channels): Vicon's own solution, checked against the C3D bone points.


def test_segment_poses_match_the_bone_points_of_the_c3d(external_data_dir: Path) -> None:
    """Movement_trial.csv (Model Outputs) vs Movement_trial.c3d: for every Plug-in Gait bone
    XXX, the helical vector's rotation has columns along XXXO->XXXA, ->XXXL, ->XXXP, and the
    translation is XXXO (the CSV is rounded to about 6 significant digits)."""
    folder = external_data_dir / PYCGM / "Test_Files"
    segments = read_nexus_segments(folder / "Movement_trial.csv")
    assert (len(segments.labels), segments.n_frames, segments.rate_hz) == (19, 323, 120.0)
    assert segments.first_frame == 695 and segments.labels[0] == "Test:HED"
    c3d = read_recording(folder / "Movement_trial.c3d")
    compared = 0
    for s, label in enumerate(segments.labels):
        bone = label.split(":")[1]
        o, a, lat, p = (c3d.positions[:, c3d.index(bone + k)] for k in "OALP")
        for row in np.flatnonzero(segments.visible[:, s] & np.isfinite(o).all(axis=1)):
            axes = np.column_stack(
                [(v[row] - o[row]) / np.linalg.norm(v[row] - o[row]) for v in (a, lat, p)]
            )
            pose = segments.pose(row, s)
            rotation = Rotation.from_quat(pose.quaternion).as_matrix()
            assert Rotation.from_matrix(rotation.T @ axes).magnitude() < 1e-4  # rad
            assert np.linalg.norm(pose.translation - o[row]) < 2e-5  # m
            compared += 1
    assert compared > 19 * 300


def test_files_without_segments(external_data_dir: Path) -> None:
    with pytest.raises(NoSegmentsError, match="no segment channels"):
        read_nexus_segments(external_data_dir / PYOMECA / "markers.csv")
    markers, segments = read_capture(external_data_dir / PYOMECA / "markers.csv")
    assert markers is not None and markers.n_markers == 51 and segments is None
    markers, segments = read_capture(
        external_data_dir / PYCGM / "Test_Files" / "Movement_trial.csv"
    )
    assert markers is None and segments is not None


SEGMENTS = (
    "Segments\n100\n,,rig:box,,,,,,,,\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ,SX,SY,SZ\n"
    ",,rad,rad,rad,m,m,m,m,m,m\n"
    "1,0,0,0,1.5707963267948966,1,2,3,0.1,0.1,0.1\n"
    "2,0,0,,0,1,2,3,0.1,0.1,0.1\n"
)


def test_synthetic_segments_in_radians_and_metres(tmp_path: Path) -> None:
    """Synthetic Segments section (written here): a quarter turn about Z, then a blank cell."""
    path = tmp_path / "segments.csv"
    path.write_text(SEGMENTS)
    segments = read_nexus_segments(path)
    assert segments.labels == ("rig:box",) and segments.visible.tolist() == [[True], [False]]
    pose = segments.pose(0, 0)
    np.testing.assert_allclose(pose.translation, [1, 2, 3])
    np.testing.assert_allclose(pose.quaternion, [0, 0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-12)
    y_up = segments.rotated_to_z_up("+Y")  # lab Y becomes Z: the vertical is now lab Y
    np.testing.assert_allclose(y_up.translations_m[0, 0], [1, -3, 2])
    q = Rotation.from_rotvec(y_up.rotation_vectors_rad[0, 0]).as_matrix()
    np.testing.assert_allclose(q @ [1, 0, 0], [0, 0, 1], atol=1e-12)  # x was along lab +Y
    path.write_text(SEGMENTS.replace("rad,rad,rad", "grad,grad,grad"))
    with pytest.raises(MocapImportError, match="rotation units"):
        read_nexus_segments(path)
