"""The per-task function of a sweep: rows' parameters -> result rows (runs on a worker).

:func:`run_rows` never raises for a bad point of the design: a diverging simulation is a row
with ``status = "diverged"`` and the engine's reason (time and state), a point the model
cannot build (a loop that cannot assemble, a non-physical tape) is ``"invalid"``, anything else
unexpected is ``"error"`` with its type; the metrics of such a row are NaN. ``status = "ok"``
rows carry every metric. ``run_wall_s`` is the row's wall time on its worker (s): its own
set-up plus its share of the batch it ran in; a diagnostic, the one column that differs
between repeated sweeps.

Throughput: the rows of a task whose simulations share a model (the same packed system but
for the hinge-law parameters, the same options; e.g. a design varying the tapes and the
initial state) run as one :class:`origami_sim.ensemble.Ensemble`, one compiled call without
Python between the runs. A run the ensemble did not finish as asked runs again alone as a
:class:`~origami_sim.simulate.Simulation`, whose :class:`DivergenceError` gives the row its
reason. Every run is computed on its own (the kernel resets the state and law parameters per
run), so a row's values never depend on which rows share its task: the same sweep gives the
same rows, bit for bit, whatever the chunking and the number of workers.

Models and hinge models are cached per distinct override set in each worker process, so a
design that varies only the initial state builds them once.
"""

from __future__ import annotations

import dataclasses
import functools
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from origami_sim.ensemble import Ensemble
from origami_sim.hinges.base import HingeModel
from origami_sim.hinges.loader import HingeFileError, law_from_spec
from origami_sim.model.assembly import preset_request
from origami_sim.model.prototype import (
    DEFAULT_MODEL,
    ModelFileError,
    PrototypeModel,
    load_model,
    model_from_document,
    read_model_document,
)
from origami_sim.simulate import DivergenceError, SimOptions, Simulation, Trajectory

from origami_twin.sweep.design import Run
from origami_twin.sweep.metrics import deployment_metrics, nan_metrics
from origami_twin.sweep.spec import INITIAL_UNITS, Base, SweepSpec, Value, assign, hinge_law_items

STATUSES = ("ok", "diverged", "invalid", "error")
"""Row statuses (see the module docstring)."""

Overrides = tuple[tuple[str, Value], ...]


@functools.lru_cache(maxsize=8)
def _model_document(path: str) -> Any:
    """The parsed model file, read once per process (every row paid the parse again); each
    row's :func:`assign` works on a copy of it."""
    return read_model_document(Path(path))


@functools.lru_cache(maxsize=64)
def build_model(path: str | None, overrides: Overrides) -> PrototypeModel:
    """The model file with ``(dotted key, value)`` overrides (values in the keys' units)."""
    source = path or str(DEFAULT_MODEL)
    if not overrides:
        return load_model(source)
    doc = _model_document(source)
    for key, value in overrides:
        doc = assign(doc, key, value)
    return model_from_document(doc, Path(source))  # validated as the file would be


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


ENSEMBLE_RUNS = 16
"""Most runs per compiled ensemble call. The call holds the GIL, so the worker's event loop
(heartbeats to the scheduler, which drops a worker silent for ``worker-ttl``, 5 min by
default) waits for it: a bounded call keeps a loaded worker alive. Splitting a batch changes
no row (every run is computed on its own)."""
INVALID = (ValueError, TypeError, HingeFileError, ModelFileError, np.linalg.LinAlgError)
"""Exceptions of a design point the model cannot take (status ``invalid``)."""


@dataclass
class _Pending:
    """A row whose simulation is built, waiting for its run."""

    run: Run
    sim: Simulation
    setup_s: float
    """Wall time of building the row's simulation (s)."""


def simulation_of(spec: SweepSpec, run: Run) -> Simulation:
    """The row's simulation, ready to run (raises one of :data:`INVALID` for a bad point)."""
    units = {p.name: p.unit for p in spec.parameters}
    by_root: dict[str, list[tuple[str, Value]]] = {r: [] for r in ("model", "hinge", "initial")}
    for name, value in run.values.items():
        root, _, path = name.partition(".")
        if root in by_root:
            by_root[root].append((path, value))
    model = build_model(spec.base.model, tuple(by_root["model"]))
    hinge_units = tuple(units[f"hinge.{k}"] for k, _ in by_root["hinge"])
    hinge = build_hinge(spec.base.hinge_set, tuple(by_root["hinge"]), hinge_units)
    opts = _options(spec.base, run.values)
    variant, request, notes = preset_request(model, spec.base.preset)
    for path, value in by_root["initial"]:
        request[path] = float(value) * INITIAL_UNITS[units[f"initial.{path}"] or "rad"]
    return Simulation.from_hinge_states(
        request, spec.base.variant or variant, hinge, opts, model=model, notes=notes
    )


