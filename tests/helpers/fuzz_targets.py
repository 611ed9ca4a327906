"""Fuzz targets of the reader surface, shared by ``tests/test_fuzz_readers.py`` and
``benchmarks/fuzz.py``: seed files, seeded mutations, one case through the tool's own ``main``,
and the verdict on its outcome.

Outcomes of one case:

* ``ok``: exit 0 and the oracle of the target agrees with the result;
* ``refused``: non-zero exit with a one-line reason that says more than the file's name;
* ``empty_reason``: non-zero exit without such a reason;
* ``traceback``: an exception other than ``SystemExit`` left ``main``;
* ``silent``: exit 0 but the oracle finds the result wrong (a short read reported as complete,
  a coordinate beyond 100 m written, a non-finite output or coefficient);
* ``crash`` / ``hang`` (only when run in a child, :mod:`benchmarks.fuzz`): killed by a signal,
  or past the time limit.

Synthetic seed files are written here (labelled ``SYNTHETIC`` where the format has comments).
"""

from __future__ import annotations

import contextlib
import io
import math
import re
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from random import Random
from typing import Any

import numpy as np
import yaml

REPO = Path(__file__).resolve().parents[2]
SHIPPED_BAG = REPO / "bags" / "cup_down_01"
OUTCOMES = ("ok", "refused", "empty_reason", "traceback", "silent", "crash", "hang")
EXTREMES_TEXT = ("nan", "inf", "-inf", "1e31", "-1e308", "1e999", "0", "-1", "", "x", "\xff")
EXTREMES_INT = (0, 1, 2**31 - 1, 2**32 - 1, 2**62, 2**63 - 1, 2**64 - 1)


