"""The one output policy (origami_msgs_py.output_files) and every tool under it: an existing
output is never replaced without --force / overwrite:=true, a symlink or a device node never,
temporary files have unique names beside the target, and a full disk (``prlimit --fsize``) or an
unwritable folder is one line on stderr and a non-zero exit, with no traceback.

Unwritable folders: mode 0555, and immutable (``chattr +i``) when the tests run as root, who
ignores modes. Inputs are SYNTHETIC (tests/test_fit_tool.py, seed 404) or the shipped synthetic
bags."""

from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest
from origami_msgs_py.output_files import (
    OutputError,
    OutputExistsError,
    check_replaceable,
    replacing,
    write_text,
)
from origami_sim.compare.summary import write_json
from origami_twin.graph import claim_domain, isolated_env
from test_fit_tool import write_synthetic_csv

REPO = Path(__file__).resolve().parents[1]
SHIPPED_BAG = REPO / "bags" / "cup_up_01"
UNWRITABLE = ("permission denied", "operation not permitted")


# -- the policy ------------------------------------------------------------------------------


def test_an_existing_file_is_replaced_only_with_overwrite(tmp_path: Path) -> None:
    target = tmp_path / "summary.json"
    write_text(target, "first")
    with pytest.raises(OutputExistsError, match=r"summary\.json: exists; pass --force"):
        write_text(target, "second")
    assert target.read_text() == "first"
    write_text(target, "second", overwrite=True)
    assert target.read_text() == "second"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json"]  # no temporary left


def test_symlinks_fifos_and_folders_are_never_replaced(tmp_path: Path) -> None:
    victim = tmp_path / "victim.txt"
    victim.write_text("keep")
    link = tmp_path / "summary.json"
    link.symlink_to(victim)
    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    (tmp_path / "folder.json").mkdir()
    for path in (link, fifo, tmp_path / "folder.json"):
        with pytest.raises(OutputExistsError, match="refusing to replace"):
            write_json(path, {"a": 1}, overwrite=True)
    assert link.is_symlink() and victim.read_text() == "keep"
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_a_planted_fixed_temporary_name_is_not_followed(tmp_path: Path) -> None:
    """The old writer wrote ``<path>.tmp`` and renamed it: a symlink planted there was
    followed. Temporary names are now random and created with O_EXCL."""
    victim = tmp_path / "victim.txt"
    victim.write_text("keep")
    (tmp_path / "summary.json.tmp").symlink_to(victim)
    write_json(tmp_path / "summary.json", {"metrics": {}})
    assert victim.read_text() == "keep"
    written = json.loads((tmp_path / "summary.json").read_text())
    assert written["metrics"] == {} and "provenance" in written
    names = set()
    for _ in range(3):
        with replacing(tmp_path / "x.json", overwrite=True) as tmp:
            assert tmp.parent == tmp_path and tmp.name.startswith(".x.json.")
            names.add(tmp.name)
    assert len(names) == 3


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path: Path) -> None:
    target = tmp_path / "out.json"
    write_text(target, "old")
    with pytest.raises(RuntimeError), replacing(target, overwrite=True) as tmp:
        tmp.write_text("half")
        raise RuntimeError("the writer failed")
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]


def test_a_file_size_limit_is_one_typed_line(tmp_path: Path) -> None:
    code = (
        "from origami_msgs_py.output_files import write_text, OutputError\n"
        "try:\n"
        f"    write_text({str(tmp_path / 'big.txt')!r}, 'x' * 100000)\n"
        "except OutputError as e:\n"
        "    print(e)\n"
    )
    result = run(["prlimit", "--fsize=1000", sys.executable, "-c", code])
    assert result.stdout.strip().endswith("big.txt: cannot write (file size limit reached)")
    assert list(tmp_path.iterdir()) == []


def test_check_replaceable_names_the_path_and_the_way_out(tmp_path: Path) -> None:
    check_replaceable(tmp_path / "new", overwrite=False)
    (tmp_path / "bag").mkdir()
    with pytest.raises(OutputError, match=r"bag: exists; pass --force \(overwrite:=true\)"):
        check_replaceable(tmp_path / "bag", overwrite=False, directory=True)
    check_replaceable(tmp_path / "bag", overwrite=True, directory=True)


# -- every tool --------------------------------------------------------------------------------


def run(args: list[str], env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=300, env=env)


def lock(folder: Path, locked: bool) -> None:
    """Make ``folder`` unwritable (or writable again), for root too."""
    if locked:
        folder.chmod(0o555)
    if os.geteuid() == 0:
        flag = "+i" if locked else "-i"
        failed = subprocess.run(["chattr", flag, str(folder)], capture_output=True).returncode
        if failed and locked:
            pytest.skip("running as root and chattr +i is not available here")
    if not locked:
        folder.chmod(0o755)


