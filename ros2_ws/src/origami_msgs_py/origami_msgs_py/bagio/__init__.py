"""The one bag reader of the suite (ROS-free), built on rosbags: every tool reads bags through it.

:class:`~origami_msgs_py.bagio.reader.Bag` opens rosbag2 (sqlite3, mcap; metadata 1-9; split;
zstd-compressed) and ROS 1 bags, reports where ``metadata.yaml`` disagrees with the storage
(:mod:`~origami_msgs_py.bagio.consistency`), and streams the stored CDR bytes in log-time order.
"""

from origami_msgs_py.bagio.consistency import ConsistencyReport, Finding, Kind
from origami_msgs_py.bagio.errors import (
    BagError,
    BagFormatError,
    InconsistentBagError,
    MissingTopicError,
    UnsupportedSerializationError,
)
from origami_msgs_py.bagio.reader import Bag, BagMessage, TopicInfo, normalize_msgtype
from origami_msgs_py.bagio.selection import parse_remaps, select_topics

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