def mutate(data: bytes, rng: Random, *, text: bool) -> bytes:
    """One seeded mutation of ``data``: byte flips, an extreme word, a cut, a span deleted or
    doubled, or (``text``) a number replaced by an extreme spelling or a non-UTF-8 byte."""
    if not data:
        return bytes([rng.randrange(256)])
    kinds = ["flip", "word", "truncate", "splice"] + (["token", "token", "line"] if text else [])
    kind = rng.choice(kinds)
    out = bytearray(data)
    if kind == "flip":
        for _ in range(rng.randint(1, 8)):
            out[rng.randrange(len(out))] ^= rng.randint(1, 255)
    elif kind == "word":
        width = rng.choice((2, 4, 8))
        at = rng.randrange(max(1, len(out) - width))
        value = rng.choice(EXTREMES_INT) % (1 << (8 * width))
        out[at : at + width] = value.to_bytes(width, "little")
    elif kind == "truncate":
        del out[rng.randrange(len(out)) :]
    elif kind == "splice":
        a = rng.randrange(len(out))
        b = min(len(out), a + rng.randint(1, 4096))
        if rng.random() < 0.5:
            del out[a:b]
        else:
            out[a:a] = out[a:b]
    elif kind == "token":
        numbers = list(re.finditer(rb"-?\d+(\.\d+)?(e-?\d+)?", bytes(out)))
        if numbers:
            match = rng.choice(numbers)
            value = rng.choice(EXTREMES_TEXT).encode("latin-1")
            out[match.start() : match.end()] = value
    else:  # line: drop, double or break one line
        lines = bytes(out).split(b"\n")
        i = rng.randrange(len(lines))
        choice = rng.randrange(3)
        if choice == 0:
            del lines[i]
        elif choice == 1:
            lines.insert(i, lines[i])
        else:
            lines[i] = lines[i][: len(lines[i]) // 2] + b"\xe9\x00,"
        out = bytearray(b"\n".join(lines))
    return bytes(out)


@dataclass
class Case:
    """One mutated input: the path handed to the tool, and where it may write."""

    input: Path
    workdir: Path


@dataclass(frozen=True)
class Target:
    """A reader reached through a tool's ``main``.

    Attributes:
        name: ``tool:input kind``.
        make_case: (seed, mutated bytes' random source, work directory) -> the case.
        argv: The case -> arguments of ``main``.
        main: The tool's console entry.
        oracle: (case, stdout) -> why an exit-0 result is wrong, or ``None`` when it is right.
        seeds: Work directory -> seed files (or directories), written or found.
    """

    name: str
    seeds: Callable[[Path], list[Path]]
    make_case: Callable[[Path, Random, Path], Case]
    argv: Callable[[Case], list[str]]
    main: Callable[[list[str]], int]
    oracle: Callable[[Case, str], str | None]


def _mutated_file(seed: Path, rng: Random, workdir: Path, text: bool) -> Case:
    workdir.mkdir(parents=True, exist_ok=True)
    target = workdir / seed.name
    target.write_bytes(mutate(seed.read_bytes(), rng, text=text))
    return Case(target, workdir)


def _mutated_bag(seed: Path, rng: Random, workdir: Path) -> Case:
    """A copy of a bag (directory or file) with one of its files mutated."""
    workdir.mkdir(parents=True, exist_ok=True)
    if seed.is_file():
        return _mutated_file(seed, rng, workdir, text=False)
    bag = workdir / seed.name
    shutil.copytree(seed, bag)
    files = sorted(p for p in bag.iterdir() if p.is_file() and p.name != "truth.yaml")
    victim = rng.choice(files)
    text = victim.suffix == ".yaml"
    victim.write_bytes(mutate(victim.read_bytes(), rng, text=text))
    return Case(bag, workdir)


def unmutated_case(seed: Path, workdir: Path) -> Case:
    """A copy of the seed itself (to warm a process up, or to check that a seed reads)."""
    workdir.mkdir(parents=True, exist_ok=True)
    target = workdir / seed.name
    (shutil.copytree if seed.is_dir() else shutil.copy)(seed, target)
    return Case(target, workdir)


def run_case(target: Target, case: Case) -> tuple[str, str]:
    """Run one case in this process: (outcome, the reason or exception line)."""
    stdout, stderr = io.StringIO(), io.StringIO()
    try:
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            try:
                code = target.main(target.argv(case))
            except SystemExit as exit_:
                code = exit_.code if isinstance(exit_.code, int) else 1
    except Exception as exc:  # the finding this harness exists for
        return "traceback", f"{type(exc).__name__}: {exc}"[:300]
    return verdict(target, case, code, stdout.getvalue(), stderr.getvalue())


def verdict(target: Target, case: Case, code: int, out: str, err: str) -> tuple[str, str]:
    """Outcome of a finished case (see the module docstring)."""
    if code == 0:
        wrong = target.oracle(case, out)
        return ("silent", wrong) if wrong else ("ok", "")
    lines = [line for line in (err + "\n" + out).splitlines() if line.strip()]
    reasons = [line for line in lines if re.search(r"error|refused|defect|INCONSISTENT|inconsistent", line)]
    reason = (reasons or lines or [""])[-1]
    bare = reason.replace(str(case.input), "").replace(str(case.workdir), "")
    bare = re.sub(r"\b(error|refused|vicon_\w+|origami_\w+|hinge_fit|verdict)\b", "", bare)
    if len(re.findall(r"[A-Za-z]{3,}", bare)) < 1:
        return "empty_reason", reason
    return "refused", reason


# Seeds ------------------------------------------------------------------------------------


def external(relative: str) -> Path | None:
    """A third-party data folder (``$ORIGAMI_EXTERNAL_DATA``), or ``None`` when absent."""
    import os

    root = Path(os.environ.get("ORIGAMI_EXTERNAL_DATA", REPO.parent / "shared" / "external-data"))
    path = root / relative
    return path if path.exists() else None


def external_bags(max_bytes: int = 3 * 2**20) -> list[Path]:
    """Small third-party bags: directories with ``metadata.yaml`` and single storage files."""
    root = external("rosbag2")
    if root is None:
        return []
    units: list[Path] = []
    for meta in sorted(root.rglob("metadata.yaml")):
        if sum(p.stat().st_size for p in meta.parent.iterdir() if p.is_file()) <= max_bytes:
            units.append(meta.parent)
    for suffix in ("*.mcap", "*.db3", "*.bag"):
        for path in sorted(root.rglob(suffix)):
            if not (path.parent / "metadata.yaml").exists() and path.stat().st_size <= max_bytes:
                units.append(path)
    return units


def shipped_bag_head(workdir: Path, seconds: float = 0.5) -> Path:
    """The first ``seconds`` of the shipped bag ``cup_down_01`` (SYNTHETIC, see bags/README.md),
    rewritten with rosbags (mcap, metadata v9, same topics, types and QoS): a cheaper seed."""
    from origami_msgs_py.bagio import Bag
    from origami_msgs_py.convert import typestore
    from rosbags.rosbag2 import StoragePlugin, Writer

    target = workdir / "cup_down_01_head"
    if target.exists():
        return target
    with Bag(SHIPPED_BAG) as bag, Writer(target, version=9, storage_plugin=StoragePlugin.MCAP) as out:
        span = bag.time_range
        assert span is not None
        connections = {
            name: out.add_connection(name, info.msgtype, typestore=typestore(),
                                     offered_qos_profiles=list(info.offered_qos))
            for name, info in bag.topics.items()
        }
        for message in bag.messages(stop_ns=span[0] + int(seconds * 1e9)):
            out.write(connections[message.topic], message.stamp_ns, message.data)
    return target


def synthetic_c3d(workdir: Path) -> Path:
    """A SYNTHETIC C3D (ezc3d-written): 2 markers, 20 frames at 100 Hz, seed 16, mm."""
    import ezc3d

    path = workdir / "synthetic.c3d"
    if not path.exists():
        rng = np.random.default_rng(16)
        c3d = ezc3d.c3d()
        c3d["parameters"]["POINT"]["RATE"]["value"] = [100.0]
        c3d["parameters"]["POINT"]["LABELS"]["value"] = ("origami:P1_1", "origami:P1_2")
        c3d["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
        points = np.ones((4, 2, 20))
        points[:3] = 1000.0 + 50.0 * rng.standard_normal((3, 2, 20))
        c3d["data"]["points"] = points
        c3d.write(str(path))
    return path


SYNTHETIC_CSV = (
    "Trajectories\n100\n,,origami:P1_1,,,origami:P1_2,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n"
    ",,mm,mm,mm,mm,mm,mm\n"
    + "".join(f"{i},0,{100 + i},{200 - i},{300 + 2 * i},{400 + i},{500},{600 - i}\n" for i in range(1, 21))
)
SYNTHETIC_TRC = (
    "PathFileType\t4\t(X/Y/Z)\tsynthetic.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
    "100\t100\t20\t2\tmm\t100\t1\t20\n"
    "Frame#\tTime\tm1\t\t\tm2\t\t\n"
    "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
    + "".join(
        f"{i}\t{(i - 1) / 100:.2f}\t{100 + i}\t{200}\t{300 - i}\t{400}\t{500 + i}\t{600}\n"
        for i in range(1, 21)
    )
)


def _text_seed(workdir: Path, name: str, text: str) -> Path:
    path = workdir / name
    if not path.exists():
        path.write_text(text)
    return path


def synthetic_hinge_csv(workdir: Path) -> Path:
    """A SYNTHETIC hinge CSV: theta1 (deg) against M01 (N*mm), both fold senses, 60 rows, seed
    404 (the law of ``tests/test_fit_tool.py``)."""
    rng = np.random.default_rng(404)
    theta = np.concatenate([np.linspace(1.0, 179.0, 45), np.linspace(-40.0, -0.5, 15)])
    moment = np.where(theta >= 0, -1e-2 * theta - 1e-5 * theta**2 - 3.0 / (theta + 1e-3),
                      -2.0 * theta + 0.01 * theta**2) + rng.normal(0.0, 0.3, theta.size)
    rows = "".join(f"{t:.4f},{m:.6f}\n" for t, m in zip(theta, moment, strict=True))
    return _text_seed(workdir, "hinge.csv", "# SYNTHETIC (seed 404)\ntheta1 [deg],M01 [N*mm]\n" + rows)


# Oracles ----------------------------------------------------------------------------------


def bag_oracle(case: Case, out: str) -> str | None:
    """``--deep`` exit 0: every listed topic was read as often as the storage index says."""
    for line in out.splitlines():
        numbers = re.search(r"stored\s+(\d+).*read\s+(\d+)", line)
        if numbers and numbers[1] != numbers[2]:
            return f"exit 0 with a short read: {line.strip()}"
    return None


def imported_oracle(case: Case, out: str) -> str | None:
    """Exit 0 of ``vicon_import``: the written bag's coordinates are finite and within 100 m."""
    from origami_msgs_py.bagio import Bag
    from origami_msgs_py.convert import deserialize
    from vicon_replay.importers.marker_recording import MAX_PLAUSIBLE_COORDINATE_M

    with Bag(case.workdir / "out") as bag:
        for message in bag.messages():
            msg = deserialize(message.data, bag.topics[message.topic].msgtype)
            points = [m.pose.position for m in getattr(msg, "markers", [])]
            if hasattr(msg, "transform"):
                points.append(msg.transform.translation)
            for p in points:
                xyz = np.array([p.x, p.y, p.z])
                if not np.all(np.isfinite(xyz)) or np.max(np.abs(xyz)) > MAX_PLAUSIBLE_COORDINATE_M:
                    return f"exit 0 having written {xyz} m on {message.topic}"
    return None


def fit_oracle(case: Case, out: str) -> str | None:
    """Exit 0 of ``hinge_fit``: the coefficient file loads and its coefficients are finite."""
    from origami_sim.hinges.loader import load_hinge_file

    files = sorted((case.workdir / "fit").glob("*.yaml"))
    if not files:
        return "exit 0 without a coefficient file"
    for path in files:
        if _non_finite(yaml.safe_load(path.read_text())):  # numbers only: text may say "nan"
            return f"exit 0 with a non-finite coefficient in {path.name}"
        load_hinge_file(path)
    return None


def _non_finite(node: Any) -> bool:
    """Some number in a parsed YAML document is NaN or infinite."""
    if isinstance(node, dict):
        return any(_non_finite(v) for v in node.values())
    if isinstance(node, list):
        return any(_non_finite(v) for v in node)
    return isinstance(node, float) and not math.isfinite(node)


def batch_oracle(case: Case, out: str) -> str | None:
    """Exit 0 of ``origami_batch``: the written trajectory is finite."""
    data = np.load(case.workdir / "run.npz")
    for key in data.files:
        values = data[key]
        if values.dtype.kind == "f" and not np.all(np.isfinite(values)):
            return f"exit 0 with non-finite {key}"
    return None


# Targets ----------------------------------------------------------------------------------


def _bag_check(argv: list[str]) -> int:
    from vicon_replay.cli.bag_check import main

    return main(argv)


def _import(argv: list[str]) -> int:
    from vicon_replay.cli.import_mocap import main

    return main(argv)


def _fit(argv: list[str]) -> int:
    from origami_sim.cli.fit import main

    return main(argv)


def _batch(argv: list[str]) -> int:
    from origami_sim.cli.batch import main

    return main(argv)


def _import_argv(case: Case) -> list[str]:
    return [str(case.input), "-o", str(case.workdir / "out"), "--start-time", "1700000000"]


def _batch_argv(extra: list[str]) -> Callable[[Case], list[str]]:
    def argv(case: Case) -> list[str]:
        return [*extra, str(case.input), "--duration", "0.02", "--out",
                str(case.workdir / "run"), "--no-progress"]

    return argv


def _files(*paths: str) -> Callable[[Path], list[Path]]:
    def seeds(_workdir: Path) -> list[Path]:
        return [p for rel in paths if (p := external(rel)) is not None]

    return seeds


COEFFICIENTS = REPO / "ros2_ws/src/origami_sim/origami_sim/hinges/coefficients"
MODEL = REPO / "ros2_ws/src/origami_sim/origami_sim/model/prototype.yaml"
EZC3D = "mocap/pyomeca__ezc3d-testFiles/e40a8f8"
OPENSIM = "mocap/opensim-org__opensim-core/0435b08/OpenSim"

TARGETS: dict[str, Target] = {
    t.name: t
    for t in (
        Target("vicon_bag_check:shipped", lambda w: [shipped_bag_head(w)], _mutated_bag,
               lambda c: [str(c.input), "--deep"], _bag_check, bag_oracle),
        Target("vicon_bag_check:external", lambda _: external_bags(), _mutated_bag,
               lambda c: [str(c.input), "--deep"], _bag_check, bag_oracle),
        Target("vicon_import:c3d",
               lambda w: [synthetic_c3d(w), *_files(f"{EZC3D}/FP_Type3.c3d",
                                                    f"{EZC3D}/Optotrak.c3d")(w)],
               lambda s, r, w: _mutated_file(s, r, w, text=False), _import_argv, _import,
               imported_oracle),
        Target("vicon_import:csv", lambda w: [_text_seed(w, "synthetic.csv", SYNTHETIC_CSV)],
               lambda s, r, w: _mutated_file(s, r, w, text=True), _import_argv, _import,
               imported_oracle),
        Target("vicon_import:trc",
               lambda w: [_text_seed(w, "synthetic.trc", SYNTHETIC_TRC),
                          *_files(f"{OPENSIM}/Common/Test/dataWithNaNsOfDifferentCases.trc")(w)],
               lambda s, r, w: _mutated_file(s, r, w, text=True), _import_argv, _import,
               imported_oracle),
        Target("hinge_fit:csv", lambda w: [synthetic_hinge_csv(w)],
               lambda s, r, w: _mutated_file(s, r, w, text=True),
               lambda c: [str(c.input), "--out", str(c.workdir / "fit"), "--no-plots"], _fit,
               fit_oracle),
        Target("origami_batch:model", lambda _: [MODEL],
               lambda s, r, w: _mutated_file(s, r, w, text=True), _batch_argv(["--model"]),
               _batch, batch_oracle),
        Target("origami_batch:hinge_file", lambda _: [COEFFICIENTS / "tape_spring_prototype.yaml"],
               lambda s, r, w: _mutated_file(s, r, w, text=True), _batch_argv(["--hinge-set"]),
               _batch, batch_oracle),
    )
}
"""Every fuzz target, by name."""
