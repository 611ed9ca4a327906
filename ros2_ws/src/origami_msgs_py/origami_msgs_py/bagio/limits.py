"""Stated limits of the bag reader, and the checks that apply them before anything is allocated.

A bag is untrusted input: a corrupt length field must not become a multi-gigabyte allocation,
and a few kilobytes of zstd must not become gigabytes on disk or in memory. Every size that
rosbags would trust is checked here first, against the file's own size and these limits:

* :func:`check_layout` walks the record headers of an ``.mcap`` or ROS 1 ``.bag`` file (9 or 8
  bytes per record, no payload read) and refuses a record that claims more bytes than the file
  holds, or a chunk that claims to decompress beyond :data:`MAX_CHUNK_BYTES`;
* :func:`zstd_limit` is the most a zstd payload of a given size may decompress to
  (:data:`MAX_ZSTD_RATIO` times its size, at least :data:`MIN_ZSTD_LIMIT_BYTES`, at most
  :data:`MAX_DECOMPRESSED_FILE_BYTES` for a file or :data:`MAX_MESSAGE_BYTES` for one message);
  :func:`decompress_bounded` and :func:`decompress_file_bounded` stop and refuse at the limit,
  having written or allocated at most the limit (plus one block of 128 KiB);
* rosbags decompresses mcap chunks with an unbounded ``zstd.decompress``: :func:`install`
  replaces that entry of its decompressor table by one bounded to the chunk's declared size.
"""

from __future__ import annotations

import struct
import sys
from pathlib import Path
from typing import BinaryIO

from rosbags.rosbag2 import storage_mcap

from origami_msgs_py.bagio.errors import BagFormatError

if sys.version_info >= (3, 14):  # pragma: no cover
    from compression import zstd
else:
    from backports import zstd

MAX_METADATA_BYTES = 16 * 2**20
"""Largest ``metadata.yaml`` parsed (bytes); real ones are a few kB per topic."""
MAX_CHUNK_BYTES = 512 * 2**20
"""Largest decompressed mcap / ROS 1 chunk accepted (bytes); rosbag2 writes 0.75-4 MiB chunks."""
MAX_MESSAGE_BYTES = 512 * 2**20
"""Largest decompressed message accepted (bytes), in zstd MESSAGE mode."""
MAX_DECOMPRESSED_FILE_BYTES = 64 * 2**30
"""Largest decompressed storage file accepted (bytes), in zstd FILE mode."""
MAX_ZSTD_RATIO = 1000
"""Largest decompressed / compressed size ratio accepted; bag payloads compress 2-50x, a
decompression bomb 10^4-10^6x."""
MIN_ZSTD_LIMIT_BYTES = 16 * 2**20
"""A zstd payload may always decompress to this many bytes, whatever its ratio."""
_BLOCK = 2**17

MCAP_MAGIC = b"\x89MCAP0\r\n"
ROS1_MAGIC = b"#ROSBAG V2.0\n"
_MCAP_CHUNK, _MCAP_FOOTER = 0x06, 0x02


def zstd_limit(compressed_bytes: int, ceiling: int) -> int:
    """Most bytes a zstd payload of ``compressed_bytes`` may decompress to (see the module)."""
    return min(ceiling, max(MIN_ZSTD_LIMIT_BYTES, MAX_ZSTD_RATIO * compressed_bytes))


def decompress_bounded(data: bytes, limit: int, where: str) -> bytes:
    """``data`` (one or more zstd frames) decompressed; refuses output beyond ``limit`` bytes."""
    out = bytearray()
    rest = data
    try:
        while rest:
            decompressor = zstd.ZstdDecompressor()
            out += decompressor.decompress(rest, max_length=limit + 1 - len(out))
            if len(out) > limit:
                raise BagFormatError(
                    f"{where}: zstd payload of {len(data)} bytes decompresses beyond the "
                    f"limit of {limit} bytes (a decompression bomb or a corrupt frame)"
                )
            if not decompressor.eof:
                raise BagFormatError(f"{where}: truncated zstd frame ({len(data)} bytes)")
            rest = decompressor.unused_data
    except zstd.ZstdError as exc:
        raise BagFormatError(f"{where}: corrupt zstd payload: {exc}") from exc
    return bytes(out)


