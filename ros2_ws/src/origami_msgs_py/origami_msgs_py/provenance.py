"""Provenance: what an output was made from, written into every output the suite produces.

One record, :class:`Provenance`, says which trial a result comes from (its path and SHA-256),
whether that trial is synthetic or measured, which model file and hinge set (or calibration
file) predicted it, the software version and the command line. Every writer carries it in its
format's own metadata slot, as strings:

=====================  ===================================================================
comparison bag         ``metadata.yaml`` ``custom_data`` (keys ``provenance/<field>``)
``summary.json``       a ``"provenance"`` object
``.rrd``               the recording property ``provenance`` (one text value per field)
CSV                    leading ``# provenance/<field>: <value>`` comment lines
NPZ                    the array ``provenance`` (a JSON string)
Parquet                schema metadata (keys ``provenance/<field>``)
=====================  ===================================================================

The SHA-256 of a bag directory is taken over its storage files and ``metadata.yaml`` in name
order (each file's name, then its bytes), so a re-labelled bag has another checksum.
"""

from __future__ import annotations

import hashlib
import json
import shlex
import sys
from dataclasses import asdict, dataclass, fields, replace
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from typing import Any

import yaml

PACKAGES = ("origami_msgs_py", "origami_sim", "vicon_replay", "origami_twin")
"""The suite's packages, whose versions make up :func:`software_version`."""
PREFIX = "provenance/"
"""Key prefix in flat string metadata (bag custom_data, Parquet, CSV comments)."""
SYNTHETIC, MEASURED, UNKNOWN = "synthetic", "measured", "unknown"
CHUNK_BYTES = 1 << 20


@dataclass(frozen=True)
class Provenance:
    """What an output was made from (every field a string; "" where not applicable).

    Attributes:
        source: The source trial (bag directory or motion-capture file), or what fed a live
            comparison (e.g. ``live ROS graph``).
        source_sha256: SHA-256 of the source (see the module docstring), "" when not a file.
        data: ``synthetic``, ``measured`` or ``unknown``.
        model: Model file of the prediction ("" = the shipped prototype model).
        hinge_set: Fold 4-3 hinge set name, or the calibration (coefficient) file.
        software_version: Versions of the suite's packages.
        command_line: The command that produced the output.
        created_utc: ISO 8601 UTC time the record was made.
    """

    source: str = ""
    source_sha256: str = ""
    data: str = UNKNOWN
    model: str = ""
    hinge_set: str = ""
    software_version: str = ""
    command_line: str = ""
    created_utc: str = ""

    @classmethod
    def of_process(cls, **overrides: str) -> Provenance:
        """This process's version and command line, plus ``overrides`` (field=value)."""
        base = cls(
            software_version=software_version(),
            command_line=shlex.join(sys.argv),
            created_utc=datetime.now(UTC).isoformat(timespec="seconds"),
        )
        return replace(base, **overrides)

    @classmethod
    def of_trial(
        cls, source: str | Path, model: str | Path | None = None, hinge_set: str | None = None
    ) -> Provenance:
        """The provenance of a result computed from the trial at ``source``."""
        path = Path(source)
        return cls.of_process(
            source=str(path),
            source_sha256=sha256_of(path) if path.exists() else "",
            data=data_kind(path),
            model=str(model or ""),
            hinge_set=str(hinge_set or ""),
        )

    def as_dict(self) -> dict[str, str]:
        """Field name -> value."""
        return asdict(self)

    def as_metadata(self) -> dict[str, str]:
        """Flat ``provenance/<field>`` -> value strings (bag custom_data, Parquet metadata)."""
        return {PREFIX + key: value for key, value in asdict(self).items()}

    def as_json(self) -> str:
        """The record as a compact JSON object."""
        return json.dumps(asdict(self), sort_keys=True, separators=(",", ":"))

    def csv_header(self) -> str:
        """``# provenance/<field>: <value>`` lines (newlines in values folded to spaces)."""
        return "".join(
            f"# {key}: {' '.join(value.split())}\n" for key, value in self.as_metadata().items()
        )

    def markdown(self) -> str:
        """A Markdown bullet list of the fields, escaped (for the Rerun summary view)."""
        rows = [(f.name.replace("_", " "), getattr(self, f.name)) for f in fields(self)]
        return "\n".join(f"- **{name}**: {escape_markdown(value or '-')}" for name, value in rows)

    @classmethod
    def from_metadata(cls, values: dict[str, Any]) -> Provenance:
        """Inverse of :meth:`as_metadata` (unknown keys ignored, missing ones empty)."""
        names = {f.name for f in fields(cls)}
        return cls(
            **{
                key[len(PREFIX) :]: str(value)
                for key, value in values.items()
                if key.startswith(PREFIX) and key[len(PREFIX) :] in names
            }
        )


def escape_markdown(text: str) -> str:
    """``text`` with every inline Markdown-active character backslash-escaped (``|``, ``*``,
    ``_``, ``[``, ``<``, ...) and newlines folded, so a generated table cell, list item or
    heading renders as written (generated lines never start with a block marker)."""
    active = set("\\`*_{}[]<>#|~")
    return "".join("\\" + c if c in active else c for c in str(text)).replace("\n", " ")


def software_version() -> str:
    """``origami_msgs_py 0.1.0, origami_sim 0.1.0, ...`` (``?`` for a package not installed)."""
    parts = []
    for package in PACKAGES:
        try:
            parts.append(f"{package} {metadata.version(package)}")
        except metadata.PackageNotFoundError:
            parts.append(f"{package} ?")
    return ", ".join(parts)


def sha256_of(path: str | Path) -> str:
    """SHA-256 (hex) of a file, or of a bag directory's files (see the module docstring)."""
    path = Path(path)
    digest = hashlib.sha256()
    files = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
    for file in files:
        if path.is_dir():
            digest.update(file.relative_to(path).as_posix().encode() + b"\0")
        with file.open("rb") as fh:
            while chunk := fh.read(CHUNK_BYTES):
                digest.update(chunk)
    return digest.hexdigest()


def custom_data(bag: str | Path) -> dict[str, str]:
    """A rosbag2 bag's ``custom_data`` (empty when it has none or is not a bag directory)."""
    meta = Path(bag) / "metadata.yaml"
    if not meta.is_file():
        return {}
    info = (yaml.safe_load(meta.read_text()) or {}).get("rosbag2_bagfile_information", {})
    return {str(k): str(v) for k, v in dict(info.get("custom_data") or {}).items()}


def data_kind(source: str | Path) -> str:
    """``synthetic`` when the source says so (bag custom_data ``synthetic: "true"``),
    ``measured`` for any other existing file or bag, ``unknown`` otherwise."""
    path = Path(source)
    if not path.exists():
        return UNKNOWN
    label = custom_data(path)
    if label.get("synthetic", "").lower() == "true":
        return SYNTHETIC
    return MEASURED