@pytest.fixture
def world(tmp_path: Path) -> Iterator[Path]:
    """Inputs (a hinge CSV, a trial folder) and ``locked/``, a folder no one may write."""
    base = Path(tempfile.mkdtemp(prefix="output-policy-", dir="/tmp"))
    (base / "home").mkdir()
    write_synthetic_csv(base / "hinge.csv")
    (base / "locked").mkdir()
    (base / "trials").mkdir()
    shutil.copytree(SHIPPED_BAG, base / "trials" / SHIPPED_BAG.name)
    lock(base / "locked", True)
    try:
        yield base
    finally:
        lock(base / "locked", False)
        shutil.rmtree(base, ignore_errors=True)


def tool_env(base: Path, domain: int) -> dict[str, str]:
    env = isolated_env(domain)
    env.update(HOME=str(base / "home"), ROS_LOG_DIR=str(base / "home" / "ros"))
    return env


def commands(base: Path, out: Path, domain: int) -> dict[str, list[str]]:
    """Each tool writing into ``out`` (cheap options; ROS tools on ``domain``)."""
    py = [sys.executable, "-m"]
    return {
        "origami_batch": [*py, "origami_sim.cli.batch", "--preset", "cup_down", "--duration",
                          "0.02", "--no-progress", "--out", out / "run"],
        "hinge_fit": [*py, "origami_sim.cli.fit", base / "hinge.csv", "--no-plots", "--out", out],
        "origami_report": [*py, "origami_sim.cli.report", "--initial", "idealised",
                           "--duration", "0.02", "--json", out / "rows.json"],
        "origami_synth": [*py, "origami_sim.cli.synth", "--trial", "cup_up_01", "--out", out],
        "origami_campaign": [*py, "origami_twin.campaign", base / "trials", "--json",
                             out / "campaign.json"],
        "vicon_replay": [*py, "vicon_replay.nodes.replay_node", "--ros-args", "-p",
                         f"bag:={SHIPPED_BAG}", "-p", "rate:=20.0", "-p",
                         f"summary_file:={out / 'replay.json'}"],
        "comparator": [*py, "origami_sim.nodes.comparator_node", "--ros-args", "-p",
                       f"output_dir:={out}"],
        "demo": [*py, "origami_twin.demo", "--bag", SHIPPED_BAG, "--out", out, "--domain-id",
                 domain],
    }


# The first output each command writes (made to exist for the "refused" case).
FIRST_OUTPUT = {
    "origami_batch": "run.csv",
    "hinge_fit": "fitted-hinge.yaml",
    "origami_report": "rows.json",
    "origami_synth": "cup_up_01",
    "origami_campaign": "campaign.json",
    "vicon_replay": "replay.json",
    "comparator": "comparison.rrd",  # the bag absent: the old comparator replaced this silently
    "demo": "summary.json",
}
TOOLS = sorted(FIRST_OUTPUT)


def one_line_error(result: subprocess.CompletedProcess[str], *expected: str) -> str:
    assert result.returncode != 0, result.stdout + result.stderr
    assert "Traceback" not in result.stderr + result.stdout, result.stderr
    lines = [line for line in result.stderr.splitlines() if ": error: " in line]
    assert len(lines) == 1, result.stderr
    for text in expected:
        assert text in lines[0], lines[0]
    return lines[0]


@pytest.mark.parametrize("tool", TOOLS)
def test_an_unwritable_folder_is_one_line_and_a_non_zero_exit(world: Path, tool: str) -> None:
    out = world / "locked" / "out"
    with claim_domain() as domain:
        result = run(commands(world, out, domain)[tool], env=tool_env(world, domain))
    line = one_line_error(result, str(world / "locked"))
    assert any(reason in line for reason in UNWRITABLE), line
    assert not out.exists()


@pytest.mark.parametrize("tool", TOOLS)
def test_an_existing_output_is_never_replaced_without_force(world: Path, tool: str) -> None:
    out = world / "out"
    out.mkdir()
    existing = out / FIRST_OUTPUT[tool]
    if tool == "origami_synth":
        existing.mkdir()
        (existing / "mine.txt").write_text("keep")
    else:
        existing.write_text("keep")
    with claim_domain() as domain:
        result = run(commands(world, out, domain)[tool], env=tool_env(world, domain))
    one_line_error(result, str(existing))
    if tool == "origami_synth":
        assert (existing / "mine.txt").read_text() == "keep"
    else:
        assert existing.read_text() == "keep"


FSIZE_TOOLS = ["origami_batch", "hinge_fit", "origami_synth", "vicon_replay", "comparator"]


@pytest.mark.parametrize("tool", FSIZE_TOOLS)
def test_a_full_disk_is_one_line_and_a_non_zero_exit(world: Path, tool: str) -> None:
    """``prlimit --fsize`` on the tool: every write past 200 bytes fails with EFBIG."""
    out = world / "out"
    with claim_domain() as domain:
        command = ["prlimit", "--fsize=200", *commands(world, out, domain)[tool]]
        result = run(command, env=tool_env(world, domain))
    one_line_error(result, "file size limit reached")
