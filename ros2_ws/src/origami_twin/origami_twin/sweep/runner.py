"""The per-run function of a sweep: one row's parameters -> one result row (runs on a worker).

:func:`run_row` never raises for a bad point of the design: a diverging simulation is a row
with ``status = "diverged"`` and the engine's reason (time and state), a point the model
cannot build (a loop that cannot assemble, a non-physical tape) is ``"invalid"``, anything else
unexpected is ``"error"`` with its type; the metrics of such a row are NaN. ``status = "ok"``
rows carry every metric. ``run_wall_s`` is the run's wall time on its worker (s): a
diagnostic, the one column that differs between repeated sweeps.

Models and hinge models are cached per distinct override set in each worker process, so a
design that varies only the initial state builds them once.
"""

from __future__ import annotations

import functools
import hashlib
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.loader import HingeFileError, law_from_spec
from origami_sim.model.assembly import preset_request
from origami_sim.model.prototype import DEFAULT_MODEL, ModelFileError, PrototypeModel, load_model
from origami_sim.simulate import DivergenceError, SimOptions, Simulation

from origami_twin.sweep.design import Run
from origami_twin.sweep.metrics import deployment_metrics, nan_metrics
from origami_twin.sweep.spec import INITIAL_UNITS, Base, SweepSpec, Value, assign, hinge_law_items

STATUSES = ("ok", "diverged", "invalid", "error")
"""Row statuses (see the module docstring)."""

Overrides = tuple[tuple[str, Value], ...]


@functools.lru_cache(maxsize=8)
def _model_doc(path: str) -> dict[str, Any]:
    return yaml.safe_load(Path(path).read_text())


@functools.lru_cache(maxsize=64)
def build_model(path: str | None, overrides: Overrides) -> PrototypeModel:
    """The model file with ``(dotted key, value)`` overrides (values in the keys' units)."""
    source = path or str(DEFAULT_MODEL)
    if not overrides:
        return load_model(source)
    doc = _model_doc(source)
    for key, value in overrides:
        doc = assign(doc, key, value)
    text = yaml.safe_dump(doc, sort_keys=False)
    folder = Path(tempfile.gettempdir()) / "origami_sweep_models"
    folder.mkdir(exist_ok=True)
    target = folder / f"{hashlib.sha256(text.encode()).hexdigest()[:16]}.yaml"
    if not target.exists():  # content-addressed: a concurrent writer writes the same bytes
        tmp = target.with_suffix(f".{time.perf_counter_ns()}.tmp")
        tmp.write_text(text)
        tmp.replace(target)
    return load_model(target)


@functools.lru_cache(maxsize=64)
def build_hinge(hinge_set: str, overrides: Overrides, units: tuple[str | None, ...]) -> HingeModel:
    """Fold 4-3's model: the hinge set with ``(law.key path, value)`` overrides.

    A value with a unit goes into the law as the quantity string ``"<value> <unit>"`` (the
    coefficient files' own convention), so the loader converts it to SI as for a file.
    """
    laws = []
    for stem, spec, where in hinge_law_items(hinge_set):
        for (key, value), unit in zip(overrides, units, strict=True):
            law, _, path = key.partition(".")
            if law == stem:
                spec = assign(spec, path, f"{value!r} {unit}" if unit else value)
        laws.append(law_from_spec(spec, where))
    return HingeModel(laws, name=hinge_set if not overrides else f"{hinge_set} (swept)")


def _options(base: Base, values: Mapping[str, Value]) -> SimOptions:
    """The base options with a row's ``options.*`` and ``lab.*`` values."""
    opts = dict(base.options)
    lab = dict(base.lab)
    for name, value in values.items():
        root, _, path = name.partition(".")
        if root == "options":
            opts[path] = value
        elif root == "lab":
            lab[path] = float(value)
    g = float(lab.get("gravity_m_per_s2", 0.0))
    line = float(lab.get("offload_line_length_m", 0.0))
    return SimOptions(**opts, gravity=[0.0, 0.0, -g] if g else None,
                      offload_line_length=line if line else None)


def run_row(spec: SweepSpec, run: Run) -> dict[str, Any]:
    """Simulate one row and return it: run id, index, parameters, metrics, status, reason."""
    t0 = time.perf_counter()
    units = {p.name: p.unit for p in spec.parameters}
    row: dict[str, Any] = {"run_id": run.run_id, "index": run.index}
    row.update({p.column: run.values[p.name] for p in spec.parameters})
    metrics = nan_metrics()
    status, reason = "ok", ""
    by_root: dict[str, list[tuple[str, Value]]] = {r: [] for r in ("model", "hinge", "initial")}
    for name, value in run.values.items():
        root, _, path = name.partition(".")
        if root in by_root:
            by_root[root].append((path, value))
    try:
        model = build_model(spec.base.model, tuple(by_root["model"]))
        hinge_units = tuple(units[f"hinge.{k}"] for k, _ in by_root["hinge"])
        hinge = build_hinge(spec.base.hinge_set, tuple(by_root["hinge"]), hinge_units)
        opts = _options(spec.base, run.values)
        variant, request, notes = preset_request(model, spec.base.preset)
        for path, value in by_root["initial"]:
            request[path] = float(value) * INITIAL_UNITS[units[f"initial.{path}"] or "rad"]
        sim = Simulation.from_hinge_states(
            request, spec.base.variant or variant, hinge, opts, model=model, notes=notes
        )
        traj = sim.run()
        metrics = deployment_metrics(traj, opts.deploy_threshold)
    except DivergenceError as exc:
        status, reason = "diverged", str(exc)
    except (ValueError, TypeError, HingeFileError, ModelFileError, np.linalg.LinAlgError) as exc:
        status, reason = "invalid", f"{type(exc).__name__}: {exc}"
    except Exception as exc:  # a row, never a crash of the sweep: the reason names the type
        status, reason = "error", f"{type(exc).__name__}: {exc}"
    row.update({k: metrics[k] for k in spec.metrics})
    row.update(status=status, reason=reason, run_wall_s=time.perf_counter() - t0)
    return row


def run_rows(spec: SweepSpec, runs: Sequence[Run]) -> list[dict[str, Any]]:
    """One task of the execution layer: a chunk of rows, simulated in order."""
    return [run_row(spec, run) for run in runs]
