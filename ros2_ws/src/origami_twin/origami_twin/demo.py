"""The main job (``make demo``): replay a deployment bag through the twin and review it.

Starts the three executables as separate processes, exactly as a user would by hand, each with
its own ``--ros-args -p ...``, on an isolated ROS domain (localhost discovery only):

1. ``comparator`` (follows ``/clock``; writes the comparison bag, the ``.rrd``, the summary),
2. ``origami_sim`` (follows ``/clock``; starts from the measured state at release),
3. ``vicon_replay`` once both are on the graph, at ``--rate`` times the recorded speed: started
   paused and resumed once the comparator reads every topic it replays (nothing is lost).

When the replay reaches the end of the bag the simulator and then the comparator are stopped
with SIGINT (their clean-shutdown path), and the demo prints where the outputs are and how to
open them. Ctrl-C stops everything cleanly at any moment; what was received is kept.

Usage: ``python -m origami_twin.demo --out out [--bags bags | --bag bags/<trial>] [--rate 1.0]
[--rig my_rig.yaml] [--calibration shipped|fresh|off] [--force]`` (default trial: the first of
``./bags`` by recorded trial id).
``--rig``: a recording from another rig, read through its rig description
(:mod:`vicon_replay.rig`; the replay registers it from the trial when the rig stores no
registration, the simulator and comparator get the rig's model). The bag's topics are checked
first (the expected and the found ones named); the waiting messages name what has not come
yet (a pose topic, the release, the prediction); a replay that measured no release or a run
that compared nothing ends with exit 1 and the reason.
Then the trial beside its three twins (:mod:`origami_twin.calibration.three_twins`): the
a-priori one, the one calibrated on the other trials (leave-one-out) and the one fitted to the
trial itself, a console table (deployment time, theta1 RMSE, position RMSE) and ``twins.rrd``
(one palette colour each); ``--calibration fresh`` calibrates them now, ``off`` skips them.

Outputs in ``--out``: ``comparison.rrd``, ``comparison_bag/``, ``summary.json``,
``replay_summary.json`` (what was replayed), ``twins.rrd``, ``twins.json``,
``logs/<process>.log``; the outputs of an earlier
run are replaced only with ``--force`` (``make demo`` passes it), and an unwritable ``--out`` is
one line and exit 1 before anything starts.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO

from origami_msgs_py.bagio import Bag, BagError
from origami_msgs_py.output_files import OutputError
from origami_msgs_py.readiness import ReadinessMonitor
from origami_sim.compare.record import check_outputs
from vicon_replay.rig import Rig, RigError, load_rig

from origami_twin.graph import (
    NoFreeDomainError,
    claim_domain,
    isolated_env,
    resume_when_matched,
)

BAGS = Path("bags")
"""Where trials are looked for by default: ``bags/`` of the current directory."""
FITS = Path("fits") / "demo"
"""Where the shipped calibrated twins are looked for: ``fits/demo/<trial>/`` beside the trial's
bags folder (:mod:`origami_twin.calibration.three_twins`)."""
REPLAY_SUMMARY = "replay_summary.json"
"""The replay's summary file in the output folder (what was replayed, per topic)."""
RIG_MODEL = "rig_model.yaml"
"""The rig's model with its sector-angle override, for the simulator and comparator."""


class DemoError(RuntimeError):
    """The demo cannot run (missing bag or executable, a process failed); the text says why."""


def trials_in(bags: Path) -> list[Path]:
    """The trial bags in ``bags`` (folders the bag reader opens), by recorded trial id.

    The trial id is the bag's ``custom_data`` ``trial_id`` (what the campaign generator and a
    lab recorder write), else the folder's name.
    """
    if not bags.is_dir():
        return []
    trials: list[tuple[str, Path]] = []
    for folder in sorted(p for p in bags.iterdir() if p.is_dir()):
        try:
            with Bag(folder) as bag:
                custom = bag.metadata.custom_data if bag.metadata else {}
                if bag.message_count:
                    trials.append((custom.get("trial_id", folder.name), folder))
        except BagError:
            continue  # not a bag: a notes folder, a half-copied trial
    return [path for _, path in sorted(trials)]


