"""Sweep results on disk: Parquet parts written as tasks finish, one table at the end.

Layout of an output folder::

    <out>/manifest.json        sweep name, fingerprint, source, units, metrics, row count
    <out>/parts/part-*.parquet one file per finished task (written to a temporary name, then
                               renamed: a part is either whole or absent)
    <out>/runs.parquet         every finished row, one per run id, sorted by index (rewritten,
                               atomically, at the end of every session, interrupted or not);
                               its schema metadata carries the provenance (``provenance/*``)

A session that dies (Ctrl-C, SIGKILL, a lost cluster) loses at most the tasks in flight;
``--resume`` reads the parts, skips every run id they hold and runs the rest. The fingerprint
guards against resuming a different sweep into the same folder.
"""

from __future__ import annotations

import json
import os
import uuid
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq
from origami_msgs_py.provenance import SYNTHETIC, Provenance, sha256_of

from origami_twin.sweep.design import Run
from origami_twin.sweep.spec import SweepSpec


class ResultStoreError(RuntimeError):
    """An output folder that cannot take these results; the message says what to do."""


def _arrow_type(values: Iterable[Any]) -> pa.DataType:
    values = list(values)
    if all(isinstance(v, bool) for v in values):
        return pa.bool_()
    if all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        return pa.int64()
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return pa.float64()
    return pa.string()


def row_schema(spec: SweepSpec, runs: Sequence[Run]) -> pa.Schema:
    """Column types of the result rows: id, index, parameters, metrics, status, reason, wall."""
    fields = [pa.field("run_id", pa.string()), pa.field("index", pa.int64())]
    for p in spec.parameters:
        kind = _arrow_type(r.values[p.name] for r in runs) if runs else pa.float64()
        meta = {"unit": p.unit or "", "parameter": p.name}
        fields.append(pa.field(p.column, kind, metadata=meta))
    fields += [pa.field(m, pa.float64()) for m in spec.metrics]
    fields += [pa.field("status", pa.string()), pa.field("reason", pa.string()),
               pa.field("run_wall_s", pa.float64())]
    return pa.schema(fields, metadata={"sweep": spec.name, "fingerprint": spec.fingerprint()})


class ResultStore:
    """The output folder of one sweep (see the module docstring)."""

    def __init__(self, out: Path, spec: SweepSpec, runs: Sequence[Run], resume: bool) -> None:
        self.out = Path(out)
        self.parts = self.out / "parts"
        self.schema = row_schema(spec, runs)
        self.final = self.out / "runs.parquet"
        source = Path(spec.source)
        self.provenance = Provenance.of_process(
            source=spec.source,
            source_sha256=sha256_of(source) if source.is_file() else "",
            data=SYNTHETIC,  # every row is a simulation
            model=spec.base.model or "",
            hinge_set=spec.base.hinge_set,
        )
        manifest = self.out / "manifest.json"
        fingerprint = spec.fingerprint()
        if manifest.exists():
            try:
                old = json.loads(manifest.read_text())
            except (OSError, ValueError) as exc:
                raise ResultStoreError(f"{manifest}: unreadable manifest ({exc})") from exc
            if not resume:
                raise ResultStoreError(
                    f"{self.out} already holds results of sweep {old.get('name')!r}: pass "
                    "--resume to continue it, or choose another --out"
                )
            if old.get("fingerprint") != fingerprint:
                raise ResultStoreError(
                    f"{self.out} holds sweep {old.get('name')!r} with fingerprint "
                    f"{old.get('fingerprint')}, but this sweep file's is {fingerprint}: the "
                    "design changed, so its rows cannot be resumed; choose another --out"
                )
        self.parts.mkdir(parents=True, exist_ok=True)
        for stale in self.parts.glob("*.tmp"):
            stale.unlink()  # a part whose write was cut: its rows are not recorded, so rerun
        doc = {
            "name": spec.name,
            "description": spec.description,
            "source": spec.source,
            "fingerprint": fingerprint,
            "method": spec.method,
            "seed": spec.seed,
            "rows": len(runs),
            "parameters": {p.column: {"name": p.name, "unit": p.unit} for p in spec.parameters},
            "metrics": list(spec.metrics),
        }
        _atomic_write_bytes(manifest, json.dumps(doc, indent=2).encode())

    def part_files(self) -> list[Path]:
        """The finished parts, sorted by name."""
        return sorted(self.parts.glob("part-*.parquet"))

    def read_rows(self) -> pa.Table:
        """Every recorded row, one per run id (the first part that holds it), sorted by index."""
        tables = []
        for path in self.part_files():
            try:
                tables.append(pq.read_table(path, schema=self.schema))
            except (OSError, pa.ArrowException) as exc:
                raise ResultStoreError(
                    f"{path}: unreadable result part ({exc}); delete it to rerun its rows"
                ) from exc
        if not tables:
            return self.schema.empty_table()
        table = pa.concat_tables(tables)
        ids = table.column("run_id").to_pylist()
        seen: set[str] = set()
        keep = [not (i in seen or seen.add(i)) for i in ids]
        table = table.filter(pa.array(keep))
        return table.sort_by("index")

    def finished(self) -> set[str]:
        """Run ids already recorded."""
        return set(self.read_rows().column("run_id").to_pylist())

    def write(self, rows: Sequence[dict[str, Any]]) -> Path:
        """Record the rows of one finished task as a new part (atomically)."""
        table = pa.Table.from_pylist(list(rows), schema=self.schema)
        first = min(r["index"] for r in rows)
        path = self.parts / f"part-{first:06d}-{len(rows)}-{uuid.uuid4().hex[:8]}.parquet"
        tmp = path.with_suffix(".tmp")
        pq.write_table(table, tmp)
        _fsync_rename(tmp, path)
        return path

    def consolidate(self) -> pa.Table:
        """Write ``runs.parquet`` from the parts (atomically) and return its table."""
        table = self.read_rows()
        metadata = {**(table.schema.metadata or {}), **self.provenance.as_metadata()}
        table = table.replace_schema_metadata(metadata)
        tmp = self.final.with_suffix(".tmp")
        pq.write_table(table, tmp)
        _fsync_rename(tmp, self.final)
        return table


def _fsync_rename(tmp: Path, path: Path) -> None:
    with tmp.open("rb") as fh:
        os.fsync(fh.fileno())
    tmp.replace(path)


def _atomic_write_bytes(path: Path, data: bytes) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_bytes(data)
    _fsync_rename(tmp, path)
