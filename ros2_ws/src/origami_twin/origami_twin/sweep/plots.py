"""PNG plots of a sweep's rows: metric distributions, metrics against each parameter, Sobol.

- ``distributions.png``: a histogram of every kept metric over the ``ok`` rows.
- ``vs_<parameter column>.png``: one panel per metric against that parameter (``ok`` rows as
  points, rows of any other status as red ticks on the axis, so where a design fails shows).
- ``sobol.png``: first-order and total indices per metric (a ``sobol`` design).

Every figure's title names the sweep, its source file and the row counts.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from origami_twin.sweep.spec import SweepSpec


def _grid(n: int) -> tuple[int, int]:
    cols = min(3, n)
    return math.ceil(n / cols), cols


def _title(spec: SweepSpec, table: pa.Table, what: str) -> str:
    status = table.column("status").to_pylist()
    counts = ", ".join(f"{s} {status.count(s)}" for s in sorted(set(status)))
    return f"{spec.name}: {what}\n{Path(spec.source).name}, {len(status)} rows ({counts})"


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def _numeric(values: list[Any]) -> tuple[np.ndarray, list[str] | None]:
    """Plot positions of parameter values, and tick labels for categorical ones."""
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return np.asarray(values, float), None
    labels = sorted({str(v) for v in values})
    return np.array([labels.index(str(v)) for v in values], float), labels


def plot_sweep(spec: SweepSpec, table: pa.Table, folder: Path,
               sobol: Mapping[str, Any] | None = None) -> list[Path]:
    """Write the sweep's PNGs into ``folder``; return their paths."""
    import matplotlib  # here, not at import: the CLI starts seconds faster without it

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    ok = np.array([s == "ok" for s in table.column("status").to_pylist()], bool)
    metrics = list(spec.metrics)
    written = []
    rows, cols = _grid(len(metrics))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), squeeze=False)
    for ax, metric in zip(axes.flat, metrics, strict=False):
        y = table.column(metric).to_numpy(zero_copy_only=False).astype(float)[ok]
        y = y[np.isfinite(y)]
        if y.size:
            ax.hist(y, bins=min(40, max(5, int(np.sqrt(y.size)))), color="tab:blue", alpha=0.8)
            ax.axvline(float(np.median(y)), color="k", lw=1, label=f"median {np.median(y):.4g}")
            ax.legend(fontsize=7)
        else:
            ax.text(0.5, 0.5, "no finite values", ha="center", transform=ax.transAxes)
        ax.set_xlabel(metric)
        ax.set_ylabel("rows")
    for ax in list(axes.flat)[len(metrics):]:
        ax.axis("off")
    fig.suptitle(_title(spec, table, "distributions of the metrics"), fontsize=9)
    fig.tight_layout()
    written.append(folder / "distributions.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)
    for p in spec.parameters:
        x, labels = _numeric(table.column(p.column).to_pylist())
        fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), squeeze=False)
        for ax, metric in zip(axes.flat, metrics, strict=False):
            y = table.column(metric).to_numpy(zero_copy_only=False).astype(float)
            good = ok & np.isfinite(y)
            ax.plot(x[good], y[good], ".", ms=3, alpha=0.6, color="tab:blue")
            for xv in x[~ok]:
                ax.axvline(xv, ymax=0.04, color="tab:red", lw=1)
            if labels is not None:
                ax.set_xticks(range(len(labels)), labels, fontsize=7)
            ax.set_xlabel(p.column, fontsize=8)
            ax.set_ylabel(metric, fontsize=8)
        for ax in list(axes.flat)[len(metrics):]:
            ax.axis("off")
        fig.suptitle(_title(spec, table, f"metrics vs {p.column} (red ticks: failed rows)"),
                     fontsize=9)
        fig.tight_layout()
        written.append(folder / f"vs_{_safe(p.column)}.png")
        fig.savefig(written[-1], dpi=110)
        plt.close(fig)
    analysed = {m: v for m, v in (sobol or {}).items() if "S1" in v}
    if analysed:
        names = [p.name for p in spec.parameters]
        r, c = _grid(len(analysed))
        fig, axes = plt.subplots(r, c, figsize=(4.2 * c, 3.2 * r), squeeze=False)
        pos = np.arange(len(names))
        for ax, (metric, res) in zip(axes.flat, analysed.items(), strict=False):
            for shift, key, colour in ((-0.2, "S1", "tab:blue"), (0.2, "ST", "tab:orange")):
                ax.bar(pos + shift, [res[key][n] for n in names], 0.4,
                       yerr=[res[f"{key}_conf"][n] for n in names], color=colour, label=key)
            ax.set_xticks(pos, [n.rsplit(".", 1)[-1] for n in names], rotation=30, fontsize=7)
            ax.set_title(metric, fontsize=8)
            ax.legend(fontsize=7)
        for ax in list(axes.flat)[len(analysed):]:
            ax.axis("off")
        fig.suptitle(_title(spec, table, "Sobol indices (first order S1, total ST)"), fontsize=9)
        fig.tight_layout()
        written.append(folder / "sobol.png")
        fig.savefig(written[-1], dpi=110)
        plt.close(fig)
    return written
