"""Vicon Nexus CSV import: the current and the older TRAJECTORIES layouts, and refusals.

Real files from ../shared/external-data/mocap (SOURCES.md 2b, 2c); the small malformed files
are synthetic, written by the tests themselves from the real headers.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from vicon_replay.importers import MocapImportError, read_recording
from vicon_replay.importers.nexus_csv import read_nexus_csv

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
