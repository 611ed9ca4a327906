"""The bag writer, the repair and the .rrd reader without ROS: a writer killed (``os._exit``, as
SIGKILL leaves it) keeps every flushed chunk, ``vicon_bag_check --repair`` rebuilds it; a write
past a file-size limit is one typed error and a bag that reads back; a cut ``.rrd`` gives its
complete frames with a warning. Data: SYNTHETIC hinge states (zeros, 10 ms apart)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from origami_msgs_py.bag import read_samples
from origami_msgs_py.bagio import BagError
from origami_msgs_py.bagio.reindex import reindex_bag, scan_mcap

WRITER = """
import os, sys
import numpy as np
from origami_msgs_py import contract
from origami_msgs_py.bag import ContractBagWriter
from origami_msgs_py.output_files import OutputError
from origami_msgs_py.samples import HingeStates
w = ContractBagWriter(sys.argv[1], flush_period_s=None)
w.__enter__()
try:
    for i in range(int(sys.argv[2])):
        w.write(HingeStates(i * 10_000_000, np.zeros(len(contract.HINGE_STATES))),
                topic=contract.MEASURED_HINGE_STATES.name)
        if i % 100 == 99:
            w.flush()
except OutputError as e:
    print(e)
    w.close() if sys.argv[3] == "close" else None
    sys.exit(1)
if sys.argv[3] == "kill":
    os._exit(9)  # no close: what a SIGKILL leaves
w.close()
"""


def write(bag: Path, count: int, end: str, fsize: int | None = None):
    prefix = ["prlimit", f"--fsize={fsize}"] if fsize else []
    return subprocess.run(
        [*prefix, sys.executable, "-c", WRITER, str(bag), str(count), end],
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_a_killed_writer_keeps_its_flushed_chunks_and_repair_rebuilds_them(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    assert write(bag, 450, "kill").returncode == 9
    with pytest.raises(BagError):
        sum(1 for _ in read_samples(bag))
    assert (bag / "metadata.yaml").is_file()  # written at start, refreshed on every flush
    found = scan_mcap(bag / "bag.mcap")
    assert found.chunks == 4 and len(found.messages) == 400 and found.lost_bytes == 0
    result = subprocess.run(
        [sys.executable, "-m", "vicon_replay.cli.bag_check", "--repair", str(bag)],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr
    assert "repaired, 400 messages on 1 topics from 4 complete chunks; lost nothing" in (
        result.stdout.splitlines()[0]
    )
    stamps = [stamp for _, stamp, _ in read_samples(bag)]
    assert stamps == [i * 10_000_000 for i in range(400)]
    assert reindex_bag(bag).line().endswith("complete, nothing to repair")


def test_a_cut_chunk_is_reported_as_lost_and_the_rest_recovered(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    assert write(bag, 400, "kill").returncode == 9
    mcap = bag / "bag.mcap"
    size = mcap.stat().st_size
    with mcap.open("r+b") as stream:
        stream.truncate(size - 100)  # the last chunk's message indexes cut short
    report = reindex_bag(bag)
    assert report.messages == 400 and report.lost_bytes > 0  # the chunk itself is whole
    assert "lost" in report.line() and "bag.damaged" in report.line()
    assert len(list(read_samples(bag))) == 400
    with (bag.with_name("bag.damaged") / "bag.mcap").open("rb") as stream:
        head = stream.read(size - 5000)  # now into the last chunk: it is lost, the rest kept
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / "cut.mcap").write_bytes(head)
    report = reindex_bag(cut)
    assert report.messages == 300 and report.lost_bytes > 0


def test_a_file_size_limit_is_one_error_and_the_bag_reads_back(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    result = write(bag, 5000, "close", fsize=60_000)
    assert result.returncode == 1, result.stderr
    assert "Traceback" not in result.stderr
    assert "file size limit reached" in result.stdout.strip().splitlines()[0]
    try:
        stamps = [stamp for _, stamp, _ in read_samples(bag)]
    except BagError:  # the footer did not fit either: the repair finishes it
        reindex_bag(bag)
        stamps = [stamp for _, stamp, _ in read_samples(bag)]
    assert 0 < len(stamps) < 5000
    assert stamps == [i * 10_000_000 for i in range(len(stamps))]


def test_read_rrd_returns_the_complete_frames_of_a_cut_file(tmp_path: Path) -> None:
    import numpy as np
    from origami_sim.compare.rerun_log import RerunLog
    from origami_sim.compare.rrd_read import TruncatedRrdWarning, read_rrd

    path = tmp_path / "c.rrd"
    log = RerunLog(path, chunk_rows=10)
    for i in range(200):
        log.residuals(i * 10_000_000, ("fold_4_3/theta1",), np.array([0.001 * i]))
    log.close()
    whole = read_rrd(path)
    assert len(whole.scalars("/residuals/fold_4_3/theta1")[0]) == 200
    data = path.read_bytes()
    cut = tmp_path / "cut.rrd"
    cut.write_bytes(data[:-100])  # the footer and its end frame cut short
    with pytest.warns(TruncatedRrdWarning, match="truncated"):
        contents = read_rrd(cut)
    times, values = contents.scalars("/residuals/fold_4_3/theta1")
    assert 0 < len(times) <= 200 and contents.lost_bytes > 0
    np.testing.assert_allclose(values, 0.001 * times / 10_000_000 * 180 / np.pi, rtol=1e-9)
