"""``vicon_bag_check``: a bag's topics, counts and consistency verdict, before replaying it.

Usage: ``vicon_bag_check BAG [--topics T ...] [--regex RE] [--deep] [--strict]``, or
``vicon_bag_check --repair BAG [--force]`` to rebuild a recording that was killed or ran out of
disk (no mcap footer, no or stale ``metadata.yaml``) from its complete chunks, as
``ros2 bag reindex`` does; one line says what was recovered and what was lost, the damaged
original is kept as ``BAG.damaged`` (``--force`` replaces an earlier one).

Exit status: 0 when ``metadata.yaml`` and the storage agree, 2 when they disagree (the bag is
still replayable from its storage; the findings say what plain rosbags would hide), 1 when the
bag cannot be replayed (the error names the file and the reason).
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from collections.abc import Sequence

from origami_msgs_py.bagio import Bag, BagError, select_topics
from origami_msgs_py.bagio.reindex import reindex_bag
from origami_msgs_py.output_files import OutputError

EXIT_OK, EXIT_REFUSED, EXIT_INCONSISTENT = 0, 1, 2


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
            read: Counter[str] = Counter()
            if deep:
                read.update(m.topic for m in bag.messages(selected))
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