def default_bag(bags: Path = BAGS) -> Path:
    """The default trial: the first of ``bags`` by recorded trial id (:func:`trials_in`)."""
    trials = trials_in(bags)
    if not trials:
        raise DemoError(
            f"no trial bag in {bags.resolve()} (looked for bag folders: metadata.yaml or "
            ".mcap/.db3 storage files); pass --bag <trial> or --bags <folder>, or generate the "
            "synthetic campaign: origami_synth --out bags"
        )
    return trials[0]


def executable(name: str) -> str:
    """A console script of this venv (beside the running python), else one on PATH."""
    candidate = Path(sys.executable).parent / name
    if candidate.exists():
        return str(candidate)
    found = shutil.which(name)
    if found is None:
        raise DemoError(f"executable {name!r} not found beside {sys.executable} or on PATH")
    return found


@dataclass
class Child:
    """One started process and its log."""

    name: str
    process: subprocess.Popen[bytes]
    log_path: Path
    log: IO[bytes]

    def stop(self, timeout_s: float = 30.0) -> int:
        """SIGINT (the node's clean shutdown), then SIGKILL if it does not exit in time."""
        if self.process.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.log.close()
        return int(self.process.returncode)


def ros_args(parameters: dict[str, object]) -> list[str]:
    """``--ros-args -p name:=value ...`` (booleans in ROS spelling; empty strings left out, so
    the node's default applies: rcl cannot parse ``name:=``)."""
    args = ["--ros-args"]
    for name, value in parameters.items():
        if value == "":
            continue
        text = str(value).lower() if isinstance(value, bool) else str(value)
        args += ["-p", f"{name}:={text}"]
    return args


def _note(missing: list[str]) -> None:
    print("  waiting for the graph to match: " + "; ".join(missing), flush=True)


