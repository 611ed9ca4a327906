"""The sweep file (YAML): what is held, what varies and how, what is kept.

Layout (every key but ``parameters`` optional; numbers in the unit their key names, SI where
a key names none)::

    name: manufacturing-scatter           # label of the results (default: the file's stem)
    description: free text
    base:                                 # the run every row starts from
      preset: cup_down                    # initial-state preset of the model file
      hinge_set: physical                 # fold 4-3 law: a registered set or a coefficient file
      variant: 4dof                       # default: the preset's
      model: null                         # model file (relative to this file); default shipped
      options: {duration: 1.5}            # SimOptions fields (SI: s, rad, Hz)
      lab: {gravity_m_per_s2: 0.0, offload_line_length_m: 0.0}   # 0 = none
    design:
      method: monte_carlo                 # grid | monte_carlo | latin_hypercube | sobol
      runs: 1000                          # monte_carlo, latin_hypercube; sobol: base samples N
      seed: 20261217                      # random designs: same seed, same rows
    parameters:                           # name -> grid values or a distribution
      model.geometry.sector_angle_alpha_deg: {values: [50, 55, 60]}
      hinge.tape_spring_prototype.thickness: {unit: mm, distribution: normal, mean: 0.15, std: 0.005}
      initial.fold_4_3/theta1: {unit: deg, distribution: uniform, low: -179.5, high: -177.5}
    metrics: [deployment_time_s, overshoot_rad]   # default: every metric

Parameter names (a dotted path under one of five roots):

- ``model.<path>``: a key of the model file (``prototype.yaml``), in the unit its name
  carries, e.g. ``model.geometry.sector_angle_alpha_deg``, ``model.tape_hinge.along_fold_m``,
  ``model.parts.panel_mass_kg.P3``, ``model.parts.tape_positions_along_fold_m.0`` (list index).
- ``hinge.<law>.<path>``: a key of one law of the base hinge set, the law named by its
  coefficient file's stem (``tape_spring_prototype``, ``deployed_stop``,
  ``structural_damping``), e.g. ``hinge.tape_spring_prototype.thickness`` (``unit: mm``),
  ``hinge.tape_spring_prototype.n_tapes``, ``hinge.structural_damping.damping.theta1``
  (``unit: N*m*s/rad``). Keys that hold quantities in the file need a ``unit``.
- ``initial.<joint>``: an initial joint coordinate (``fold_4_3/theta1`` is the held one),
  ``unit`` deg, rad, mm or m; the rest of the state comes from the preset.
- ``options.<field>``: a :class:`origami_sim.simulate.SimOptions` field (SI), e.g.
  ``options.step`` (s), ``options.integrator`` (values rk4, adaptive).
- ``lab.gravity_m_per_s2`` (along world -z, 0 = free-floating) and
  ``lab.offload_line_length_m`` (gravity-offload lines, 0 = none).

Grid parameters: ``values: [...]`` or ``linspace: [start, stop, count]``; the grid is the full
factorial, in file order (the last parameter varies fastest). Random designs: ``distribution``
``uniform`` (low, high), ``normal`` (mean, std), ``truncnormal`` (mean, std, low, high),
``lognormal`` (median, sigma: of the log), ``triangular`` (low, mode, high) or ``choice``
(values). Monte Carlo draws row ``i`` from ``SeedSequence(seed).spawn(...)[i]``, so a row never
depends on how many rows, workers or chunks there are; the Latin hypercube and Sobol designs
(SALib's Saltelli scheme, with first- and total-order indices computed) are drawn once from the
seed on the client.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import yaml
from origami_sim.hinges.loader import COEFFICIENT_DIR, HingeFileError, apply_reading, read_yaml
from origami_sim.hinges.registry import default_hinge_set, hinge_sets
from origami_sim.model.assembly import JOINT_NAMES
from origami_sim.model.prototype import DEFAULT_MODEL
from origami_sim.simulate import SimOptions

from origami_twin.sweep.metrics import METRICS

ROOTS = ("model", "hinge", "initial", "options", "lab")
LAB_KEYS = ("gravity_m_per_s2", "offload_line_length_m")
METHODS = ("grid", "monte_carlo", "latin_hypercube", "sobol")
DISTRIBUTIONS: dict[str, tuple[str, ...]] = {
    "uniform": ("low", "high"),
    "normal": ("mean", "std"),
    "truncnormal": ("mean", "std", "low", "high"),
    "lognormal": ("median", "sigma"),
    "triangular": ("low", "mode", "high"),
    "choice": ("values",),
}
"""Distribution name -> its required keys (in the parameter's unit)."""
INITIAL_UNITS = {"deg": math.pi / 180.0, "rad": 1.0, "mm": 1e-3, "m": 1.0}
"""Units of ``initial.*`` parameters -> SI factor."""
_OPTION_FIELDS = {f.name: f for f in fields(SimOptions)}
_OPTION_FIXED = ("gravity", "offload_line_length")
"""SimOptions fields set through ``lab`` instead."""

Value = float | int | str | bool


class SweepFileError(ValueError):
    """A sweep file that cannot be used; the message names the file, the key and the reason."""


@dataclass(frozen=True)
class Parameter:
    """One varied parameter: its name, unit and either grid values or a distribution."""

    name: str
    unit: str | None
    values: tuple[Value, ...] | None = None
    """Grid values (grid design), in ``unit``."""
    distribution: str | None = None
    args: Mapping[str, Any] = field(default_factory=dict)
    """Distribution arguments (in ``unit``)."""

    @property
    def root(self) -> str:
        """``model``, ``hinge``, ``initial``, ``options`` or ``lab``."""
        return self.name.split(".", 1)[0]

    @property
    def path(self) -> str:
        """The name below its root (``geometry.sector_angle_alpha_deg``)."""
        return self.name.split(".", 1)[1]

    @property
    def column(self) -> str:
        """Column name in the results: the name, plus ``_<unit>`` when a unit is declared."""
        return f"{self.name}_{self.unit}" if self.unit else self.name


@dataclass(frozen=True)
class Base:
    """The run every row starts from (see the module docstring)."""

    preset: str = "cup_down"
    hinge_set: str = field(default_factory=default_hinge_set)
    variant: str | None = None
    model: str | None = None
    """Model file path (absolute), None = the shipped prototype."""
    options: Mapping[str, Value] = field(default_factory=dict)
    lab: Mapping[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class SweepSpec:
    """A parsed, validated sweep file."""

    name: str
    description: str
    source: str
    base: Base
    method: str
    runs: int | None
    seed: int
    parameters: tuple[Parameter, ...]
    metrics: tuple[str, ...]

    def fingerprint(self) -> str:
        """Digest of everything that decides the rows (16 hex digits; not the name or text)."""
        doc = {
            "base": {
                "preset": self.base.preset,
                "hinge_set": self.base.hinge_set,
                "variant": self.base.variant,
                "model": self.base.model,
                "options": dict(self.base.options),
                "lab": dict(self.base.lab),
            },
            "method": self.method,
            "runs": self.runs,
            "seed": self.seed,
            "parameters": [
                [p.name, p.unit, p.values, p.distribution, dict(p.args)] for p in self.parameters
            ],
            "metrics": self.metrics,
        }
        text = json.dumps(doc, sort_keys=True, default=repr)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _fail(source: str, key: str, reason: str) -> SweepFileError:
    return SweepFileError(f"{source}: {key}: {reason}")


def _mapping(value: Any, source: str, key: str) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise _fail(source, key, f"expected a mapping, got {type(value).__name__}")
    return value


def _number(value: Any, source: str, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise _fail(source, key, f"expected a finite number, got {value!r}")
    return float(value)


def lookup(doc: Any, path: str) -> Any:
    """The value at a dotted path of a YAML document (integer parts index lists); KeyError."""
    node = doc
    for part in path.split("."):
        if isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        elif isinstance(node, dict) and part in node:
            node = node[part]
        else:
            raise KeyError(path)
    return node


def assign(doc: Any, path: str, value: Any) -> Any:
    """A deep copy of ``doc`` with ``value`` at the dotted ``path`` (which must exist)."""
    out = copy.deepcopy(doc)
    *head, last = path.split(".")
    node = lookup(out, ".".join(head)) if head else out
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return out


def hinge_law_items(hinge_set: str) -> list[tuple[str, dict[str, Any], str]]:
    """``(law stem, law spec with its reading applied, label)`` of each law of a hinge set.

    ``hinge_set`` is a registered set name or a coefficient file (one law or a ``laws`` sum of
    file references). Inline laws of a sum are named ``law<k>``. The specs are fresh copies.
    """
    return copy.deepcopy(_hinge_law_items(hinge_set))


@functools.lru_cache(maxsize=16)
def _hinge_law_items(hinge_set: str) -> list[tuple[str, dict[str, Any], str]]:
    sets = hinge_sets()
    if hinge_set in sets:
        items, base_dir, where = list(sets[hinge_set].laws), COEFFICIENT_DIR, hinge_set
    else:
        path = Path(hinge_set)
        if not path.exists() and (COEFFICIENT_DIR / f"{hinge_set}.yaml").exists():
            path = COEFFICIENT_DIR / f"{hinge_set}.yaml"
        data = read_yaml(path)
        if "law" in data:
            return [(path.stem, apply_reading(data, None, str(path)), str(path))]
        items, base_dir, where = list(data.get("laws") or []), path.parent, str(path)
    out = []
    for k, item in enumerate(items):
        if "file" in item:
            path = base_dir / item["file"]
            spec = apply_reading(read_yaml(path), item.get("reading"), str(path))
            out.append((path.stem, spec, str(path)))
        else:
            out.append((f"law{k}", apply_reading(item, item.get("reading"), where), where))
    return out


def _check_target(p: Parameter, base: Base, model_doc: Any, source: str) -> None:
    """Raise SweepFileError when a parameter names nothing the run can vary."""
    if p.root not in ROOTS or "." not in p.name:
        raise _fail(source, f"parameters.{p.name}", f"the name must start with one of {ROOTS}.")
    if p.root == "model":
        try:
            old = lookup(model_doc, p.path)
        except KeyError:
            raise _fail(source, f"parameters.{p.name}", "no such key in the model file") from None
        if isinstance(old, dict | list) or p.unit:
            raise _fail(source, f"parameters.{p.name}", "must name a number (unit in its name)")
    elif p.root == "hinge":
        stem, _, path = p.path.partition(".")
        laws = {s: spec for s, spec, _ in hinge_law_items(base.hinge_set)}
        if stem not in laws or not path:
            raise _fail(source, f"parameters.{p.name}",
                        f"need hinge.<law>.<key> with <law> one of {sorted(laws)}")
        try:
            old = lookup(laws[stem], path)
        except KeyError:
            raise _fail(source, f"parameters.{p.name}", f"law {stem!r} has no key {path!r}") from None
        if isinstance(old, str) and not p.unit:
            raise _fail(source, f"parameters.{p.name}", f"the file holds a quantity ({old!r}): "
                        "give its unit")
        if not isinstance(old, str) and p.unit:
            raise _fail(source, f"parameters.{p.name}", f"the file holds a plain number ({old!r})"
                        ": no unit")
    elif p.root == "initial":
        if p.path not in JOINT_NAMES:
            raise _fail(source, f"parameters.{p.name}", f"unknown joint; one of {list(JOINT_NAMES)}")
        if p.unit not in INITIAL_UNITS:
            raise _fail(source, f"parameters.{p.name}", f"unit must be one of {list(INITIAL_UNITS)}")
    elif p.root == "options":
        if p.path not in _OPTION_FIELDS or p.path in _OPTION_FIXED:
            raise _fail(source, f"parameters.{p.name}", "not a SimOptions field (gravity and "
                        "offload lines are lab.*)")
        for value in p.values or p.args.get("values", ()):
            try:
                SimOptions(**{**base.options, p.path: value}).validate()
            except (TypeError, ValueError) as exc:
                raise _fail(source, f"parameters.{p.name}", f"value {value!r}: {exc}") from exc
    elif p.path not in LAB_KEYS:
        raise _fail(source, f"parameters.{p.name}", f"lab keys are {LAB_KEYS}")


def _parameter(name: str, spec: Any, method: str, source: str) -> Parameter:
    key = f"parameters.{name}"
    spec = _mapping(spec, source, key)
    unit = spec.get("unit")
    if unit is not None and not isinstance(unit, str):
        raise _fail(source, f"{key}.unit", "must be a string")
    if method == "grid":
        if "values" in spec:
            values = spec["values"]
            if not isinstance(values, list) or not values:
                raise _fail(source, f"{key}.values", "must be a non-empty list")
        elif "linspace" in spec:
            ls = spec["linspace"]
            if not isinstance(ls, list) or len(ls) != 3 or int(ls[2]) < 1:
                raise _fail(source, f"{key}.linspace", "must be [start, stop, count >= 1]")
            a, b, n = _number(ls[0], source, key), _number(ls[1], source, key), int(ls[2])
            values = [a + (b - a) * k / (n - 1) for k in range(n)] if n > 1 else [a]
        else:
            raise _fail(source, key, "a grid parameter needs 'values' or 'linspace'")
        return Parameter(name, unit, values=tuple(values))
    dist = spec.get("distribution")
    if dist not in DISTRIBUTIONS:
        raise _fail(source, f"{key}.distribution", f"must be one of {list(DISTRIBUTIONS)} for a "
                    f"{method} design, got {dist!r}")
    missing = [k for k in DISTRIBUTIONS[dist] if k not in spec]
    if missing:
        raise _fail(source, key, f"{dist} needs {missing}")
    args = {k: spec[k] for k in DISTRIBUTIONS[dist]}
    if dist == "choice":
        if not isinstance(args["values"], list) or not args["values"]:
            raise _fail(source, f"{key}.values", "must be a non-empty list")
        args["values"] = tuple(args["values"])
    else:
        args = {k: _number(v, source, f"{key}.{k}") for k, v in args.items()}
        scale = args.get("std", args.get("sigma", 1.0))
        if scale <= 0 or args.get("low", -math.inf) >= args.get("high", math.inf):
            raise _fail(source, key, "needs a positive spread and low < high")
        if dist == "triangular" and not args["low"] <= args["mode"] <= args["high"]:
            raise _fail(source, key, "triangular needs low <= mode <= high")
        if dist == "lognormal" and args["median"] <= 0:
            raise _fail(source, key, "lognormal needs median > 0")
    return Parameter(name, unit, distribution=dist, args=args)


def _base(doc: dict[str, Any], folder: Path, source: str) -> Base:
    b = _mapping(doc.get("base"), source, "base")
    unknown = set(b) - {"preset", "hinge_set", "variant", "model", "options", "lab"}
    if unknown:
        raise _fail(source, "base", f"unknown keys {sorted(unknown)}")
    options = _mapping(b.get("options"), source, "base.options")
    bad = [k for k in options if k not in _OPTION_FIELDS or k in _OPTION_FIXED]
    if bad:
        raise _fail(source, "base.options", f"unknown SimOptions fields {bad} (gravity: base.lab)")
    try:
        SimOptions(**options).validate()
    except (TypeError, ValueError) as exc:
        raise _fail(source, "base.options", str(exc)) from exc
    lab = _mapping(b.get("lab"), source, "base.lab")
    if set(lab) - set(LAB_KEYS):
        raise _fail(source, "base.lab", f"keys are {LAB_KEYS}")
    model = b.get("model")
    if model is not None:
        model = str((folder / str(model)).resolve())
        if not Path(model).is_file():
            raise _fail(source, "base.model", f"no model file at {model}")
    hinge_set = str(b.get("hinge_set") or default_hinge_set())
    try:
        hinge_law_items(hinge_set)
    except HingeFileError as exc:
        raise _fail(source, "base.hinge_set", str(exc)) from exc
    return Base(
        preset=str(b.get("preset", "cup_down")),
        hinge_set=hinge_set,
        variant=None if b.get("variant") is None else str(b["variant"]),
        model=model,
        options=options,
        lab={k: _number(v, source, f"base.lab.{k}") for k, v in lab.items()},
    )


def parse_sweep(doc: Any, source: str = "<sweep>", folder: Path | None = None) -> SweepSpec:
    """Validate a parsed sweep document; raise :class:`SweepFileError` naming the first fault."""
    if not isinstance(doc, dict):
        raise SweepFileError(f"{source}: the top level must be a mapping")
    unknown = set(doc) - {"name", "description", "base", "design", "parameters", "metrics"}
    if unknown:
        raise _fail(source, "top level", f"unknown keys {sorted(unknown)}")
    folder = folder or Path.cwd()
    base = _base(doc, folder, source)
    design = _mapping(doc.get("design"), source, "design")
    method = design.get("method", "grid")
    if method not in METHODS:
        raise _fail(source, "design.method", f"must be one of {METHODS}, got {method!r}")
    runs = design.get("runs")
    if method != "grid" and (not isinstance(runs, int) or isinstance(runs, bool) or runs < 1):
        raise _fail(source, "design.runs", f"a {method} design needs runs: <positive integer>")
    if method == "grid" and runs is not None:
        raise _fail(source, "design.runs", "a grid's size is the product of its values")
    seed = design.get("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise _fail(source, "design.seed", "must be a non-negative integer")
    raw = _mapping(doc.get("parameters"), source, "parameters")
    if not raw:
        raise _fail(source, "parameters", "nothing varies: give at least one parameter")
    params = tuple(_parameter(str(k), v, method, source) for k, v in raw.items())
    model_doc = yaml.safe_load(Path(base.model or DEFAULT_MODEL).read_text())
    for p in params:
        _check_target(p, base, model_doc, source)
    if method == "sobol" and any(p.distribution == "choice" for p in params):
        raise _fail(source, "parameters", "Sobol indices need continuous distributions")
    metrics = doc.get("metrics") or list(METRICS)
    if not isinstance(metrics, list) or any(m not in METRICS for m in metrics):
        raise _fail(source, "metrics", f"a list of metric names from {list(METRICS)}")
    return SweepSpec(
        name=str(doc.get("name") or Path(source).stem),
        description=str(doc.get("description", "")),
        source=source,
        base=base,
        method=method,
        runs=runs,
        seed=seed,
        parameters=params,
        metrics=tuple(metrics),
    )


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and validate a sweep file (relative paths inside it are relative to the file)."""
    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise SweepFileError(f"{path}: cannot read the sweep file: {exc.strerror}") from exc
    except yaml.YAMLError as exc:
        raise SweepFileError(f"{path}: not valid YAML: {exc}") from exc
    return parse_sweep(doc, str(path), path.resolve().parent)
