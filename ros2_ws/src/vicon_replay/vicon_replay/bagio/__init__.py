"""ROS-free bag core of vicon_replay, built on rosbags.

:class:`~vicon_replay.bagio.bag.Bag` opens rosbag2 (sqlite3, mcap; metadata 1-9; split;
zstd-compressed) and ROS 1 bags, reports where ``metadata.yaml`` disagrees with the storage
(:mod:`~vicon_replay.bagio.consistency`), and streams the stored CDR bytes in log-time order.
"""

from vicon_replay.bagio.bag import Bag, BagMessage, TopicInfo, normalize_msgtype
from vicon_replay.bagio.consistency import ConsistencyReport, Finding, Kind
from vicon_replay.bagio.errors import (
    BagError,
    BagFormatError,
    InconsistentBagError,
    MissingTopicError,
    UnsupportedSerializationError,
)
from vicon_replay.bagio.selection import parse_remaps, select_topics

__all__ = [
    "Bag",
    "BagError",
    "BagFormatError",
    "BagMessage",
    "ConsistencyReport",
    "Finding",
    "InconsistentBagError",
    "Kind",
    "MissingTopicError",
    "TopicInfo",
    "UnsupportedSerializationError",
    "normalize_msgtype",
    "parse_remaps",
    "select_topics",
]
