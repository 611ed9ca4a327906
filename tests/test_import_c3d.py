"""C3D import (ezc3d) of the real files in ../shared/external-data/mocap, checked against SOURCES.md."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from vicon_replay.importers import MocapImportError, read_recording
from vicon_replay.importers.c3d import read_c3d

EZC3D = "mocap/pyomeca__ezc3d-testFiles/e40a8f8"
PYCGM = "mocap/cadop__pyCGM/1750a62/SampleData"
OPENSIM = "mocap/opensim-org__opensim-core/0435b08/OpenSim"

# file, markers kept, frames, rate (Hz), first frame number, missing marker-frames (SOURCES.md 2a-2d)
CASES = [
    (f"{EZC3D}/Vicon.c3d", 51, 580, 100.0, 1, 305),
    (f"{EZC3D}/Optotrak.c3d", 54, 29, 30.0, 1, 59),
    (f"{EZC3D}/read_NOTworking2.c3d", 23, 670, 25.0, 1, 0),  # DEC (VAX) integer data
    (f"{EZC3D}/FP_Type3.c3d", 34, 2, 250.0, 1166, 0),  # frames numbered 1166-1167
    (f"{EZC3D}/BTS.c3d", 22, 675, 100.0, 1, 7661),
    (f"{PYCGM}/ROM/Sample_Static.c3d", 141 - 26, 275, 100.0, 1, 0),  # 26 ANGLES left out
    (f"{OPENSIM}/Tests/shared/walking5.c3d", 40, 1103, 250.0, 1, 20082),
]


@pytest.mark.parametrize(("name", "markers", "frames", "rate", "first", "missing"), CASES)
def test_real_c3d_matches_sources(
    external_data_dir: Path,
    name: str,
    markers: int,
    frames: int,
    rate: float,
    first: int,
    missing: int,
) -> None:
    recording = read_recording(external_data_dir / name)
    assert recording.format == "c3d"
    assert recording.n_markers == markers
    assert recording.n_frames == frames
    assert recording.rate_hz == rate
    assert recording.first_frame == first
    assert np.array_equal(recording.frames, np.arange(first, first + frames))
    assert recording.missing_samples == missing
    seen = recording.positions[recording.visible]
    assert np.all(np.isfinite(seen))
    assert not np.any(np.all(seen == 0.0, axis=1)), "a missing sample became (0, 0, 0)"
    assert np.all(np.abs(seen) < 20.0), "positions must be metres inside a capture volume"


def test_vicon_reference_values_in_metres(external_data_dir: Path) -> None:
    """ezc3d's own test values for Vicon.c3d (mm), seen through the mm -> m conversion."""
    recording = read_c3d(external_data_dir / EZC3D / "Vicon.c3d")
    assert recording.positions[0, 0, 0] == pytest.approx(44.16278839111328e-3, rel=1e-12)
    assert int(np.isnan(recording.positions).sum()) == 915
    # ezc3d's nanmean is over homogeneous (x, y, z, 1) columns in mm, the 1 kept for gaps too.
    mm = recording.positions * 1e3
    samples = mm.shape[0] * mm.shape[1]
    homogeneous_mean = (np.nansum(mm) + samples) / (np.count_nonzero(np.isfinite(mm)) + samples)
    assert homogeneous_mean == pytest.approx(362.2979849093196, rel=1e-12)
    assert recording.units.startswith("mm")
    assert recording.up_axis == "+Z"
    assert recording.subjects == ("boite", "Daphnee")
    assert sum(label.startswith("boite:") for label in recording.labels) == 8
    assert sum(label.startswith("Daphnee:") for label in recording.labels) == 43


def test_model_outputs_are_not_markers(external_data_dir: Path) -> None:
    """Movement_trial.c3d: 239 points, of which 80 are angles/forces/moments/powers (not m)."""
    recording = read_c3d(external_data_dir / PYCGM / "Test_Files" / "Movement_trial.c3d")
    assert recording.n_markers == 239 - 80
    assert recording.first_frame == 695 and recording.frames[-1] == 1017
    assert recording.rate_hz == 120.0
    assert not any(
        label.endswith(("Angles", "Force", "Moment", "Power")) for label in recording.labels
    )
    assert "CentreOfMass" in recording.labels  # a modelled marker, in mm, is a position
    assert 0 < recording.missing_samples <= 2735  # SOURCES: 2735 point-frames over all 239
    assert any("80 model-output points" in note for note in recording.notes)
    com = recording.positions[0, recording.index("CentreOfMass")]
    assert com == pytest.approx(np.array([1046.47, 223.332, 1743.44]) * 1e-3, abs=1e-5)


def test_labels_with_spaces_and_y_up(external_data_dir: Path) -> None:
    """BTS.c3d: labels with spaces are kept; its Y_SCREEN +Y rotates onto +Z on request."""
    recording = read_c3d(external_data_dir / EZC3D / "BTS.c3d")
    assert "r should" in recording.labels and "l should" in recording.labels
    assert recording.up_axis == "+Y"
    z_up = recording.rotated_to_z_up()
    assert z_up.up_axis == "+Z"
    np.testing.assert_array_equal(z_up.positions[..., 2], recording.positions[..., 1])
    np.testing.assert_array_equal(z_up.positions[..., 1], -recording.positions[..., 2])
    np.testing.assert_array_equal(z_up.visible, recording.visible)


def test_rotation_only_file_is_refused(external_data_dir: Path) -> None:
    path = external_data_dir / EZC3D / "C3DRotationExample.c3d"
    with pytest.raises(MocapImportError, match="no 3-D points") as error:
        read_recording(path)
    assert error.value.path == path
    assert "ROTATION" in str(error.value) and "C3DRotationExample.c3d" in str(error.value)


def test_not_a_c3d_is_refused(tmp_path: Path) -> None:
    bogus = tmp_path / "bogus.c3d"
    bogus.write_bytes(b"\x02\x50" + bytes(range(256)) * 4)
    with pytest.raises(MocapImportError, match=r"bogus\.c3d: not a readable C3D file"):
        read_recording(bogus)
    with pytest.raises(MocapImportError, match="no such file"):
        read_recording(tmp_path / "absent.c3d")
    other = tmp_path / "trial.xyz"
    other.write_text("hello")
    with pytest.raises(MocapImportError, match="unsupported format"):
        read_recording(other)


def test_truncated_copy_is_reported(external_data_dir: Path, tmp_path: Path) -> None:
    """A copy of Vicon.c3d cut at 200 kB (made here): ezc3d reads what is there, silently."""
    cut = tmp_path / "cut.c3d"
    cut.write_bytes((external_data_dir / EZC3D / "Vicon.c3d").read_bytes()[:200_000])
    recording = read_c3d(cut)
    assert 0 < recording.n_frames < 580
    assert (
        f"truncated: TRIAL declares frames 1..580 (580), the file holds {recording.n_frames}"
        in (recording.defects)
    )
    full = read_c3d(external_data_dir / EZC3D / "Vicon.c3d")
    np.testing.assert_array_equal(recording.positions, full.positions[: recording.n_frames])
