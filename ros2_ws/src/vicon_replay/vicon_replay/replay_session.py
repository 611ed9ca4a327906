"""One replay, ROS-free: the bag, where each topic goes, the player, and the measured path.

The node (:mod:`vicon_replay.nodes.replay_node`) only makes publishers for the
:class:`Route` s planned here and hands their ``publish`` to :meth:`ReplaySession.start`.
:class:`ReplaySession` opens the bag through :class:`origami_msgs_py.bagio.Bag`, selects and
routes the topics, vets panel poses while they wait for their deadline (no decoding on the
critical path), and runs the measured path (:mod:`origami_sim.measured.measurement`: capture
frames, derived hinge states, the release and the state then) in the player's waits
(:data:`vicon_replay.player.Idle`) so it never delays a deadline. Times: ns of bag time unless
named otherwise.

With a rig description (``rig`` parameter, :mod:`vicon_replay.rig`) the lab's topics are read
through it: the rig is checked against the bag (:meth:`Rig.check_topics
<vicon_replay.rig.Rig.check_topics>`), registered (its stored registration, else
:func:`vicon_replay.rig_bag.registered_rig` on this bag's motion), and each recorded message
is turned into the MODEL panel frames (:func:`vicon_replay.rig_bag.contract_poses`, i.e.
:meth:`Rig.map_message <vicon_replay.rig.Rig.map_message>`) while it waits for its deadline;
those go out on ``/vicon/<subject>/P1..P4`` and feed the measured path. Through a rig, a
release state the model cannot start from (:func:`vicon_replay.plausibility.check_release_state`)
is refused, not announced, and a full pass that found no release is a failure; both say why
(:meth:`ReplaySession.unmeasured_reason`, with :attr:`ReleaseDetector.refusal
<origami_sim.measured.release.ReleaseDetector.refusal>`). A bag in the contract's layout is
the model's frames by definition (or a test's construct): the same findings are warnings.
"""

from __future__ import annotations

import json
import os
from collections import deque
from collections.abc import Callable, Generator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from origami_msgs_py import contract
from origami_msgs_py.bagio import Bag, BagError, BagMessage, parse_remaps, select_topics
from origami_msgs_py.convert import deserialize, from_message, rclpy_class, serialize
from origami_msgs_py.output_files import check_writable, write_text
from origami_msgs_py.samples import HingeStates, PanelPose, Pose
from origami_sim.measured import deriver as hinge_states
from origami_sim.measured.measurement import FrameAssembler, Measurement
from origami_sim.measured.release import Release, relative_coordinates

from vicon_replay.plausibility import ImplausibleStateError, check_release_state
from vicon_replay.player import Player
from vicon_replay.qos import QosOverrideError, load_overrides, publisher_qos, topic_qos
from vicon_replay.registration import RegistrationError
from vicon_replay.replay_options import NODE_NAME, ReplayOptions
from vicon_replay.rig import Rig, RigError, load_rig
from vicon_replay.rig_bag import contract_poses, registered_rig
from vicon_replay.schedule import NS_PER_S, playback_window

POSE_TYPE = "geometry_msgs/msg/TransformStamped"
MEASUREMENT_BACKLOG = 1000
"""Frames (10 s at 100 Hz) that may wait for hinge states and release detection; beyond that
(replaying faster than they can be computed in the player's waits) the oldest is measured at
once, before the next message: the replay runs late (its timing error says by how much) but
no frame is lost and memory stays bounded."""


class RigReplayError(ValueError):
    """The bag cannot be read through the rig description (topics that do not match, a motion
    that does not register, an implausible registered state); one line naming what was expected."""


@dataclass
class Route:
    """Where one recorded topic goes: its output topic, class and QoS, or why it is skipped."""

    topic: str
    output: str
    msgtype: str
    message_class: Any = None
    qos: contract.QosSpec | None = None
    skip_reason: str | None = None
    panel: str | None = None
    mapped: bool = False
    """Read through the rig: its model panel poses are published (and the message as recorded
    where rclpy has its class and the name is not one of the model panel topics)."""