def _shared_model(sim: Simulation) -> tuple[Any, ...]:
    """What simulations must share to run as one ensemble: every array of the packed system
    but the hinge-law parameters, the options and the watched coordinate."""
    arrays = tuple(
        (name, np.asarray(value).dtype.str, np.shape(value), np.asarray(value).tobytes())
        for name, value in sim.system._asdict().items() if name != "law_params"
    )
    return arrays, repr(dataclasses.asdict(sim.options)), sim.variant, sim.event_index


def _row(spec: SweepSpec, run: Run, metrics: Mapping[str, float], status: str, reason: str,
         wall_s: float) -> dict[str, Any]:
    row: dict[str, Any] = {"run_id": run.run_id, "index": run.index}
    row.update({p.column: run.values[p.name] for p in spec.parameters})
    row.update({k: metrics[k] for k in spec.metrics})
    row.update(status=status, reason=reason, run_wall_s=wall_s)
    return row


def _run_alone(sim: Simulation) -> tuple[dict[str, float], str, str, float]:
    """``(metrics, status, reason, wall s)`` of one simulation run on its own."""
    t0 = time.perf_counter()
    try:
        metrics, status, reason = _metrics(sim.run(), sim), "ok", ""
    except DivergenceError as exc:
        metrics, status, reason = nan_metrics(), "diverged", str(exc)
    except INVALID as exc:
        metrics, status, reason = nan_metrics(), "invalid", f"{type(exc).__name__}: {exc}"
    except Exception as exc:  # a row, never a crash of the sweep: the reason names the type
        metrics, status, reason = nan_metrics(), "error", f"{type(exc).__name__}: {exc}"
    return metrics, status, reason, time.perf_counter() - t0


def _metrics(traj: Trajectory, sim: Simulation) -> dict[str, float]:
    return deployment_metrics(traj, sim.options.deploy_threshold)


def _run_batch(batch: list[_Pending]) -> list[tuple[dict[str, float], str, str, float]]:
    """``(metrics, status, reason, wall s)`` of rows sharing a model, as one ensemble."""
    template = batch[0].sim
    if template.options.backend != "compiled":  # the ensemble is compiled only
        return [_run_alone(p.sim) for p in batch]
    t0 = time.perf_counter()
    result = Ensemble(template).run(
        law_params=np.array([p.sim.system.law_params for p in batch]),
        initial_states=np.array([p.sim.y for p in batch]),
        keep_trajectories=True,
    )
    share = (time.perf_counter() - t0) / len(batch)
    out = []
    for i, pending in enumerate(batch):
        if result.ok[i]:
            out.append((_metrics(result.trajectory(i), pending.sim), "ok", "", share))
        else:  # alone, for the engine's reason (time and state)
            metrics, status, reason, wall_s = _run_alone(pending.sim)
            out.append((metrics, status, reason, share + wall_s))
    return out


def run_rows(spec: SweepSpec, runs: Sequence[Run]) -> list[dict[str, Any]]:
    """One task of the execution layer: a chunk of rows, in order (see the module docstring)."""
    rows: dict[int, dict[str, Any]] = {}
    batches: dict[tuple[Any, ...], list[_Pending]] = {}
    for run in runs:
        t0 = time.perf_counter()
        try:
            sim = simulation_of(spec, run)
        except DivergenceError as exc:  # a non-finite initial state
            status, reason = "diverged", str(exc)
        except INVALID as exc:
            status, reason = "invalid", f"{type(exc).__name__}: {exc}"
        except Exception as exc:  # a row, never a crash of the sweep: the reason names the type
            status, reason = "error", f"{type(exc).__name__}: {exc}"
        else:
            batches.setdefault(_shared_model(sim), []).append(
                _Pending(run, sim, time.perf_counter() - t0))
            continue
        rows[run.index] = _row(spec, run, nan_metrics(), status, reason, time.perf_counter() - t0)
    for shared in batches.values():
        for first in range(0, len(shared), ENSEMBLE_RUNS):
            batch = shared[first : first + ENSEMBLE_RUNS]
            for pending, (metrics, status, reason, wall_s) in zip(batch, _run_batch(batch),
                                                                 strict=True):
                rows[pending.run.index] = _row(spec, pending.run, metrics, status, reason,
                                               pending.setup_s + wall_s)
    return [rows[run.index] for run in runs]
