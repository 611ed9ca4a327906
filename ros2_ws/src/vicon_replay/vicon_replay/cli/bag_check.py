"""``vicon_bag_check``: a bag's topics, counts and consistency verdict, before replaying it.

Usage: ``vicon_bag_check BAG [--topics T ...] [--regex RE] [--deep] [--strict]``, or
``vicon_bag_check --repair BAG [--force]`` to rebuild a recording that was killed or ran out of
disk (no mcap footer, no or stale ``metadata.yaml``) from its complete chunks, as
``ros2 bag reindex`` does; one line says what was recovered and what was lost, the damaged
original is kept as ``BAG.damaged`` (``--force`` replaces an earlier one).

``--deep`` reads and decodes every selected message: a read that yields a different number of
messages than the storage index is an error; poses (``TransformStamped``, ``PoseStamped``,
``MarkerArray`` markers) with a non-finite coordinate or a quaternion not of unit norm (within
:data:`QUATERNION_NORM_TOLERANCE`), and header stamps that go backwards within a topic, are
reported as defects; a message that does not decode as its recorded type is an error.

Exit status: 0 when ``metadata.yaml`` and the storage agree (and ``--deep`` found nothing), 2 when
they disagree or ``--deep`` found defects (the bag is still replayable from its storage; the
findings say what plain rosbags would hide or what is wrong in the data), 1 when the bag cannot
be replayed (the error names the file and the reason).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections import Counter, defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from origami_msgs_py.bagio import Bag, BagError, BagMessage, select_topics
from origami_msgs_py.bagio.reindex import reindex_bag
from origami_msgs_py.convert import deserialize, stamp_to_ns, typestore
from origami_msgs_py.output_files import OutputError

EXIT_OK, EXIT_REFUSED, EXIT_INCONSISTENT = 0, 1, 2
QUATERNION_NORM_TOLERANCE = 1e-3
"""Largest | |q| - 1 | of a recorded orientation accepted as a unit quaternion."""


@dataclass
class DeepScan:
    """What a full decode of a bag's messages found, per topic.

    Attributes:
        read: Messages read per topic.
        bad_poses: Messages with a non-finite or non-unit pose, per topic.
        backwards: Messages whose header stamp is earlier than the previous one's, per topic.
        undecodable: Messages that do not decode as the topic's type, per topic.
        not_decoded: Topics whose type the type store does not know (read, not decoded).
        first_bad: Per topic, the log time (ns) of its first defective message.
    """

    read: Counter[str] = field(default_factory=Counter)
    bad_poses: Counter[str] = field(default_factory=Counter)
    backwards: Counter[str] = field(default_factory=Counter)
    undecodable: Counter[str] = field(default_factory=Counter)
    not_decoded: set[str] = field(default_factory=set)
    first_bad: dict[str, int] = field(default_factory=dict)

    def defects(self) -> list[str]:
        """One line per topic and kind of defect found."""
        lines = []
        for what, counter in (
            ("non-finite or non-unit poses", self.bad_poses),
            ("header stamps going backwards", self.backwards),
        ):
            lines += [
                f"{topic}: {n} messages with {what} (first at log time {self.first_bad[topic]} ns)"
                for topic, n in sorted(counter.items())
            ]
        return lines


def _poses(msg: Any) -> Iterable[tuple[Any, Any]]:
    """(position, orientation) pairs of a decoded message that carries poses."""
    if hasattr(msg, "transform"):
        yield msg.transform.translation, msg.transform.rotation
    elif hasattr(msg, "pose") and hasattr(msg.pose, "orientation"):
        yield msg.pose.position, msg.pose.orientation
    elif hasattr(msg, "markers"):
        for marker in msg.markers:
            yield marker.pose.position, marker.pose.orientation


def _bad_pose(position: Any, rotation: Any) -> bool:
    values = (position.x, position.y, position.z, rotation.x, rotation.y, rotation.z, rotation.w)
    if not all(math.isfinite(v) for v in values):
        return True
    return abs(math.sqrt(sum(v * v for v in values[3:])) - 1.0) > QUATERNION_NORM_TOLERANCE


def _header_stamp(msg: Any) -> int | None:
    if hasattr(msg, "header"):
        return stamp_to_ns(msg.header.stamp)
    markers = getattr(msg, "markers", None)
    if markers:
        return stamp_to_ns(markers[0].header.stamp)
    return None


def deep_scan(messages: Iterable[BagMessage], msgtypes: dict[str, str]) -> DeepScan:
    """Decode every message (``msgtypes``: topic -> type) and collect what :class:`DeepScan` holds."""
    scan = DeepScan()
    known = set(typestore().fielddefs)
    last_stamp: dict[str, int] = defaultdict(lambda: -(2**63))
    for message in messages:
        topic = message.topic
        scan.read[topic] += 1
        msgtype = msgtypes[topic]
        if msgtype not in known:
            scan.not_decoded.add(topic)
            continue
        try:
            msg = deserialize(message.data, msgtype)
            bad = any(_bad_pose(p, q) for p, q in _poses(msg))
            stamp = _header_stamp(msg)
        except Exception:  # rosbags' CDR decoder: struct, index, value and unicode errors
            scan.undecodable[topic] += 1
            continue
        if bad:
            scan.bad_poses[topic] += 1
            scan.first_bad.setdefault(topic, message.stamp_ns)
        if stamp is not None:
            if stamp < last_stamp[topic]:
                scan.backwards[topic] += 1
                scan.first_bad.setdefault(topic, message.stamp_ns)
            last_stamp[topic] = max(stamp, last_stamp[topic])
    return scan


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="vicon_bag_check", description=__doc__.split("\n")[0])
    parser.add_argument("bag", help="bag directory, storage file (.mcap, .db3) or ROS 1 .bag")
    parser.add_argument("--topics", nargs="*", default=[], help="topics that must be present")
    parser.add_argument("--regex", default="", help="also list topics matching this regex")
    parser.add_argument(
        "--deep", action="store_true", help="read every message and compare with the storage index"
    )
    parser.add_argument(
        "--strict", action="store_true", help="treat a metadata/storage disagreement as an error"
    )
    parser.add_argument(
        "--repair",
        action="store_true",
        help="rebuild a bag without footer or metadata from its complete chunks, then check it",
    )
    parser.add_argument(
        "--force", action="store_true", help="with --repair: replace an earlier BAG.damaged"
    )
    return parser


def repair_bag(path: str, force: bool) -> int:
    """Rebuild ``path`` from its complete chunks (one line of what was kept); exit status."""
    try:
        print(reindex_bag(path, force=force).line())
    except (BagError, OutputError) as exc:
        print(f"vicon_bag_check: error: {exc}", file=sys.stderr)
        return EXIT_REFUSED
    return EXIT_OK


def check_bag(path: str, topics: Sequence[str], regex: str, *, deep: bool, strict: bool) -> int:
    """Print the report of one bag; returns the exit status."""
    try:
        with Bag(path, strict=strict) as bag:
            selected = select_topics(bag.topics, topics, regex)
            print(f"bag:      {bag.path}")
            print(f"storage:  {bag.storage_id}, {len(bag.files)} file(s)")
            if bag.metadata is not None:
                meta = bag.metadata
                compression = meta.compression_mode or "none"
                print(f"metadata: version {meta.version}, compression {compression}")
            if (span := bag.time_range) is not None:
                print(
                    f"time:     {span[0]} .. {span[1]} ns (log time), "
                    f"{(span[1] - span[0]) / 1e9:.3f} s"
                )
            declared = {t.name: t.count for t in bag.metadata.topics} if bag.metadata else {}
            scan = DeepScan()
            if deep:
                types = {t: bag.topics[t].msgtype for t in selected}
                scan = deep_scan(bag.messages(selected), types)
            read = scan.read
            width = max((len(t) for t in selected), default=5)
            print(f"messages: {sum(bag.topics[t].count for t in selected)} stored")
            for name in selected:
                info = bag.topics[name]
                meta_count = declared.get(name)
                line = f"  {name:<{width}}  {info.msgtype:<45} stored {info.count:>7}"
                line += f"  metadata {meta_count:>7}" if meta_count is not None else "  metadata       -"
                if deep:
                    line += f"  read {read[name]:>7}"
                print(line)
            print(f"verdict:  {bag.consistency.verdict()}")
            for finding in bag.consistency.findings:
                print(f"  - {finding}")
            if deep and (short := [t for t in selected if read[t] != bag.topics[t].count]):
                print(f"error:    read differs from the storage index on {', '.join(short)}")
                return EXIT_REFUSED
            for topic in sorted(scan.not_decoded):
                print(f"note:     {topic}: {bag.topics[topic].msgtype} not decoded (unknown type)")
            if scan.undecodable:
                listed = ", ".join(f"{t} ({n})" for t, n in sorted(scan.undecodable.items()))
                print(f"error:    messages that do not decode as their type: {listed}")
                return EXIT_REFUSED
            if defects := scan.defects():
                print("defects:")
                for line in defects:
                    print(f"  - {line}")
                return EXIT_INCONSISTENT
            if deep:
                print("defects:  none (poses finite and unit, header stamps in order)")
            return EXIT_OK if bag.consistency.consistent else EXIT_INCONSISTENT
    except BagError as exc:
        print(f"refused:  {exc}")
        return EXIT_REFUSED


def main(argv: Sequence[str] | None = None) -> int:
    """Console entry point."""
    args = _parser().parse_args(argv)
    if args.repair and (status := repair_bag(args.bag, args.force)) != EXIT_OK:
        return status
    return check_bag(args.bag, args.topics, args.regex, deep=args.deep, strict=args.strict)


if __name__ == "__main__":
    sys.exit(main())
