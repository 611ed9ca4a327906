"""Motion-capture readers refuse with a reason (issue #16): ezc3d isolated, sizes checked first,
implausible coordinates reported.

The C3D files here are written with ezc3d itself (synthetic, two markers, seeded values) and
then corrupted at a named header word; the crash, memory and hang cases replace ezc3d's parser
in the (forked) child with one that crashes, allocates or hangs, which is what the corrupt
files of the fuzzing did inside ezc3d.
"""

from __future__ import annotations

import os
import signal
import struct
import time
from pathlib import Path

import ezc3d
import numpy as np
import pytest
from vicon_replay.cli import import_mocap
from vicon_replay.importers import MocapImportError, read_recording
from vicon_replay.importers import c3d as c3d_reader
from vicon_replay.importers.marker_recording import MAX_PLAUSIBLE_COORDINATE_M


def write_c3d(path: Path, positions_mm: np.ndarray, rate_hz: float = 100.0) -> Path:
    """A C3D of ``positions_mm`` (F, M, 3), labels m1..mM, POINT:UNITS mm (synthetic)."""
    frames, markers, _ = positions_mm.shape
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [rate_hz]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = tuple(f"m{i + 1}" for i in range(markers))
    c3d["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    points = np.ones((4, markers, frames))
    points[:3] = np.transpose(positions_mm, (2, 1, 0))
    c3d["data"]["points"] = points
    c3d.write(str(path))
    return path


@pytest.fixture
def small_c3d(tmp_path: Path) -> Path:
    rng = np.random.default_rng(16)
    return write_c3d(tmp_path / "small.c3d", 1000.0 + 100.0 * rng.standard_normal((10, 2, 3)))


def test_a_written_c3d_reads_back(small_c3d: Path) -> None:
    recording = read_recording(small_c3d)
    assert recording.n_frames == 10 and recording.labels == ("m1", "m2")
    assert recording.defects == []


def test_header_declaring_gigabytes_is_refused_before_ezc3d(small_c3d: Path) -> None:
    """Was 12.6 GB of memory inside ezc3d for a corrupt count."""
    data = bytearray(small_c3d.read_bytes())
    data[2:4] = struct.pack("<H", 65535)  # POINT count
    data[6:10] = struct.pack("<HH", 1, 65535)  # first, last frame
    small_c3d.write_bytes(bytes(data))
    with pytest.raises(MocapImportError, match="GiB in memory, above the limit") as caught:
        c3d_reader.check_header(small_c3d)
    assert "\n" not in str(caught.value)


@pytest.mark.parametrize(
    ("offset", "value", "reason"),
    [(1, 0x51, "no 512-byte header"), (0, 200, "outside the file")],
)
def test_corrupt_header_words_are_refused(small_c3d: Path, offset: int, value: int, reason: str) -> None:
    data = bytearray(small_c3d.read_bytes())
    data[offset] = value
    small_c3d.write_bytes(bytes(data))
    with pytest.raises(MocapImportError, match=reason):
        c3d_reader.read_c3d(small_c3d)


def _segfault(_path: str) -> None:
    os.kill(os.getpid(), signal.SIGSEGV)


def _abort(_path: str) -> None:
    os.abort()


def _allocate(_path: str) -> None:
    np.ones(2 * c3d_reader.MAX_C3D_ALLOCATION_BYTES // 8)


def _hang(_path: str) -> None:
    time.sleep(60)


@pytest.mark.parametrize(
    ("parser", "reason"),
    [(_segfault, "crashed: signal SIGSEGV"), (_abort, "crashed: signal SIGABRT"),
     (_allocate, "MemoryError")],
    ids=["SIGSEGV", "SIGABRT", "memory"],
)
def test_a_crash_inside_ezc3d_is_a_typed_error(
    small_c3d: Path, monkeypatch: pytest.MonkeyPatch, parser, reason: str
) -> None:
    """Was SIGSEGV / SIGABRT of vicon_import itself (importers/c3d.py:77)."""
    monkeypatch.setattr(c3d_reader.ezc3d, "c3d", parser)
    with pytest.raises(MocapImportError, match=reason):
        c3d_reader.read_c3d(small_c3d)


def test_a_hang_inside_ezc3d_is_a_typed_error(small_c3d: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(c3d_reader.ezc3d, "c3d", _hang)
    monkeypatch.setattr(c3d_reader, "C3D_PARSE_TIMEOUT_S", 0.5)
    with pytest.raises(MocapImportError, match="did not finish"):
        c3d_reader.read_c3d(small_c3d)


def test_a_fuzzed_c3d_that_keeps_ezc3d_busy_is_refused_in_seconds(
    external_data_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys
) -> None:
    """Was a hang: fuzz case 16000788 of vicon_import:c3d (benchmarks/fuzz.py, seed 16), a
    3964-byte mutation of ezc3d's FP_Type3.c3d, kept ezc3d's parser busy for more than 18
    minutes, and the parser outlived the killed tool. Now it is refused at the size-scaled limit
    (shortened here), in one line."""
    from random import Random

    from helpers.fuzz_targets import TARGETS

    target = TARGETS["vicon_import:c3d"]
    (seed,) = [p for p in target.seeds(tmp_path) if p.name == "FP_Type3.c3d"]
    case = target.make_case(seed, Random(16000788), tmp_path / "case")
    assert case.input.stat().st_size == 3964  # the same mutation as in the fuzz run
    monkeypatch.setattr(c3d_reader, "C3D_PARSE_TIMEOUT_S", 2.0)
    started = time.monotonic()
    assert import_mocap.main(target.argv(case)) == 1
    assert time.monotonic() - started < 15.0
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "ezc3d did not finish within 2 s (a corrupt file?)" in line


def test_the_tool_survives_a_crash(small_c3d: Path, tmp_path: Path, monkeypatch, capsys) -> None:
    monkeypatch.setattr(c3d_reader.ezc3d, "c3d", _segfault)
    assert import_mocap.main([str(small_c3d), "-o", str(tmp_path / "bag")]) == 1
    assert "SIGSEGV" in capsys.readouterr().err


def test_far_coordinates_are_a_defect_not_data(tmp_path: Path, capsys) -> None:
    """Was exit 0 with a coordinate of 1.4e31 m and 'defects: none'."""
    positions = np.full((10, 2, 3), 1000.0)
    positions[4, 1] = [1.4e34, 0.0, 0.0]  # mm
    path = write_c3d(tmp_path / "far.c3d", positions)
    recording = read_recording(path)
    assert np.all(np.isnan(recording.positions[4, 1]))
    assert np.isfinite(recording.positions).sum() == (10 * 2 - 1) * 3
    (defect,) = [d for d in recording.defects if "beyond" in d]
    assert f"{MAX_PLAUSIBLE_COORDINATE_M:g} m" in defect and "1.4e+31 m" in defect
    code = import_mocap.main([str(path), "-o", str(tmp_path / "bag")])
    out = capsys.readouterr().out
    assert "defects:  none" not in out and "beyond 100 m" in out
    assert import_mocap.main([str(path), "-o", str(tmp_path / "strict"), "--strict"]) == 1
    assert code == 0


def test_far_coordinates_in_a_nexus_csv(tmp_path: Path) -> None:
    text = (
        "Trajectories\n100\n,,s:a,,,s:b,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n,,mm,mm,mm,mm,mm,mm\n"
        "1,0,1,2,3,4,5,6\n2,0,1,2,3,4,5,1e35\n"
    )
    path = tmp_path / "far.csv"
    path.write_text(text)
    recording = read_recording(path)
    assert np.all(np.isnan(recording.positions[1, 1]))
    assert any("beyond 100 m" in d for d in recording.defects)
