"""TRC import of the real OpenSim and pyomeca files (SOURCES.md 2b, 2d), defects and refusals."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from vicon_replay.importers import MocapImportError, read_recording
from vicon_replay.importers.to_bag import stamps_ns
from vicon_replay.importers.trc import read_trc

TEST = "mocap/opensim-org__opensim-core/0435b08/OpenSim/Common/Test"
SHARED = "mocap/opensim-org__opensim-core/0435b08/OpenSim/Tests/shared"
PYOMECA = "mocap/pyomeca__pyomeca/3594512/tests/data"

# file, markers, frames (rows), rate (Hz), missing cells (coordinates), unit, defect fragment
CASES = [
    (f"{TEST}/dataWithBlanksForMissingMarkers.trc", 40, 464, 250.0, 45015, "mm", None),
    (f"{TEST}/dataWithEformat.trc", 14, 5, 119.88012, 0, "m", None),
    (f"{TEST}/dataWithNaNsOfDifferentCases.trc", 14, 5, 250.0, 15, "mm", None),
    (f"{TEST}/dataWithNaNsWithSpaces.trc", 42, 427, 100.0, 66, "mm", "OrigNumFrames 128"),
    (f"{TEST}/exampleFormat.trc", 3, 5, 100.0, 6, "m", None),
    (f"{TEST}/std_walking5_markers.trc", 40, 112, 250.0, 6231, "mm", "inconsistent rate"),
    (f"{SHARED}/gait10dof18musc_walk_CRLF_line_ending.trc", 41, 10, 60.0, 0, "mm", None),
    (f"{PYOMECA}/markers.trc", 51, 93, 100.0, 0, "mm", "truncated: header declares NumFrames 652"),
]


@pytest.mark.parametrize(
    ("name", "markers", "frames", "rate", "nan_cells", "unit", "defect"), CASES
)
def test_real_trc_matches_sources(
    external_data_dir: Path,
    name: str,
    markers: int,
    frames: int,
    rate: float,
    nan_cells: int,
    unit: str,
    defect: str | None,
) -> None:
    recording = read_recording(external_data_dir / name)
    assert recording.format == "trc"
    assert (recording.n_markers, recording.n_frames, recording.rate_hz) == (markers, frames, rate)
    assert int(np.isnan(recording.positions).sum()) == nan_cells
    assert recording.missing_samples * 3 == nan_cells  # every gap in these files is a whole sample
    assert recording.units.split()[0] == unit
    if defect is None:
        assert recording.defects == []
    else:
        assert any(defect in d for d in recording.defects), recording.defects
    seen = recording.positions[recording.visible]
    assert not np.any(np.all(seen == 0.0, axis=1))
    assert np.all(np.abs(seen) < 10.0)


def test_blanks_match_the_c3d_they_came_from(external_data_dir: Path) -> None:
    """dataWithBlanksForMissingMarkers.trc is a Mokka export of the first 464 frames of walking5.c3d."""
    trc = read_trc(external_data_dir / TEST / "dataWithBlanksForMissingMarkers.trc")
    c3d = read_recording(external_data_dir / SHARED / "walking5.c3d")
    assert trc.labels == c3d.labels
    np.testing.assert_array_equal(trc.visible, c3d.visible[:464])
    assert np.nanmax(np.abs(trc.positions - c3d.positions[:464])) < 1e-8  # 5 decimals in mm


def test_nan_spellings(external_data_dir: Path) -> None:
    """exampleFormat.trc: frame 1 marker1 blank, frame 3 marker2 'Nan nan NAN'."""
    recording = read_trc(external_data_dir / TEST / "exampleFormat.trc")
    assert list(recording.frames) == [1, 2, 3, 4, 5]
    assert not recording.visible[0, 0] and not recording.visible[2, 1]
    assert recording.missing_samples == 2
    np.testing.assert_allclose(recording.positions[1, 0], [-0.273, 0.0745, -1.57])  # metres file
    assert list(stamps_ns(recording, 7)) == [7 + k * 10_000_000 for k in range(5)]


def test_e_format_and_non_integer_rate(external_data_dir: Path) -> None:
    recording = read_trc(external_data_dir / TEST / "dataWithEformat.trc")
    assert recording.rate_hz == 119.88012
    np.testing.assert_allclose(recording.positions[0, 0], [-0.273, 0.0746, -1.57])


def test_inconsistent_rate_can_be_stamped_from_the_time_column(external_data_dir: Path) -> None:
    """std_walking5_markers.trc: DataRate 250 Hz but the Time column steps by 0.04 s."""
    recording = read_trc(external_data_dir / TEST / "std_walking5_markers.trc")
    assert any("not aligned" in d for d in recording.defects)  # the 2-tab name row
    assert recording.labels[:3] == ("LTH3", "T10", "LTB2")
    by_frames = stamps_ns(recording, 0)
    by_column = stamps_ns(recording, 0, timing="time-column")
    assert by_frames[-1] == round(111 / 250 * 1e9)
    assert by_column[-1] == round(4.408e9)
    assert np.diff(by_column)[-1] == 8_000_000  # the final frame, 0.008 s after the previous


def test_crlf_copy_reads_the_same(external_data_dir: Path, tmp_path: Path) -> None:
    """The 'CRLF' file is LF in git (SOURCES.md); convert a copy to test CRLF for real."""
    original = external_data_dir / SHARED / "gait10dof18musc_walk_CRLF_line_ending.trc"
    crlf = tmp_path / "crlf.trc"
    crlf.write_bytes(original.read_bytes().replace(b"\n", b"\r\n"))
    a, b = read_trc(original), read_trc(crlf)
    np.testing.assert_array_equal(a.positions, b.positions)
    assert a.labels == b.labels and a.defects == b.defects == []


# Synthetic TRC files (written here): a valid two-marker file, then broken one field at a time.
GOOD = (
    "PathFileType\t4\t(X/Y/Z)\tsynthetic.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
    "{rate}\t100\t2\t{markers}\t{units}\n"
    "Frame#\tTime\ta\t\t\tb\t\t\n"
    "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
    "\n"
    "1\t0\t1\t2\t3\t4\t5\t6\n"
    "2\t0.01\t1\t2\t3\t-nan\t5\t6\n"
)


def _trc(tmp_path: Path, rate: str = "100", markers: str = "2", units: str = "mm") -> Path:
    path = tmp_path / "synthetic.trc"
    path.write_text(GOOD.format(rate=rate, markers=markers, units=units))
    return path


def test_synthetic_good_file(tmp_path: Path) -> None:
    recording = read_trc(_trc(tmp_path))
    np.testing.assert_allclose(recording.positions[0], [[1e-3, 2e-3, 3e-3], [4e-3, 5e-3, 6e-3]])
    assert recording.missing_samples == 1  # one NaN coordinate makes the sample missing
    assert np.all(np.isnan(recording.positions[1, 1]))


def test_skipped_frame_numbers_stay_gaps_in_time(tmp_path: Path) -> None:
    path = _trc(tmp_path)
    path.write_text(path.read_text() + "5\t0.04\t1\t2\t3\t4\t5\t6\n")  # frames 1, 2, 5
    recording = read_trc(path)
    assert list(recording.frames) == [1, 2, 5]
    assert list(stamps_ns(recording, 0)) == [0, 10_000_000, 40_000_000]
    assert any("NumFrames 2" in d for d in recording.defects)  # 3 rows, 2 declared


@pytest.mark.parametrize(
    ("kwargs", "reason"),
    [
        ({"rate": ""}, "no frame rate"),
        ({"rate": "0"}, "no frame rate"),
        ({"rate": "fast"}, "DataRate is 'fast', not a number"),
        ({"markers": "3"}, "inconsistent header: NumMarkers is 3 but line 4 names 2"),
        ({"units": "furlong"}, "unknown length unit"),
    ],
)
def test_synthetic_bad_headers_are_refused(
    tmp_path: Path, kwargs: dict[str, str], reason: str
) -> None:
    path = _trc(tmp_path, **kwargs)
    with pytest.raises(MocapImportError, match=reason) as error:
        read_trc(path)
    assert error.value.path == path


def test_not_a_trc(tmp_path: Path) -> None:
    path = tmp_path / "notes.trc"
    path.write_text("hello\nworld\n")
    with pytest.raises(MocapImportError, match="not a TRC file"):
        read_recording(path)
