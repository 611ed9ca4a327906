"""The design: every row of a sweep (index, stable run id, parameter values), made on the client.

Random designs map unit-cube samples ``u`` through each parameter's inverse CDF (scipy.stats),
so Monte Carlo, Latin hypercube and Sobol share one transform. Monte Carlo row ``i`` draws its
``u`` from ``SeedSequence(seed).spawn(...)[i]`` (``SeedSequence(seed, spawn_key=(i,))``): a
row is the same whatever the number of rows, workers or chunks. The run id is the row index
plus a digest of its exact parameter values (floats by ``float.hex``), so a resumed sweep
matches rows by identity, never by position alone.
"""

from __future__ import annotations

import hashlib
import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy import stats
from scipy.stats import qmc

from origami_twin.sweep.spec import Parameter, SweepSpec, Value


@dataclass(frozen=True)
class Run:
    """One row of the design."""

    index: int
    run_id: str
    values: dict[str, Value]
    """Parameter name -> value in the parameter's unit."""


def _canonical(value: Value) -> str:
    if isinstance(value, float):
        return value.hex()
    return repr(value)


def run_id(index: int, values: dict[str, Value]) -> str:
    """``r<index>-<digest>``: stable across processes, machines and resumes."""
    text = ";".join(f"{k}={_canonical(v)}" for k, v in sorted(values.items()))
    return f"r{index:06d}-{hashlib.sha256(text.encode()).hexdigest()[:10]}"


def inverse_cdf(p: Parameter, u: float) -> Value:
    """The value of ``p`` at cumulative probability ``u`` in [0, 1)."""
    a = p.args
    if p.distribution == "choice":
        values = a["values"]
        return values[min(int(u * len(values)), len(values) - 1)]
    if p.distribution == "uniform":
        return float(a["low"] + u * (a["high"] - a["low"]))
    if p.distribution == "normal":
        return float(stats.norm.ppf(u, loc=a["mean"], scale=a["std"]))
    if p.distribution == "truncnormal":
        lo, hi = (a["low"] - a["mean"]) / a["std"], (a["high"] - a["mean"]) / a["std"]
        return float(stats.truncnorm.ppf(u, lo, hi, loc=a["mean"], scale=a["std"]))
    if p.distribution == "lognormal":
        return float(stats.lognorm.ppf(u, a["sigma"], scale=a["median"]))
    if p.distribution == "triangular":
        width = a["high"] - a["low"]
        return float(stats.triang.ppf(u, (a["mode"] - a["low"]) / width, loc=a["low"], scale=width))
    raise ValueError(f"{p.name}: unknown distribution {p.distribution!r}")


def unit_samples(spec: SweepSpec) -> np.ndarray:
    """The design's points in the unit cube, ``[runs, parameters]`` (random designs only)."""
    d = len(spec.parameters)
    if spec.method == "monte_carlo":
        root = np.random.SeedSequence(spec.seed)
        return np.array([
            np.random.default_rng(np.random.SeedSequence(root.entropy, spawn_key=(i,))).random(d)
            for i in range(spec.runs or 0)
        ]).reshape(-1, d)
    if spec.method == "latin_hypercube":
        return qmc.LatinHypercube(d=d, seed=np.random.default_rng(spec.seed)).random(spec.runs)
    if spec.method == "sobol":
        from SALib.sample import sobol as salib_sobol

        problem = {"num_vars": d, "names": [p.name for p in spec.parameters],
                   "bounds": [[0.0, 1.0]] * d}
        u = salib_sobol.sample(problem, spec.runs, calc_second_order=False, seed=spec.seed)
        return np.clip(u, 0.0, np.nextafter(1.0, 0.0))
    raise ValueError(f"{spec.method} has no unit-cube samples")


def design_runs(spec: SweepSpec) -> list[Run]:
    """Every row of the sweep, in index order."""
    names = [p.name for p in spec.parameters]
    if spec.method == "grid":
        points = itertools.product(*(p.values or () for p in spec.parameters))
        rows = [dict(zip(names, pt, strict=True)) for pt in points]
    else:
        rows = [
            {p.name: inverse_cdf(p, float(x)) for p, x in zip(spec.parameters, u, strict=True)}
            for u in unit_samples(spec)
        ]
    for row in rows:
        bad = [k for k, v in row.items() if isinstance(v, float) and not math.isfinite(v)]
        if bad:
            raise ValueError(f"{spec.source}: the design produced non-finite values for {bad}")
    return [Run(i, run_id(i, row), row) for i, row in enumerate(rows)]
