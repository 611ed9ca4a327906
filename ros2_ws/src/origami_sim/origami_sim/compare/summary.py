"""End-of-run summary of a comparison: a console table, a Markdown table and a JSON file.

The metrics dictionary is SI with the unit at the end of each name
(:mod:`origami_sim.compare.metrics`); the tables convert to the units the paper plots in
(deg, mm), the JSON keeps SI and writes NaN as null.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from origami_msgs_py.contract import HINGE_STATE_UNITS, HINGE_STATES, PANELS
from origami_msgs_py.output_files import write_text
from origami_msgs_py.provenance import Provenance, escape_markdown

DEG = 180.0 / math.pi


def _fmt(value: float | None, factor: float = 1.0, digits: int = 3) -> str:
    if value is None or not math.isfinite(value):
        return "-"
    return f"{value * factor:.{digits}f}"


def _label(name: str) -> str:
    fold, state = name.split("/")
    return f"fold {fold.removeprefix('fold_').replace('_', '-')} {state}"


def summary_rows(m: Mapping[str, float]) -> list[tuple[str, list[list[str]]]]:
    """Sections of ``(title, rows)``; the first row of each section is its header."""
    g = m.get
    deployment = [
        ["", "measured", "predicted", "pred - meas"],
        [
            "deployment time (s)",
            _fmt(g("measured/deployment_time_s")),
            _fmt(g("predicted/deployment_time_s")),
            _fmt(g("deployment_time_error_s")),
        ],
        [
            "peak time (s)",
            _fmt(g("measured/peak_time_s")),
            _fmt(g("predicted/peak_time_s")),
            "",
        ],
        [
            "peak theta1 (deg)",
            _fmt(g("measured/peak_theta1_rad"), DEG, 2),
            _fmt(g("predicted/peak_theta1_rad"), DEG, 2),
            "",
        ],
        [
            "overshoot (deg)",
            _fmt(g("measured/overshoot_rad"), DEG, 2),
            _fmt(g("predicted/overshoot_rad"), DEG, 2),
            _fmt(g("overshoot_error_rad"), DEG, 2),
        ],
    ]
    states = [["hinge state", "RMSE", "max |error|", "bias", "samples"]]
    for name in HINGE_STATES:
        unit = HINGE_STATE_UNITS[name]
        shown, factor = ("deg", DEG) if unit == "rad" else ("mm", 1000.0)
        states.append(
            [
                f"{_label(name)} ({shown})",
                _fmt(g(f"{name}/rmse_{unit}"), factor),
                _fmt(g(f"{name}/max_abs_error_{unit}"), factor),
                _fmt(g(f"{name}/mean_error_{unit}"), factor),
                _fmt(g(f"{name}/samples_count"), digits=0),
            ]
        )
    poses = [["panel", "position RMSE (mm)", "max (mm)", "orientation RMSE (deg)", "max (deg)"]]
    for panel in PANELS:
        if f"{panel}/position/rmse_m" in m:
            poses.append(
                [
                    panel,
                    _fmt(g(f"{panel}/position/rmse_m"), 1000.0),
                    _fmt(g(f"{panel}/position/max_abs_error_m"), 1000.0),
                    _fmt(g(f"{panel}/orientation/rmse_rad"), DEG),
                    _fmt(g(f"{panel}/orientation/max_abs_error_rad"), DEG),
                ]
            )
    pairing = [["stream", "exact", "interpolated", "unpaired meas.", "unpaired pred.", "order"]]
    streams = sorted({k.split("/")[1] for k in m if k.startswith("pairs/")})
    for stream in streams:
        pairing.append(
            [stream]
            + [
                _fmt(g(f"pairs/{stream}/{what}_count"), digits=0)
                for what in (
                    "exact",
                    "interpolated",
                    "unpaired_measured",
                    "unpaired_predicted",
                    "out_of_order",
                )
            ]
        )
    sections = [
        ("Deployment (t = 0 at release)", deployment),
        ("Hinge-state residuals, measured - predicted, over the deployment window", states),
    ]
    if len(poses) > 1:
        sections.append(("Panel pose errors", poses))
    if "constraint_violation/max_linear_m" in m:
        sections.append(
            (
                "Predicted closure error at fold 3-2",
                [
                    ["", "max linear (mm)", "max angular (deg)"],
                    [
                        "position level",
                        _fmt(g("constraint_violation/max_linear_m"), 1000.0, 6),
                        _fmt(g("constraint_violation/max_angular_rad"), DEG, 6),
                    ],
                ],
            )
        )
    if len(pairing) > 1:
        sections.append(("Pairing (measured samples are the reference)", pairing))
    return sections


def format_table(metrics: Mapping[str, float], title: str = "Comparison summary") -> str:
    """Plain-text tables for the console."""
    lines = [title, "=" * len(title)]
    for heading, rows in summary_rows(metrics):
        widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
        lines += ["", heading]
        for k, row in enumerate(rows):
            cells = [row[0].ljust(widths[0])] + [
                c.rjust(w) for c, w in zip(row[1:], widths[1:], strict=True)
            ]
            lines.append("  ".join(cells).rstrip())
            if k == 0:
                lines.append("  ".join("-" * w for w in widths))
    return "\n".join(lines)


def format_markdown(metrics: Mapping[str, float], title: str = "Comparison summary") -> str:
    """The same tables in Markdown (for the ``.rrd`` Metrics view), every cell escaped
    (:func:`~origami_msgs_py.provenance.escape_markdown`: ``max |error|`` stays one cell)."""
    lines = [f"# {escape_markdown(title)}"]
    for heading, rows in summary_rows(metrics):
        lines += ["", f"## {escape_markdown(heading)}", ""]
        cells = [[escape_markdown(cell) for cell in row] for row in rows]
        lines.append("| " + " | ".join(cells[0]) + " |")
        lines.append("|" + "---|" * len(cells[0]))
        lines += ["| " + " | ".join(row) + " |" for row in cells[1:]]
    return "\n".join(lines)


def _json_safe(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Mapping):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(v) for v in value]
    return value


def write_json(
    path: str | Path,
    document: Mapping[str, Any],
    overwrite: bool = False,
    sync: bool = True,
    provenance: Provenance | None = None,
) -> Path:
    """Write ``document`` (SI, NaN as null) to ``path`` atomically, with a ``"provenance"``
    object (``provenance``, else this process's version and command line, unless the document
    has one); returns the path.

    Through :mod:`origami_msgs_py.output_files`: a reader never sees a half-written file, an
    existing ``path`` is replaced only with ``overwrite`` (never a symlink or a device node);
    ``sync=False`` for a copy refreshed on a period (no ``fsync``).

    Raises:
        OutputError: ``path`` exists, or cannot be written (disk full, permission).
    """
    document = dict(document)
    if provenance is not None or "provenance" not in document:
        document["provenance"] = (provenance or Provenance.of_process()).as_dict()
    return write_text(path, json.dumps(_json_safe(document), indent=2) + "\n", overwrite, sync)


def comparison_document(
    metrics: Mapping[str, float],
    files: Mapping[str, str],
    received: Mapping[str, int],
    recorded: Mapping[str, int],
    undecodable: Mapping[str, int],
    complete: bool,
    error: str = "",
) -> dict[str, Any]:
    """The comparator's ``summary.json``: metrics (SI), output files, counts per topic.

    ``complete`` is false in the copies refreshed while the comparison runs (a SIGKILL leaves
    the last of them) and true once every output was closed; ``error`` names what stopped the
    run early (a full disk), empty when nothing did.
    """
    return {
        "complete": complete,
        "error": error or None,
        "metrics": dict(metrics),
        "files": dict(files),
        "received": dict(received),
        "recorded": dict(recorded),
        "undecodable": dict(undecodable),
    }
