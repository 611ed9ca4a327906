"""Long CLIs report progress: vicon_import (recording seconds written), origami_report (runs)
and origami_synth (trials) draw a tqdm bar on stderr when stderr is a terminal, none when it
is not (a log file, a pipe) or with ``--no-progress``."""

from __future__ import annotations

import io
import re
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
from origami_sim.cli import report, synth
from vicon_replay.cli import import_mocap

OPTOTRAK = "mocap/pyomeca__ezc3d-testFiles/e40a8f8/Optotrak.c3d"  # 29 frames at 30 Hz


class Terminal(io.StringIO):
    """A stderr that says it is a terminal, as tqdm asks."""

    def isatty(self) -> bool:
        return True


def stderr_of(
    monkeypatch: pytest.MonkeyPatch, run: Callable[[], int], terminal: bool
) -> str:
    """What ``run`` wrote on stderr (a terminal or a file); it must exit 0."""
    stream = Terminal() if terminal else io.StringIO()
    monkeypatch.setattr(sys, "stderr", stream)
    assert run() == 0
    return stream.getvalue()


def final_bar(text: str, name: str) -> str:
    """The last state of ``name``'s bar (tqdm redraws it after carriage returns)."""
    frames = [f for f in re.split(r"[\r\n]", text) if f.startswith(f"{name}:")]
    assert frames, f"no {name} progress bar on stderr: {text!r}"
    return frames[-1]


def test_vicon_import_bar_counts_the_recording_written(
    external_data_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    source = external_data_dir / OPTOTRAK

    def run(name: str, *extra: str) -> Callable[[], int]:
        return lambda: import_mocap.main([str(source), "-o", str(tmp_path / name), *extra])

    bar = final_bar(stderr_of(monkeypatch, run("tty"), terminal=True), "vicon_import")
    assert "100%" in bar and re.search(r"0\.93/0\.93\d* rec s", bar)  # 28 frames at 30 Hz
    assert stderr_of(monkeypatch, run("file"), terminal=False) == ""
    assert stderr_of(monkeypatch, run("quiet", "--no-progress"), terminal=True) == ""


def test_origami_report_bar_counts_the_runs(monkeypatch: pytest.MonkeyPatch) -> None:
    args = ["--sets", "published-A1-rad", "published-A3-printed-rad", "--initial", "idealised",
            "cup-down", "--duration", "0.05"]
    bar = final_bar(stderr_of(monkeypatch, lambda: report.main(args), True), "origami_report")
    assert "100%" in bar and "2/2" in bar
    assert stderr_of(monkeypatch, lambda: report.main(args), terminal=False) == ""
    quiet = [*args, "--no-progress"]
    assert stderr_of(monkeypatch, lambda: report.main(quiet), terminal=True) == ""


def test_origami_synth_bar_counts_the_trials(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def run(name: str, *extra: str) -> Callable[[], int]:
        return lambda: synth.main(["--out", str(tmp_path / name), "--trials", "1",
                                   "--deployment-duration", "0.2", *extra])

    text = stderr_of(monkeypatch, run("tty"), terminal=True)
    bar = final_bar(text, "origami_synth")
    assert "100%" in bar and "2/2" in bar
    assert "cup_up_01" in text and "cup_down_01" in text  # the trial being written is named
    assert stderr_of(monkeypatch, run("file"), terminal=False) == ""
    assert stderr_of(monkeypatch, run("quiet", "--no-progress"), terminal=True) == ""