def decompress_file_bounded(source: Path, target: Path) -> int:
    """Stream-decompress a zstd FILE-compressed ``source`` into ``target``; bytes written.

    Refuses before writing when the first frame declares a size beyond :func:`zstd_limit` of
    the file's size, and once the output passes that limit otherwise, so a bomb writes at most
    the limit to disk (the caller's temp directory drops the partial file).
    """
    try:
        limit = zstd_limit(source.stat().st_size, MAX_DECOMPRESSED_FILE_BYTES)
        with source.open("rb") as raw:
            declared = zstd.get_frame_info(raw.read(18)).decompressed_size
        if declared is not None and declared > limit:
            raise BagFormatError(
                f"{source}: zstd frame declares {declared} bytes decompressed; the limit is "
                f"{limit} ({MAX_ZSTD_RATIO}x the file's size)"
            )
        written = 0
        with source.open("rb") as raw, zstd.open(raw, "rb") as src, target.open("wb") as dst:
            while block := src.read(_BLOCK):
                written += len(block)
                if written > limit:
                    raise BagFormatError(
                        f"{source}: decompresses beyond the limit of {limit} bytes "
                        f"({MAX_ZSTD_RATIO}x its size; a decompression bomb or a corrupt file)"
                    )
                dst.write(block)
        return written
    except BagFormatError:
        raise
    except (OSError, EOFError, zstd.ZstdError) as exc:
        raise BagFormatError(f"{source}: cannot decompress (zstd): {exc or type(exc).__name__}") from exc


def check_layout(path: Path, storage_id: str) -> None:
    """Refuse an ``.mcap`` or ROS 1 file whose record lengths do not fit the file (see module)."""
    if storage_id not in ("mcap", "rosbag1"):
        return
    try:
        size = path.stat().st_size
        with path.open("rb") as handle:
            if storage_id == "mcap":
                _check_mcap(handle, size, path)
            else:
                _check_ros1(handle, size, path)
    except OSError as exc:
        raise BagFormatError(f"{path}: cannot read: {exc}") from exc
    except struct.error as exc:
        raise BagFormatError(f"{path}: truncated record header ({exc})") from exc


def _check_mcap(handle: BinaryIO, size: int, path: Path) -> None:
    if handle.read(8) != MCAP_MAGIC:
        raise BagFormatError(f"{path}: not an mcap file (no MCAP0 magic)")
    offset = 8
    while offset < size - 8:
        handle.seek(offset)
        opcode, length = struct.unpack("<BQ", handle.read(9))
        body = offset + 9
        if length > size - body:
            raise BagFormatError(
                f"{path}: record 0x{opcode:02x} at offset {offset} claims {length} bytes; "
                f"only {size - body} remain (truncated or corrupt)"
            )
        if opcode == _MCAP_CHUNK:
            _, _, uncompressed, _ = struct.unpack("<QQQI", handle.read(28))
            if uncompressed > MAX_CHUNK_BYTES:
                raise BagFormatError(
                    f"{path}: chunk at offset {offset} claims {uncompressed} bytes decompressed; "
                    f"the limit is {MAX_CHUNK_BYTES}"
                )
        if opcode == _MCAP_FOOTER:
            return
        offset = body + length
    raise BagFormatError(f"{path}: no mcap footer (truncated file: try vicon_bag_check --repair)")


def _check_ros1(handle: BinaryIO, size: int, path: Path) -> None:
    if handle.read(len(ROS1_MAGIC)) != ROS1_MAGIC:
        raise BagFormatError(f"{path}: not a ROS 1 bag (no '#ROSBAG V2.0' line)")
    offset = len(ROS1_MAGIC)
    while offset < size:
        handle.seek(offset)
        (header_len,) = struct.unpack("<I", handle.read(4))
        if header_len > size - offset - 4:
            raise BagFormatError(
                f"{path}: record header at offset {offset} claims {header_len} bytes; "
                f"only {size - offset - 4} remain (truncated or corrupt)"
            )
        header = handle.read(header_len)
        (data_len,) = struct.unpack("<I", handle.read(4))
        data_at = offset + 8 + header_len
        if data_len > size - data_at:
            raise BagFormatError(
                f"{path}: record data at offset {data_at} claims {data_len} bytes; "
                f"only {size - data_at} remain (truncated or corrupt)"
            )
        fields = _ros1_fields(header)
        if fields.get("op") == b"\x05" and len(fields.get("size", b"")) == 4:
            (uncompressed,) = struct.unpack("<I", fields["size"])
            if uncompressed > MAX_CHUNK_BYTES:
                raise BagFormatError(
                    f"{path}: chunk at offset {offset} claims {uncompressed} bytes decompressed; "
                    f"the limit is {MAX_CHUNK_BYTES}"
                )
        offset = data_at + data_len


def _ros1_fields(header: bytes) -> dict[str, bytes]:
    """``name=value`` fields of a ROS 1 record header (malformed fields are skipped)."""
    fields: dict[str, bytes] = {}
    at = 0
    while at + 4 <= len(header):
        (length,) = struct.unpack_from("<I", header, at)
        field = header[at + 4 : at + 4 + length]
        name, sep, value = field.partition(b"=")
        if sep:
            fields[name.decode("latin-1")] = value
        at += 4 + length
    return fields


def _bounded_chunk(data: bytes, size: int) -> bytes:
    """rosbags' chunk decompressor, bounded to the chunk's declared (and checked) size."""
    return decompress_bounded(data, min(size, MAX_CHUNK_BYTES), "mcap chunk")


def install() -> None:
    """Bound rosbags' mcap chunk decompression (idempotent; see the module docstring)."""
    storage_mcap.DECOMPRESSORS["zstd"] = _bounded_chunk
