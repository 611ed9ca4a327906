"""Read a comparison ``.rrd`` back into numpy, with ``rerun.chunk.RrdReader`` (rerun-sdk 0.41).

For checks and offline analysis: every entity with its components as arrays indexed by the
``bag_time`` timeline (integer ns). Values are in the file's display units (deg, mm; see
:mod:`origami_sim.compare.rerun_log`).

A truncated file (a comparator killed, a full disk) has no footer and ends in a cut frame; the
reader refuses it whole. :func:`read_rrd` then keeps the complete frames (an ``.rrd`` is a
12-byte stream header and frames of ``kind`` u64, ``length`` u64 and a payload), reads those,
and warns with what was lost (:attr:`RrdContents.lost_bytes`).
"""

from __future__ import annotations

import os
import struct
import tempfile
import warnings
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from rerun.chunk import RrdReader

from origami_sim.compare.rerun_log import TIMELINE


@dataclass
class RrdContents:
    """Temporal and static components of one recording in an ``.rrd`` file."""

    temporal: dict[tuple[str, str], list[tuple[NDArray[np.int64], list[object]]]] = field(
        default_factory=lambda: defaultdict(list)
    )
    static: dict[tuple[str, str], object] = field(default_factory=dict)
    blueprints: int = 0
    lost_bytes: int = 0
    """Bytes of a truncated file that could not be read (0 for a complete file)."""

    @property
    def entities(self) -> set[str]:
        """Every entity path holding data."""
        return {e for e, _ in self.temporal} | {e for e, _ in self.static}

    def series(self, entity: str, component: str) -> tuple[NDArray[np.int64], list[object]]:
        """``(bag_time ns, values)`` of a temporal component, sorted by time."""
        parts = self.temporal.get((entity, component))
        if not parts:
            raise KeyError(f"no temporal {component!r} on {entity!r}")
        times = np.concatenate([t for t, _ in parts])
        values = [v for _, vs in parts for v in vs]
        order = np.argsort(times, kind="stable")
        return times[order], [values[i] for i in order]

    def scalars(self, entity: str) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        """``(bag_time ns, values)`` of a Scalars entity (one value per row)."""
        times, values = self.series(entity, "Scalars:scalars")
        return times, np.array([v[0] for v in values], dtype=np.float64)


STREAM_HEADER = b"RRF2"
STREAM_HEADER_BYTES = 12
FRAME_HEADER = struct.Struct("<QQ")
END_FRAME = 0


class TruncatedRrdWarning(UserWarning):
    """An ``.rrd`` file was cut short; only its complete frames were read."""


def read_rrd(path: str | Path) -> RrdContents:
    """Load the first recording of ``path``; ``ValueError`` names the file when it cannot.

    A truncated file gives the rows of its complete frames and a :class:`TruncatedRrdWarning`.
    """
    try:
        return _read(path)
    except ValueError as error:
        intact = _intact_length(Path(path))
        if intact is None:
            raise
        lost = os.path.getsize(path) - intact
        with tempfile.TemporaryDirectory(prefix="rrd-read-") as folder:
            prefix = Path(folder) / "intact.rrd"
            with open(path, "rb") as source, open(prefix, "wb") as target:
                target.write(source.read(intact))
            try:
                contents = _read(prefix)
            except ValueError:
                raise error from None
        contents.lost_bytes = lost
        warnings.warn(
            f"{path}: truncated .rrd; read its {intact} intact bytes, lost the last {lost}",
            TruncatedRrdWarning,
            stacklevel=2,
        )
        return contents


def _intact_length(path: Path) -> int | None:
    """Bytes of ``path`` up to its last complete data frame (before an end frame whose footer
    may be cut), None when there is no such frame or the file is not an ``.rrd``."""
    try:
        with open(path, "rb") as stream:
            data = stream.read()
    except OSError:
        return None
    if not data.startswith(STREAM_HEADER) or len(data) < STREAM_HEADER_BYTES:
        return None
    at = STREAM_HEADER_BYTES
    while at + FRAME_HEADER.size <= len(data):
        kind, length = FRAME_HEADER.unpack_from(data, at)
        if kind == END_FRAME or at + FRAME_HEADER.size + length > len(data):
            break
        at += FRAME_HEADER.size + length
    return None if at == STREAM_HEADER_BYTES else at


def _read(path: str | Path) -> RrdContents:
    try:
        with warnings.catch_warnings():  # "no footer/manifest": a file cut short, handled above
            warnings.filterwarnings("ignore", message="RRD file has no footer")
            reader = RrdReader(path)
        contents = RrdContents(blueprints=len(reader.blueprints()))
        chunks = list(reader.stream())
    except Exception as error:  # the bindings raise several types; name the file
        raise ValueError(f"{path}: not a readable .rrd file ({error})") from error
    for chunk in chunks:
        batch = chunk.to_record_batch()
        names = [n for n in batch.schema.names if ":" in n]  # components, e.g. Scalars:scalars
        if chunk.is_static:
            for name in names:
                contents.static[(chunk.entity_path, name)] = batch.column(name).to_pylist()[-1]
            continue
        if TIMELINE not in batch.schema.names:
            continue
        times = batch.column(TIMELINE).cast("int64").to_numpy()
        for name in names:
            contents.temporal[(chunk.entity_path, name)].append(
                (times, batch.column(name).to_pylist())
            )
    return contents