class ReplaySession:
    """The replay of one bag (see the module docstring).

    Args:
        options: Validated options.
        warn: Where warnings go (the node's logger).
        info: Where notes go (the registration made from this bag); default ``warn``.

    Raises:
        BagError: The bag cannot be replayed (the text names it and why).
        RigReplayError: The bag cannot be read through ``rig`` (the text says why).
        OutputError: ``summary_file`` exists (without ``overwrite``) or cannot be written.
    """

    def __init__(
        self,
        options: ReplayOptions,
        warn: Callable[[str], None],
        info: Callable[[str], None] | None = None,
    ) -> None:
        self.options = options
        self.warn = warn
        self.info = info or warn
        if options.summary_file:  # refused now, not after the whole replay
            check_writable([Path(options.summary_file)], options.overwrite)
        self.bag = Bag(options.bag)
        self.bag.open()
        for finding in self.bag.consistency.findings:
            warn(f"{self.bag.path}: {finding}")
        if not self.bag.consistency.consistent:
            warn(f"{self.bag.path}: {self.bag.consistency.verdict()}")
        self.topics = select_topics(self.bag.topics, options.topics, options.topics_regex)
        time_range = self.bag.time_range
        self.selected_count = sum(self.bag.topics[t].count for t in self.topics)
        if time_range is None or self.selected_count == 0:
            raise BagError(
                f"{self.bag.path}: nothing to replay: the storage holds no message on "
                f"{', '.join(self.topics) or 'any topic'}"
            )
        self.bag_start_ns = time_range[0]
        try:
            self.window = playback_window(
                self.bag_start_ns, options.start_offset, options.duration, options.until
            )
        except ValueError as exc:
            raise BagError(str(exc)) from exc
        self.rig: Rig | None = None
        self.registered_here = False  # the rig's registration was made from this bag
        if options.rig:
            self.rig = self._load_rig()
        self.rig_outputs: dict[str, Route] = {}  # panel -> its model frame's contract topic
        self.routes = self._routes()
        self.panel_routes = self.rig_outputs or {
            r.panel: r for r in self.routes.values() if r.panel is not None
        }
        self.measured = len(self.panel_routes) == len(contract.PANELS)
        self.deriver = self._deriver()
        self.measurement = Measurement(self.deriver)
        self.release: Release | None = None  # once announced
        self.release_state: HingeStates | None = None  # the measured state then
        self.player: Player | None = None
        self._frames = FrameAssembler(contract.PANELS)
        self._pending_pose: PanelPose | None = None  # vetted by _check, used by _deliver
        self._pending_mapped: list[tuple[PanelPose, bytes, bool]] = []  # rig: the same
        self._complete_frames = 0
        self.refusal: str | None = None  # a release state refused as implausible
        self._last_pose_stamp: dict[str, int] = {}
        self._measurements: deque[bytes | tuple[int, dict[str, Pose]]] = deque()

    # Plan.

    def _load_rig(self) -> Rig:
        """The rig, checked against the bag and registered (see the module docstring)."""
        try:
            rig = load_rig(self.options.rig)
            found = {name: info.msgtype for name, info in self.bag.topics.items()}
            rig.check_topics(found, str(self.bag.path))
            left_out = sorted(set(rig.topics()) - set(self.topics))
            if left_out:
                raise RigReplayError(
                    f"topics/topics_regex leave out the rig's topic(s) {left_out}; select them "
                    f"too (the rig {rig.name!r} reads {sorted(rig.topics())})"
                )
            rig, self.registered_here = registered_rig(self.options.bag, rig, NODE_NAME)
        except RigError as exc:
            raise RigReplayError(f"rig {self.options.rig}: {exc}") from None
        except (RegistrationError, ImplausibleStateError) as exc:
            raise RigReplayError(
                f"rig {self.options.rig}: cannot register from {self.bag.path}: {exc}"
            ) from None
        if self.registered_here and rig.registration is not None:
            self.info(
                f"rig {rig.name!r} holds no registration: registered from this bag's motion ("
                + "; ".join(rig.registration.summary_lines())
                + "); vicon_register stores one for later trials"
            )
        return rig

    def _routes(self) -> dict[str, Route]:
        try:
            overrides = load_overrides(self.options.qos_overrides) if self.options.qos_overrides else {}
        except QosOverrideError as exc:
            raise BagError(str(exc)) from exc
        remaps = parse_remaps(self.options.remap)
        subject = self.options.subject
        panels = {contract.panel_pose_topic(p, subject).name: p for p in contract.PANELS}
        routes: dict[str, Route] = {}
        rig_topics = self.rig.topics() if self.rig is not None else {}
        for topic in self.topics:
            info = self.bag.topics[topic]
            output = remaps.get(topic, topic)
            panel = panels.get(topic) if info.msgtype == POSE_TYPE else None
            route = Route(topic, output, info.msgtype, panel=None if self.rig else panel)
            routes[topic] = route
            if topic in rig_topics:
                route.mapped = True
                if topic in panels or output in panels:  # its model frames take the name
                    continue
            elif self.rig is not None and topic in panels:
                route.skip_reason = f"replaced by the model panel frames of rig {self.rig.name!r}"
                self.warn(f"{topic}: {route.skip_reason}: its recorded messages are skipped")
                continue
            try:
                route.message_class = rclpy_class(info.msgtype)
            except (ImportError, AttributeError, ValueError):
                if route.mapped:
                    self.warn(f"{topic}: no rclpy interface for {info.msgtype}: published only "
                              "as the model panel frames it carries")
                    continue
                route.skip_reason = f"no rclpy interface for {info.msgtype}"
                self.warn(f"{topic}: {route.skip_reason}: its messages are skipped")
            else:
                override = overrides.get(output, overrides.get(topic))
                recorded = topic_qos(output, info.offered_qos)
                route.qos = override or publisher_qos(recorded, self.options.rate)
        if self.rig is not None:
            for panel, name in ((p, contract.panel_pose_topic(p, subject)) for p in contract.PANELS):
                self.rig_outputs[panel] = Route(
                    name.name, remaps.get(name.name, name.name), POSE_TYPE,
                    message_class=rclpy_class(POSE_TYPE),
                    qos=publisher_qos(name.qos, self.options.rate), panel=panel,
                )
        with_messages = [r for r in routes.values() if self.bag.topics[r.topic].count]
        if all(r.skip_reason is not None for r in with_messages):
            raise BagError(
                f"{self.bag.path}: nothing to replay: "
                + "; ".join(f"{r.topic}: {r.skip_reason}" for r in with_messages)
            )
        return routes

    def publications(self) -> list[Route]:
        """The routes that need a publisher: recorded topics published as recorded, and the
        model panel frames of a rig's topics (each keyed by its ``topic``)."""
        recorded = [r for r in self.routes.values() if r.skip_reason is None and r.qos is not None]
        return recorded + list(self.rig_outputs.values())

    def _deriver(self) -> hinge_states.HingeStateDeriver | None:
        """The hinge-state deriver when the bag has all panel poses but no hinge states."""
        if self.panel_routes and not self.measured:
            missing = [
                contract.panel_pose_topic(p, self.options.subject).name
                for p in contract.PANELS
                if p not in self.panel_routes
            ]
            self.warn(
                f"expected panel topic(s) not replayed: {', '.join(missing)}: no measured hinge "
                "states and no release detection"
            )
        recorded = contract.MEASURED_HINGE_STATES.name in self.bag.topics
        if not (self.options.derive_hinge_states and self.measured and not recorded):
            return None
        if self.rig is not None:  # loaded once already: its model file is readable
            return hinge_states.HingeStateDeriver(self.rig.load_model(), self.rig.variant)
        try:
            return hinge_states.HingeStateDeriver.from_model_file(self.options.model or None)
        except hinge_states.HingeDerivationUnavailableError as exc:
            self.warn(f"measured hinge states not derived: {exc}")
            return None

    # Run.

    def start(
        self,
        publish: Callable[[Route, bytes], None],
        publish_hinge_states: Callable[[bytes], None] | None,
        announce: Callable[[Release, bytes], None] | None,
    ) -> Player:
        """Make the player; returns it (not run)."""
        self._publish_route = publish
        self._publish_hinge_states = publish_hinge_states
        self._announce = announce
        self.player = Player(
            self._open_stream,
            self.window,
            self._deliver,
            check=self._check,
            on_jump=self._on_jump,
            idle=self.measure_next,
            rate=self.options.rate,
            loop=self.options.loop,
            start_paused=self.options.start_paused,
        )
        self._warm_up()
        return self.player

    def _open_stream(self, start_ns: int, stop_ns: int | None) -> Generator[BagMessage]:
        """The selected topics from ``start_ns``; from the very first record at the bag start,
        since storage statistics may date it later than a message stamped earlier."""
        start = None if start_ns <= self.bag_start_ns else start_ns
        return self.bag.messages(self.topics, start, stop_ns)

    def _warm_up(self) -> None:
        """Build rosbags' (de)serializers and import lazily loaded code before the first deadline,
        so that the first messages are not late."""
        if self.rig is not None:
            topic, msgtype = next(iter(self.rig.topics().items()))
            first = next(self.bag.messages([topic]), None)
            if first is not None:
                for sample in contract_poses(self.rig, topic, msgtype, first.data):
                    serialize(sample)
        elif self.panel_routes:
            route = next(iter(self.panel_routes.values()))
            first = next(self.bag.messages([route.topic]), None)
            if first is not None:
                from_message(deserialize(first.data, POSE_TYPE), POSE_TYPE, panel=route.panel)
        if self.panel_routes:
            identity = Pose(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]))
            frame = {p: identity for p in contract.PANELS}
            relative_coordinates(frame, contract.PANELS[-1])
            if self.deriver is not None:
                self.deriver.derive(0, frame)
        serialize(HingeStates(0, np.zeros(len(contract.HINGE_STATES))))

    def _check(self, message: BagMessage) -> str | None:
        """Runs while the message waits for its deadline: no decoding on the critical path."""
        assert self.player is not None
        self._pending_pose = None  # a message read before a seek is never published
        self._pending_mapped = []
        route = self.routes[message.topic]
        if route.skip_reason is not None:
            return route.skip_reason
        if route.mapped:
            return self._check_mapped(route, message)
        if route.panel is not None:
            try:
                sample = from_message(
                    deserialize(message.data, POSE_TYPE), POSE_TYPE, panel=route.panel
                )
            except Exception:  # a payload rosbags cannot decode is not a pose we may publish
                return "undecodable pose"
            assert isinstance(sample, PanelPose)
            if not sample.pose.is_valid:
                return "invalid pose (NaN or non-unit quaternion)"
            if self._in_order(sample):
                self._pending_pose = sample
        return None

    def _in_order(self, sample: PanelPose) -> bool:
        """Whether ``sample`` is newer than its panel's last (the measurements need time order;
        an older one is published as recorded and counted)."""
        assert self.player is not None
        last = self._last_pose_stamp.get(sample.panel)
        if last is not None and sample.stamp_ns <= last:
            self.player.stats.event("non_monotonic_pose_stamp")
            return False
        self._last_pose_stamp[sample.panel] = sample.stamp_ns
        return True

    def _check_mapped(self, route: Route, message: BagMessage) -> str | None:
        """A rig topic's message -> the model panel frames it carries, serialized."""
        assert self.rig is not None
        try:
            samples = contract_poses(
                self.rig, route.topic, route.msgtype, message.data, self.options.subject
            )
        except Exception:  # a payload rosbags cannot decode is no pose
            return "undecodable pose"
        if not samples:
            return "no mapped pose (an unmapped child frame, NaN, or too few markers)"
        self._pending_mapped = [(s, serialize(s), self._in_order(s)) for s in samples]
        return None

    def _on_jump(self) -> None:
        """After a seek or loop, stamps start over: a new time order and new frames."""
        self._last_pose_stamp.clear()
        self._frames = FrameAssembler(contract.PANELS)

    def _deliver(self, message: BagMessage) -> None:
        route = self.routes[message.topic]
        if route.mapped:
            assert self.player is not None
            if route.qos is not None:
                self._publish_route(route, message.data)
            mapped, self._pending_mapped = self._pending_mapped, []
            for pose, data, in_order in mapped:
                output = self.rig_outputs[pose.panel]
                self._publish_route(output, data)
                self.player.stats.published(output.topic, None)
                if in_order:
                    self._add_to_frame(pose)
            return
        self._publish_route(route, message.data)
        if route.panel is not None and self._pending_pose is not None:
            pose, self._pending_pose = self._pending_pose, None
            self._add_to_frame(pose)
        elif message.topic == contract.MEASURED_HINGE_STATES.name:
            self._queue_measurement(message.data)

    def _add_to_frame(self, pose: PanelPose) -> None:
        frame = self._frames.add(pose)
        if frame is not None:
            self._complete_frames += 1
            self._queue_measurement((pose.stamp_ns, frame))

    def _queue_measurement(self, item: bytes | tuple[int, dict[str, Pose]]) -> None:
        self._measurements.append(item)
        if len(self._measurements) > MEASUREMENT_BACKLOG:
            self.measure_next()  # see MEASUREMENT_BACKLOG

    def measure_next(self) -> bool:
        """Measure the oldest queued item (recorded hinge states, or a capture frame: hinge
        states and release detection); ``False`` when none is queued. The player's idle work."""
        if not self._measurements:
            return False
        assert self.player is not None
        item = self._measurements.popleft()
        if isinstance(item, bytes):  # recorded hinge states
            msgtype = contract.MEASURED_HINGE_STATES.msgtype
            states = from_message(deserialize(item, msgtype), msgtype)
            assert isinstance(states, HingeStates)
            self.measurement.remember(states)
            return True
        result = self.measurement.on_frame(*item)
        name = contract.MEASURED_HINGE_STATES.name
        if result.hinge_states is not None and self._publish_hinge_states is not None:
            self._publish_hinge_states(serialize(result.hinge_states))
            self.player.stats.published(name, None)
        elif result.failure is not None:
            self.player.stats.skipped(name, result.failure)
        if result.release is not None and result.release_state is not None:
            self._on_release(result.release, result.release_state)
        return True

    def _on_release(self, release: Release, state: HingeStates) -> None:
        """Announce a detected release, unless its state is implausible through a rig."""
        assert self.player is not None
        implausible = self._implausible(release, state)
        if implausible is not None:
            self.warn(implausible)
            if self.rig is not None:
                self.refusal = implausible
                self.player.stats.event("implausible_release_refused")
                return
        self.release, self.release_state = release, state
        self.player.stats.event("release")
        if self._announce is not None:
            self._announce(release, serialize(state))

    def _implausible(self, release: Release, state: HingeStates) -> str | None:
        """Why the measured state at ``release`` is refused (``None``: plausible, or nothing
        derived to check)."""
        if self.deriver is None or not len(state.names):
            return None
        values = dict(zip(state.names, state.position.tolist(), strict=True))
        try:
            check_release_state(self.deriver.model, values, self.deriver.variant)
        except ImplausibleStateError as exc:
            at = f"release at bag time {self.bag_time_s(release.stamp_ns):.3f} s"
            if self.rig is None:
                return f"{self.bag.path}: {at}: {exc}"
            return f"{self.bag.path} read through rig {self.options.rig}: {at} not announced: {exc}"
        return None

    def unmeasured_reason(self) -> str | None:
        """Why a replay that should have measured a deployment measured none (one line), or
        ``None``: a refused release state; or, after a full pass of a bag with the four panel
        poses and no recorded release, no complete frame or no release detected (a failure
        through a rig, a warning otherwise: see the module docstring)."""
        if self.refusal is not None:
            return self.refusal
        recorded = contract.RELEASE.name in self.topics
        if not self.measured or recorded or self.release is not None or not self._full_pass():
            return None
        if self.rig is not None:
            sources = ", ".join(s.describe() for s in self.rig.panels.values())
        else:
            sources = ", ".join(r.topic for r in self.panel_routes.values())
        if not self._complete_frames:
            return (
                f"{self.bag.path}: no complete frame of the four panel poses (one valid pose "
                f"per panel with the same stamp) from {sources}"
            )
        why = self.measurement.detector.refusal or "the structure never moves"
        return (
            f"{self.bag.path}: no clamp release detected in {self._complete_frames} complete "
            f"frames of {sources} ({why})"
        )

    def finish_measurements(self) -> None:
        """Measure every frame still queued (after the player stopped)."""
        while self.measure_next():
            pass

    # Texts.

    def bag_time_s(self, stamp_ns: int) -> float:
        """Seconds of bag time from the bag start."""
        return (stamp_ns - self.bag_start_ns) / NS_PER_S

    def status(self) -> str:
        """``~/status``: state, bag time, rate and counts."""
        assert self.player is not None
        stats, range_ns = self.player.stats, self.bag.time_range
        state = "finished" if self.player.finished.is_set() else (
            "paused" if self.player.paused else "playing"
        )
        end_s = 0.0 if range_ns is None else self.bag_time_s(range_ns[1])
        return (
            f"{state} at bag time {self.bag_time_s(self.player.bag_time_ns()):.3f} s of "
            f"{end_s:.3f} s, rate {self.player.rate}, {stats.total_published} published, "
            f"{stats.total_skipped} skipped"
        )

    def summary(self, write: bool = True) -> str:
        """The end-of-replay summary (also written to ``summary_file`` when set and ``write``).

        Raises:
            OutputError: ``summary_file`` cannot be written (one line with the reason).
        """
        assert self.player is not None
        text = self.player.stats.format()
        short = self.short_reads()
        text += "".join(
            f"\n  SHORT READ {topic}: {seen} of {stored} stored messages"
            for topic, (seen, stored) in short.items()
        )
        if self.options.summary_file and write:
            document = {
                "bag": str(self.bag.path),
                "consistency": self.bag.consistency.verdict(),
                "findings": [str(f) for f in self.bag.consistency.findings],
                "stored": {t: self.bag.topics[t].count for t in self.topics},
                "short_reads": {t: {"read": a, "stored": b} for t, (a, b) in short.items()},
                "release_stamp_ns": None if self.release is None else self.release.stamp_ns,
                "release_state": None if self.release_state is None else dict(
                    zip(self.release_state.names, self.release_state.position.tolist(),
                        strict=True)
                ),
                "rig": None if self.rig is None else {
                    "file": self.options.rig,
                    "name": self.rig.name,
                    "registration": "registered from this bag" if self.registered_here
                    else "stored in the rig",
                    "read_through_rig": sorted(self.rig.topics()),
                    "segments": None if self.rig.registration is None
                    else self.rig.registration.to_dict(),
                },
                "not_measured": self.unmeasured_reason(),
                **self.player.stats.as_dict(),
            }
            write_text(
                self.options.summary_file,
                json.dumps(document, indent=2) + "\n",
                overwrite=self.options.overwrite,
            )
        return text

    def short_reads(self) -> dict[str, tuple[int, int]]:
        """Topics of which a full pass read fewer messages than the storage holds."""
        assert self.player is not None
        stats = self.player.stats
        short: dict[str, tuple[int, int]] = {}
        if self._full_pass():
            for topic in self.topics:
                counts = stats.topics.get(topic)
                seen = 0 if counts is None else counts.published + sum(counts.skipped.values())
                if seen != self.bag.topics[topic].count:
                    short[topic] = (seen, self.bag.topics[topic].count)
        return short

    def raise_priority(self, warn: Callable[[str], None]) -> None:
        """Run the calling (replay) thread under SCHED_FIFO when ``realtime_priority`` asks.

        Other threads keep normal scheduling, so a loaded machine delays /clock and the
        measurements, not the deadlines. Needs CAP_SYS_NICE; without it ``warn`` says so."""
        priority = self.options.realtime_priority
        if priority <= 0:
            return
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
        except (OSError, ValueError) as exc:
            warn(f"realtime_priority {priority} not applied: {exc}")

    def _full_pass(self) -> bool:
        """The replay read the whole bag once, start to end (no window, seek or loop)."""
        assert self.player is not None
        stats = self.player.stats
        return (
            self.window.end_ns is None
            and self.window.begin_ns == self.bag_start_ns
            and not stats.events.get("seek")
            and not stats.events.get("loop")
            and self.player.completed
        )

    def close(self) -> None:
        """Close the bag."""
        self.bag.close()
