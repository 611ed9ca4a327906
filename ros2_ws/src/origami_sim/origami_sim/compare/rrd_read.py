"""Read a comparison ``.rrd`` back into numpy, with ``rerun.chunk.RrdReader`` (rerun-sdk 0.41).

For checks and offline analysis: every entity with its components as arrays indexed by the
``bag_time`` timeline (integer ns). Values are in the file's display units (deg, mm; see
:mod:`origami_sim.compare.rerun_log`).
"""

from __future__ import annotations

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


def read_rrd(path: str | Path) -> RrdContents:
    """Load the first recording of ``path``; ``ValueError`` names the file when it cannot."""
    try:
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