class Probe:
    """The demo's own node: sees when the others are on the graph and when outputs stop."""

    def __init__(self, domain: int) -> None:
        import rclpy
        from origami_msgs_py import contract
        from origami_msgs_py.convert import rclpy_class
        from rclpy.executors import SingleThreadedExecutor

        self._contract = contract
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = rclpy.create_node("origami_demo_probe", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.last_activity = time.monotonic()
        self.last_measured_ns = 0
        self.last_residual_ns = 0
        self.counts: dict[str, int] = {}
        self.monitor = ReadinessMonitor(self.node)
        self.poses = [contract.panel_pose_topic(p) for p in contract.PANELS]
        for spec in (
            contract.MEASURED_HINGE_STATES,
            contract.PREDICTED_HINGE_STATES,
            contract.RESIDUALS,
            contract.RELEASE,
            *self.poses,
        ):
            self.node.create_subscription(
                rclpy_class(spec.msgtype),
                spec.name,
                self._seen(spec.name),
                spec.qos.to_rclpy(),
                raw=True,
            )

    def _seen(self, topic: str) -> Callable[[bytes], None]:
        from origami_msgs_py.convert import deserialize, stamp_to_ns

        msgtype = self._contract.MEASURED_HINGE_STATES.msgtype  # hinge states are JointState

        def seen(data: bytes) -> None:
            self.last_activity = time.monotonic()
            self.counts[topic] = self.counts.get(topic, 0) + 1
            if topic not in self.hinge_topics:
                return
            stamp = stamp_to_ns(deserialize(bytes(data), msgtype).header.stamp)
            if topic == self._contract.MEASURED_HINGE_STATES.name:
                self.last_measured_ns = max(self.last_measured_ns, stamp)
            elif topic == self._contract.RESIDUALS.name:
                self.last_residual_ns = max(self.last_residual_ns, stamp)

        return seen

    @property
    def hinge_topics(self) -> tuple[str, ...]:
        """The JointState topics whose stamps are followed."""
        c = self._contract
        return c.MEASURED_HINGE_STATES.name, c.PREDICTED_HINGE_STATES.name, c.RESIDUALS.name

    def waiting_for(self) -> str:
        """What has not come yet, named: pose topics, the release, the prediction."""
        c = self._contract
        silent = [s.name for s in self.poses if not self.counts.get(s.name)]
        if silent:
            return f"no pose yet on {', '.join(silent)}"
        if not self.counts.get(c.RELEASE.name):
            return f"no release detected yet ({c.RELEASE.name}); poses received " + ", ".join(
                f"{s.name} {self.counts[s.name]}" for s in self.poses
            )
        if not self.counts.get(c.PREDICTED_HINGE_STATES.name):
            return (f"released; no prediction yet on {c.PREDICTED_HINGE_STATES.name} (the "
                    "simulator may be compiling its kernels)")
        return "waiting for the comparison to catch up"

    def caught_up(self, tolerance_ns: int = 30_000_000) -> bool:
        """The comparator has published the residuals up to the last measured sample (within
        ``tolerance_ns``: the last one or two wait for a prediction past the bag's end, which
        the simulator never integrates because /clock stops with the replay)."""
        return self.last_measured_ns > 0 and (
            self.last_residual_ns >= self.last_measured_ns - tolerance_ns
        )

    def resume_when_matched(
        self,
        nodes: Sequence[str],
        replay: str = "vicon_replay",
        timeout_s: float = 600.0,
        alive: Callable[[], None] = lambda: None,
    ) -> None:
        """Resume the paused replay once ``nodes``, the replay and this probe have matched both
        sides of every stream between them (:func:`origami_twin.graph.resume_when_matched`):
        nothing is published before it can be received. The timeout covers a cold simulator,
        which compiles its kernels before it reports; what is missing is printed meanwhile."""
        resume_when_matched(
            self.monitor, self.node, self.spin, nodes, replay, timeout_s, alive, note=_note
        )

    def spin(self, seconds: float) -> None:
        """Process callbacks for about ``seconds``."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=min(0.05, max(deadline - time.monotonic(), 0.0)))

    def __enter__(self) -> Probe:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        self.context.try_shutdown()


class Demo:
    """Runs the three processes for one bag (see the module docstring)."""

    def __init__(
        self,
        bag: Path,
        out: Path,
        rate: float,
        domain: int,
        viewer_url: str,
        force: bool = False,
        rig: Path | None = None,
    ) -> None:
        self.bag, self.out, self.rate, self.domain = bag, out, rate, domain
        self.rig = rig
        self.force = force
        self.viewer_url = viewer_url
        self.logs = out / "logs"
        self.children: list[Child] = []
        self.reported: set[str] = set()
        self.env = isolated_env(domain)

    def start(self, name: str, parameters: dict[str, object]) -> Child:
        """Start ``name`` with its parameters; its output goes to ``logs/<name>.log``."""
        self.logs.mkdir(parents=True, exist_ok=True)
        command = [executable(name), *ros_args(parameters)]
        log_path = self.logs / f"{name}.log"
        log = log_path.open("wb")
        log.write(("$ " + " ".join(command) + "\n").encode())
        log.flush()
        print("  $ " + " ".join(command), flush=True)
        process = subprocess.Popen(command, env=self.env, stdout=log, stderr=subprocess.STDOUT)
        child = Child(name, process, log_path, log)
        self.children.append(child)
        return child

    def check_alive(self, replay_too: bool = False) -> None:
        """Raise if the comparator (or, with ``replay_too``, the replay) has exited; say so once
        if the simulator stopped early.

        The simulator exits by itself after its ``duration`` (code 0) and with code 1 when the
        prediction diverges; the replay and the comparison go on either way, so that what was
        predicted up to then is still compared and kept.
        """
        for child in self.children:
            code = child.process.poll()
            if code is None or (child.name == "vicon_replay" and not replay_too):
                continue
            tail = "\n".join(child.log_path.read_text(errors="replace").strip().splitlines()[-15:])
            if child.name in ("comparator", "vicon_replay"):
                raise DemoError(
                    f"{child.name} exited with code {code}; end of {child.log_path}:\n{tail}"
                )
            if code != 0 and child.name not in self.reported:
                self.reported.add(child.name)
                print(f"warning: {child.name} stopped with code {code} (end of its log):\n{tail}")

    def wait_caught_up(
        self, probe: Probe, simulator: Child, quiet_s: float = 300.0, timeout_s: float = 1200.0
    ) -> None:
        """After the replay: wait until the comparator has paired the last measured sample
        (or the simulator has stopped, or nothing has moved for ``quiet_s``: a cold start of
        the simulator compiles its kernels first, which takes minutes on a busy machine)."""
        deadline = time.monotonic() + timeout_s
        print(
            "  replay done; waiting for the prediction and the comparison to catch up", flush=True
        )
        next_note = time.monotonic() + 30.0
        while time.monotonic() < deadline:
            self.check_alive()
            if probe.caught_up():
                return
            idle = time.monotonic() - probe.last_activity
            if idle > quiet_s or (simulator.process.poll() is not None and idle > 2.0):
                return
            if time.monotonic() > next_note:
                next_note += 30.0
                if probe.last_residual_ns:
                    behind = (probe.last_measured_ns - probe.last_residual_ns) * 1e-9
                    print(f"  ... compared up to {behind:.2f} s before the bag's end", flush=True)
                else:
                    print(f"  ... {probe.waiting_for()}", flush=True)
            probe.spin(0.1)

    def run(self) -> int:
        """The whole job; returns the exit status (``OutputError`` before anything starts
        when an output exists without ``force`` or the folder is not writable)."""
        out = self.out
        check_outputs(
            out / "comparison_bag",
            [out / "comparison.rrd", out / "summary.json", out / REPLAY_SUMMARY,
             out / "twins.rrd", out / "twins.json"],
            self.force,
        )
        print(f"origami twin demo: {self.bag} at {self.rate}x, ROS_DOMAIN_ID={self.domain}")
        model = self.expect_topics()
        comparator = self.start(
            "comparator",
            {
                **model,
                "use_sim_time": True,
                "output_dir": self.out,
                "overwrite": self.force,
                "recording_name": self.bag.name,
                "source": self.bag,  # every output names the trial and its checksum
                "viewer_url": self.viewer_url,
            },
        )
        simulator = self.start(
            "origami_sim",
            {
                "use_sim_time": True,
                "initial_state": "measured",
                "duration": bag_duration_s(self.bag),
                **model,
            },
        )
        replay = self.start(
            "vicon_replay",
            {
                "bag": self.bag,
                "rate": self.rate,
                "start_paused": True,
                "summary_file": self.out / REPLAY_SUMMARY,
                "overwrite": self.force,
                "rig": self.rig or "",
            },
        )
        with Probe(self.domain) as probe:
            probe.resume_when_matched(
                ["comparator", "origami_sim"], alive=lambda: self.check_alive(replay_too=True)
            )
            next_note = time.monotonic() + 30.0
            while replay.process.poll() is None:
                self.check_alive()
                probe.spin(0.2)
                if time.monotonic() > next_note:
                    next_note += 30.0
                    print(f"  ... replaying: {probe.waiting_for()}", flush=True)
            if replay.process.returncode != 0:
                raise DemoError(f"vicon_replay: {error_line(replay.log_path)}")
            self.wait_caught_up(probe, simulator)
        simulator.stop()
        comparator_code = comparator.stop()
        replay.stop()
        if replay.process.returncode != 0:
            raise DemoError(
                f"vicon_replay failed (code {replay.process.returncode}), see {replay.log_path}"
            )
        if comparator_code != 0:
            raise DemoError(
                f"comparator failed (code {comparator_code}), see {comparator.log_path}"
            )
        self.report()
        self.check_compared()
        return 0

    def expect_topics(self) -> dict[str, object]:
        """Check the bag holds the topics the replay reads (the rig's, else the contract's
        panel poses), saying which; returns the model parameters for the simulator and the
        comparator (the rig's model and variant, else none).

        Raises:
            DemoError: the bag lacks them (expected and found named), or a bad rig file.
        """
        try:
            with Bag(self.bag) as opened:
                found = {t.name: t.msgtype for t in opened.topics.values() if t.count}
        except BagError as exc:
            raise DemoError(f"cannot read the bag: {exc}") from exc
        have = ", ".join(sorted(found)) or "nothing"
        if self.rig is None:
            from origami_msgs_py import contract

            wanted = [contract.panel_pose_topic(p).name for p in contract.PANELS]
            if missing := [t for t in wanted if t not in found]:
                raise DemoError(
                    f"{self.bag} has no {', '.join(missing)} (the contract's panel poses); found "
                    f"{have}. A recording from another rig: pass --rig <rig description>"
                )
            print(f"  expects {', '.join(wanted)}; found {have}", flush=True)
            return {}
        try:
            rig: Rig = load_rig(self.rig)
            rig.check_topics(found, str(self.bag))
            self.out.mkdir(parents=True, exist_ok=True)
            model = rig.model_file_for_nodes(self.out / RIG_MODEL)
        except RigError as exc:
            raise DemoError(str(exc)) from exc
        expected = ", ".join(s.describe() for s in rig.panels.values())
        print(f"  rig {rig.name!r} expects {expected}; found {have}", flush=True)
        return {"model": model or "", "variant": rig.variant}

    def check_compared(self) -> None:
        """Raise when the run compared nothing (no residual recorded), naming what came."""
        from origami_msgs_py import contract

        summary = self.out / "summary.json"
        document = json.loads(summary.read_text()) if summary.exists() else {}
        recorded = document.get("recorded", {})
        if not recorded.get(contract.RESIDUALS.name):
            raise DemoError(
                f"nothing was compared: no {contract.RESIDUALS.name} in {summary} (recorded: "
                + (", ".join(f"{t} {n}" for t, n in sorted(recorded.items())) or "nothing")
                + ")"
            )

    def stop_all(self) -> None:
        """Stop every child still running (Ctrl-C, an error)."""
        for child in reversed(self.children):
            child.stop()

    def report(self) -> None:
        """Print the summary table (from ``summary.json``) and how to open each output."""
        from origami_sim.compare.summary import format_table

        summary = self.out / "summary.json"
        document = json.loads(summary.read_text()) if summary.exists() else {}
        metrics = {k: math.nan if v is None else v for k, v in document.get("metrics", {}).items()}
        if metrics:
            print("\n" + format_table(metrics, f"Comparison summary: {self.bag.name}"))
        recorded = document.get("recorded", {})
        rrd, bag = self.out / "comparison.rrd", self.out / "comparison_bag"
        print(
            f"\nOutputs in {self.out}/:\n"
            f"  {rrd}   review:  rerun {rrd}\n"
            f"  {bag}/   {sum(recorded.values())} messages on {len(recorded)} topics; "
            f"inspect: ros2 bag info {bag} (on a ROS 2 install), or rosbags\n"
            f"      replay it into any ROS tool:  vicon_replay --ros-args -p bag:={bag}\n"
            f"  {summary}   the metrics (SI units, NaN as null)\n"
            f"  {self.logs}/   one log per process"
        )


def error_line(log: Path) -> str:
    """The last ``error:`` line of a process log (else its last line): the one-line reason."""
    lines = log.read_text(errors="replace").strip().splitlines() or ["(empty log)"]
    return next((line for line in reversed(lines) if "error:" in line), lines[-1]).strip()


def bag_duration_s(bag: Path) -> float:
    """Recorded duration of a bag (s, first to last stored message); what the prediction must
    cover. Read through the bag reader: also without ``metadata.yaml``, also split."""
    try:
        with Bag(bag) as opened:
            span = opened.time_range
    except BagError as exc:
        raise DemoError(f"cannot read the bag: {exc}") from exc
    if span is None:
        raise DemoError(f"{bag}: the bag holds no message")
    return round(max((span[1] - span[0]) * 1e-9, 0.01), 3)


def recorded_topics(bag: Path) -> list[str]:
    """The topics a bag's storage holds messages on."""
    try:
        with Bag(bag) as opened:
            return sorted(t.name for t in opened.topics.values() if t.count)
    except BagError as exc:
        raise DemoError(f"cannot read the bag: {exc}") from exc


def replayed_counts(summary_file: Path) -> dict[str, int]:
    """Per-topic ``published`` counts from a ``vicon_replay`` summary file (``summary_file``)."""
    try:
        document = json.loads(Path(summary_file).read_text())
        return {topic: int(c["published"]) for topic, c in document["topics"].items()}
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise DemoError(f"{summary_file}: not a vicon_replay summary ({exc})") from exc


def show_calibrated_twins(bag: Path, bags: Path, out: Path, fits: Path, fresh: bool) -> None:
    """Print the trial beside its a-priori, leave-one-out and self-fit twins and write
    ``twins.rrd`` / ``twins.json`` (:mod:`origami_twin.calibration.three_twins`); a missing or
    stale calibration is one line saying how to make it, and the replay's outputs stand."""
    from origami_twin.calibration import three_twins

    folder = fits / bag.name
    try:
        if fresh:
            folder = three_twins.make(bag, bags, out / "calibration",
                                      progress=lambda line: print(f"  {line}", flush=True))
        table = three_twins.show(bag, folder, bags, out)
    except (three_twins.TwinFilesError, ValueError) as exc:
        print(f"\ncalibrated twins not shown: {exc}")
        return
    print("\n" + table)
    print(f"  {out / 'twins.rrd'}   review:  rerun {out / 'twins.rrd'}\n"
          f"  {out / 'twins.json'}   the twins' metrics and hinge sets")


def main(argv: Sequence[str] | None = None) -> int:
    """Command line (see the module docstring)."""
    parser = argparse.ArgumentParser(description="Replay a deployment bag through the twin.")
    parser.add_argument("--out", type=Path, default=Path("out"), help="output folder")
    parser.add_argument("--bag", type=Path, help="trial bag (default: the first trial of --bags)")
    parser.add_argument("--bags", type=Path, default=BAGS,
                        help="folder of trial bags (default: ./bags of the current directory)")
    parser.add_argument("--rate", type=float, default=1.0, help="replay speed factor")
    parser.add_argument("--domain-id", type=int, help="ROS_DOMAIN_ID (default: a free one)")
    parser.add_argument(
        "--viewer-url", default="", help="also stream to a viewer: rerun+http://HOST:PORT/proxy"
    )
    parser.add_argument("--force", action="store_true", help="replace an earlier run's outputs")
    parser.add_argument("--rig", type=Path,
                        help="rig description (YAML) of a recording from another rig")
    parser.add_argument(
        "--calibration", choices=("shipped", "fresh", "off"), default="shipped",
        help="the calibrated twins shown beside the a-priori one: the shipped files of --fits "
        "(default), a fresh calibration on the other trials (minutes), or none",
    )
    parser.add_argument("--fits", type=Path, default=None,
                        help="folder of the shipped calibrated twins (default: fits/demo beside "
                        "the trial's bags folder)")
    args = parser.parse_args(argv)
    if not args.rate > 0.0:
        parser.error(f"--rate must be positive, got {args.rate}")
    demo: Demo | None = None
    try:
        bag = (args.bag or default_bag(args.bags)).resolve()
        if not bag.exists():
            raise DemoError(f"{bag}: no such bag")
        with claim_domain(args.domain_id) as domain:
            demo = Demo(bag, args.out.resolve(), args.rate, domain, args.viewer_url, args.force,
                        args.rig.resolve() if args.rig else None)
            try:
                code = demo.run()
            finally:
                demo.stop_all()
        if code == 0 and args.calibration != "off" and args.rig is not None:
            print("\ncalibrated twins not shown: they read trials in the contract's layout; for a "
                  "recording through a rig, write that trial first (vicon_register <bag> --rig <rig> "
                  "--write-bag <dir>) and run the demo on it")
        elif code == 0 and args.calibration != "off":
            show_calibrated_twins(bag, bag.parent, args.out.resolve(),
                                  args.fits or bag.parent.parent / FITS,
                                  args.calibration == "fresh")
        return code
    except KeyboardInterrupt:
        print("\ninterrupted: the processes were stopped cleanly; partial outputs are kept")
        if demo is not None:
            demo.stop_all()
            demo.report()
        return 130
    except (DemoError, NoFreeDomainError, OutputError) as exc:
        print(f"demo: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
