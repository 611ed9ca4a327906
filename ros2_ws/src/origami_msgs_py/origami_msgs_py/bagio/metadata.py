"""``metadata.yaml`` of a rosbag2 bag, parsed leniently for every version rosbags reads (1, 3-9).

The metadata is only an index: the storage files are the truth about what a bag holds (see
:mod:`origami_msgs_py.bagio.consistency`). Parsing therefore keeps what is needed to find and
decode the storage (file list, storage plugin, compression) and what is compared with it (per-topic
type, serialization format, offered QoS and message count).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from rosbags.interfaces import Qos
from rosbags.rosbag2.errors import ReaderError
from rosbags.rosbag2.metadata import parse_qos

from origami_msgs_py.bagio.errors import BagFormatError
from origami_msgs_py.bagio.limits import MAX_METADATA_BYTES

METADATA_FILE = "metadata.yaml"
MAX_VERSION = 9
"""Newest ``rosbag2_bagfile_information.version`` understood (what rosbags 0.11 reads)."""


@dataclass(frozen=True)
class MetadataTopic:
    """One entry of ``topics_with_message_count``."""

    name: str
    msgtype: str
    serialization_format: str
    offered_qos: tuple[Qos, ...]
    count: int


@dataclass(frozen=True)
class BagMetadata:
    """The parts of ``metadata.yaml`` that locate, decode and cross-check the storage.

    Attributes:
        path: The ``metadata.yaml`` file.
        version: ``rosbag2_bagfile_information.version``.
        storage_id: Storage plugin (``sqlite3`` or ``mcap``).
        relative_file_paths: Storage files as listed (relative to the bag directory).
        message_count: Total message count claimed.
        start_ns: ``starting_time`` (ns since epoch; INT64_MAX in empty bags).
        duration_ns: ``duration`` (ns).
        compression_mode: ``"file"``, ``"message"`` or ``None``.
        compression_format: ``"zstd"`` or ``None``.
        topics: Per-topic entries, in file order.
        custom_data: The recorder's ``custom_data`` (string keys and values; empty if none).
    """

    path: Path
    version: int
    storage_id: str
    relative_file_paths: tuple[str, ...]
    message_count: int
    start_ns: int
    duration_ns: int
    compression_mode: str | None
    compression_format: str | None
    topics: tuple[MetadataTopic, ...]
    custom_data: dict[str, str] = field(default_factory=dict)


def read_metadata(path: Path) -> BagMetadata:
    """Parse ``path`` (a ``metadata.yaml``); :class:`BagFormatError` names the file and the fault."""
    try:
        if (size := path.stat().st_size) > MAX_METADATA_BYTES:
            raise BagFormatError(
                f"{path}: {size} bytes of bag metadata; the limit is {MAX_METADATA_BYTES}"
            )
        document = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise BagFormatError(f"{path}: cannot read bag metadata: {exc}") from exc
    except (yaml.YAMLError, RecursionError) as exc:
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise BagFormatError(f"{path}: not valid YAML: {reason}") from exc
    try:
        info: dict[str, Any] = document["rosbag2_bagfile_information"]
        if "version" not in info:
            raise BagFormatError(
                f"{path}: no 'version' key: a pre-release (2018) rosbag2 layout that neither "
                "rosbag2 nor rosbags reads"
            )
        version = int(info["version"])
        if not 1 <= version <= MAX_VERSION:
            raise BagFormatError(f"{path}: metadata version {version} is not supported (1-9)")
        mode = str(info.get("compression_mode") or "").lower()
        compression_mode = None if mode in ("", "none") else mode
        compression_format = str(info.get("compression_format") or "") or None
        if compression_mode not in (None, "file", "message"):
            raise BagFormatError(f"{path}: unknown compression mode {mode!r}")
        if compression_mode and compression_format != "zstd":
            raise BagFormatError(
                f"{path}: compression format {compression_format!r} is not supported (zstd only)"
            )
        topics = tuple(_topic(entry) for entry in info.get("topics_with_message_count") or [])
        return BagMetadata(
            path=path,
            version=version,
            storage_id=str(info["storage_identifier"]),
            relative_file_paths=tuple(str(p) for p in info["relative_file_paths"]),
            message_count=int(info["message_count"]),
            start_ns=int(info["starting_time"]["nanoseconds_since_epoch"]),
            duration_ns=int(info["duration"]["nanoseconds"]),
            compression_mode=compression_mode,
            compression_format=compression_format,
            topics=topics,
            custom_data={
                str(k): str(v) for k, v in dict(info.get("custom_data") or {}).items()
            },
        )
    except BagFormatError:
        raise
    except KeyError as exc:
        raise BagFormatError(f"{path}: metadata key {exc} is missing") from exc
    except (TypeError, ValueError, AttributeError, OverflowError, ReaderError) as exc:
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise BagFormatError(f"{path}: invalid bag metadata: {reason}") from exc


def _topic(entry: dict[str, Any]) -> MetadataTopic:
    meta = entry["topic_metadata"]
    return MetadataTopic(
        name=str(meta["name"]),
        msgtype=str(meta["type"]),
        serialization_format=str(meta["serialization_format"]),
        offered_qos=tuple(parse_qos(meta.get("offered_qos_profiles") or [])),
        count=int(entry["message_count"]),
    )
