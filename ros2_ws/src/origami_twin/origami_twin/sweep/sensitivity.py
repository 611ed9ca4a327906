"""Global sensitivity: Sobol first-order and total indices of each metric (SALib).

Only a ``sobol`` design (SALib's Saltelli scheme, rows in its order) can be analysed, and
only a metric that is finite on every row: a diverged or undeployed row leaves a hole the
estimator cannot fill, so that metric is reported as skipped with the count of bad rows. The
indices are computed on the unit-cube coordinates; mapping each input through its inverse
CDF is a monotone change of variable per input, which leaves Sobol indices unchanged.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pyarrow as pa

from origami_twin.sweep.spec import SweepSpec


def sobol_indices(spec: SweepSpec, table: pa.Table) -> dict[str, Any]:
    """``{metric: {"S1": {param: x}, "S1_conf": ..., "ST": ..., "ST_conf": ...} | {"skipped": why}}``."""
    from SALib.analyze import sobol as salib_sobol

    if spec.method != "sobol":
        raise ValueError(f"Sobol indices need a sobol design, this sweep is {spec.method}")
    names = [p.name for p in spec.parameters]
    problem = {"num_vars": len(names), "names": names, "bounds": [[0.0, 1.0]] * len(names)}
    expected = (spec.runs or 0) * (len(names) + 2)
    out: dict[str, Any] = {}
    index = table.column("index").to_numpy()
    for metric in spec.metrics:
        y = np.full(expected, math.nan)
        values = table.column(metric).to_numpy(zero_copy_only=False).astype(float)
        ok = (index >= 0) & (index < expected)
        y[index[ok]] = values[ok]
        bad = int(np.count_nonzero(~np.isfinite(y)))
        if bad:
            out[metric] = {"skipped": f"{bad} of {expected} rows have no finite value"}
            continue
        if float(np.var(y)) == 0.0:
            out[metric] = {"skipped": "the metric does not vary"}
            continue
        res = salib_sobol.analyze(problem, y, calc_second_order=False, seed=spec.seed,
                                  print_to_console=False)
        out[metric] = {
            key: dict(zip(names, (float(v) for v in res[key]), strict=True))
            for key in ("S1", "S1_conf", "ST", "ST_conf")
        }
    return out
