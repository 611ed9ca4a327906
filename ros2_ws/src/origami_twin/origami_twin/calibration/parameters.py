"""The calibration's parameter vector: every estimable quantity declared with unit, bounds, prior.

A :class:`Parameter` is one scalar of the twin (SI inside). ``scope`` says whether it is shared
by every trial of a fit (hinge laws, damping, lab loads) or belongs to one trial (its initial
fold angle, its release-time offset). The catalogue :data:`CATALOGUE` lists everything the
residual model (:mod:`origami_twin.calibration.twin`) knows how to apply; a fit estimates a
:class:`ParameterSet`: a selection of catalogue entries (possibly with other bounds, start
values and priors) plus the values held fixed.

Parameter files (YAML) name the unit of every dimensional number, as the hinge coefficient files
do (:mod:`origami_sim.hinges.units`); a number in a unit of the wrong kind (a damping given in
N·m/rad) is refused with the accepted units::

    law: tape_spring              # or monotone_spline
    estimate:
      tape_modulus_scale: {start: 1.0, lower: 0.6, upper: 1.5, prior_sd: 0.2}
      damping_4_3: {start: 2 N*mm*s/rad, lower: 0 N*mm*s/rad, upper: 20 N*mm*s/rad}
      initial_fold: {}            # per trial, prior centred on the measured release state
      damping_kapton: {per_trial: true}   # one value per trial
    fixed:
      stop_angle: 1 deg
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from origami_sim.hinges.units import UnitError, parse_quantity, si_factor

DEG = math.pi / 180.0


class ParameterError(ValueError):
    """A parameter declaration or file that cannot be used; the message names it and why."""


@dataclass(frozen=True)
class Parameter:
    """One estimable scalar of the twin.

    Attributes:
        name: catalogue name (``tape_modulus_scale``, ``damping_4_3``, ...).
        quantity: unit kind of :mod:`origami_sim.hinges.units` (``angle``,
            ``rotational_damping``, ...) or ``dimensionless``.
        unit: the unit values are DISPLAYED in (reports, tables); values are SI inside.
        nominal: a-priori value (SI): the start of the fit and the centre of the prior.
        lower, upper: bounds (SI), lower < upper.
        prior_sd: standard deviation of a Gaussian prior about ``nominal`` (SI), or None for a
            flat prior within the bounds.
        scope: ``shared`` (one value for every trial of the fit) or ``trial`` (one per trial).
        group: ``tape``, ``preload``, ``spline``, ``damping``, ``stop``, ``lab``, ``trial``.
        doc: what it is, in one line.
    """

    name: str
    quantity: str
    unit: str
    nominal: float
    lower: float
    upper: float
    prior_sd: float | None
    scope: str
    group: str
    doc: str

    @property
    def display_scale(self) -> float:
        """SI value of one display unit."""
        return 1.0 if self.quantity == "dimensionless" else si_factor(self.quantity, self.unit)

    def display(self, value_si: float) -> float:
        """``value_si`` in the display unit."""
        return value_si / self.display_scale


SPLINE_KNOTS_DEG = (0.0, 30.0, 90.0, 150.0, 180.0)
"""Fold angles (deg, 0 deployed, 180 flat folded) of the monotone moment law's knots."""


def _catalogue() -> dict[str, Parameter]:
    p = [
        Parameter("tape_modulus_scale", "dimensionless", "1", 1.0, 0.5, 1.6, 0.25, "shared", "tape",
                  "Young's modulus of the tapes relative to 200 GPa (scales K, steady and peak moments)"),
        Parameter("tape_peak_to_steady", "dimensionless", "1", 3.0, 1.2, 6.0, 1.5, "shared", "tape",
                  "snap-through peak moment / steady propagation moment (both senses)"),
        Parameter("tape_prebuckling_scale", "dimensionless", "1", 1.0, 0.3, 3.0, 0.5, "shared", "tape",
                  "pre-buckling stiffness relative to E I / L of the (scaled) tape"),
        Parameter("preload_onset", "angle", "deg", 176.0 * DEG, 168.0 * DEG, 179.5 * DEG, 3.0 * DEG,
                  "shared", "preload", "fold angle beyond which the fold-closure preload engages"),
        Parameter("preload_stiffness", "rotational_stiffness", "N*m/rad", 10.0, 0.0, 200.0, 30.0,
                  "shared", "preload", "stiffness of the fold-closure preload"),
        Parameter("damping_4_3", "rotational_damping", "N*mm*s/rad", 2e-3, 0.0, 0.03, 5e-3,
                  "shared", "damping", "viscous damping of the tape-spring fold 4-3"),
        Parameter("damping_kapton", "rotational_damping", "N*mm*s/rad", 0.5e-3, 0.0, 0.01, 2e-3,
                  "shared", "damping", "viscous damping of each Kapton fold (2-1, 3-2, 1-4)"),
        Parameter("stop_angle", "angle", "deg", 1.0 * DEG, 0.05 * DEG, 5.0 * DEG, 1.0 * DEG,
                  "shared", "stop", "deployed stop: fold angle at which the chamfered edges meet"),
        # The stop's upper bounds are what the residual model's RK4 option (EngineSettings:
        # 0.25 ms) integrates stably at the fastest arrival the other bounds allow: a stop
        # damping of 8 N·m·s/rad (stiffness 20000 N·m/rad) already breaks the engine's
        # work-energy guard at the impact, so a fit could wander into candidates that all diverge.
        Parameter("stop_stiffness", "rotational_stiffness", "N*m/rad", 5000.0, 200.0, 10000.0, None,
                  "shared", "stop", "stiffness of the deployed-stop contact"),
        Parameter("stop_damping", "rotational_damping", "N*m*s/rad", 2.5, 0.0, 5.0, None,
                  "shared", "stop", "damping of the deployed-stop contact"),
        Parameter("offload_line_length", "length", "m", 1.83, 0.5, 5.0, 0.2, "shared", "lab",
                  "length of the counterweighted gravity-offload lines (with gravity on)"),
        Parameter("initial_fold", "angle", "deg", 178.0 * DEG, 160.0 * DEG, 179.9 * DEG, 0.2 * DEG,
                  "trial", "trial", "fold 4-3 angle at release (start and prior centre: the "
                  "measured release state; bounds +/- 3 deg about it)"),
        Parameter("release_offset", "time", "ms", 0.0, -0.03, 0.03, 0.01, "trial", "trial",
                  "true release instant minus the detected one"),
    ]
    # Monotone moment law: knot moments as non-negative increments (N·m) from the deployed end.
    # The a-priori curve: 0 at deployed, about the steady moment of two tapes (0.11 N·m) from
    # 30 deg, rising slowly toward full fold.
    for k, deg in enumerate(SPLINE_KNOTS_DEG):
        nominal = (0.0, 0.1, 0.01, 0.01, 0.01)[k] if k < 5 else 0.01
        p.append(Parameter(f"spline_moment_{k}", "moment", "N*mm", nominal, 0.0, 0.05 if k == 0
                           else 1.0, None, "shared", "spline",
                           f"monotone moment law: moment increment from the previous knot to "
                           f"{deg:g} deg (the knot moment is the sum of the increments up to it)"))
    return {x.name: x for x in p}


CATALOGUE: dict[str, Parameter] = _catalogue()
"""Every parameter the residual model can apply, by name (SI nominal values and bounds)."""

LAWS = ("tape_spring", "monotone_spline")
"""Fold 4-3 primary-moment laws a fit can use."""


def _si(spec: Any, par: Parameter, key: str, where: str) -> float:
    """SI value of a quantity string (or a bare number for a dimensionless parameter)."""
    if par.quantity == "dimensionless":
        if isinstance(spec, str):
            parts = spec.split()
            if len(parts) == 2 and parts[1] == "1":
                spec = parts[0]
        try:
            return float(spec)
        except (TypeError, ValueError) as err:
            raise ParameterError(f"{where}: {par.name}.{key}: {spec!r} is not a number") from err
    try:
        return parse_quantity(spec, par.quantity)
    except UnitError as err:
        raise ParameterError(
            f"{where}: {par.name}.{key}: {err} ({par.name} is a {par.quantity.replace('_', ' ')})"
        ) from err


@dataclass(frozen=True)
class ParameterSet:
    """What one fit estimates and what it holds fixed.

    Attributes:
        estimate: the estimated parameters, in order (shared ones first, then per-trial ones).
        fixed: values (SI) of catalogue parameters held fixed (others keep their nominal).
        law: fold 4-3 primary-moment law, one of :data:`LAWS`.
    """

    estimate: tuple[Parameter, ...]
    fixed: Mapping[str, float]
    law: str = "tape_spring"

    def __post_init__(self) -> None:
        if self.law not in LAWS:
            raise ParameterError(f"law {self.law!r} is not one of {LAWS}")
        names = [p.name for p in self.estimate]
        if len(set(names)) != len(names):
            raise ParameterError(f"a parameter is listed twice in {names}")
        wrong = [p.name for p in self.estimate if p.group in ("tape", "spline")
                 and p.group != ("tape" if self.law == "tape_spring" else "spline")]
        if wrong:
            raise ParameterError(f"{wrong} do not belong to the {self.law} law")
        for p in self.estimate:
            if not (p.lower < p.upper and p.lower <= p.nominal <= p.upper):
                raise ParameterError(f"{p.name}: need lower < upper and the start within them")

    @property
    def shared(self) -> tuple[Parameter, ...]:
        """The parameters common to every trial."""
        return tuple(p for p in self.estimate if p.scope == "shared")

    @property
    def per_trial(self) -> tuple[Parameter, ...]:
        """The parameters estimated once per trial."""
        return tuple(p for p in self.estimate if p.scope == "trial")

    def values(self, estimated: Mapping[str, float] | None = None) -> dict[str, float]:
        """Every catalogue value (SI): nominal, overridden by ``fixed``, then by ``estimated``."""
        out = {name: p.nominal for name, p in CATALOGUE.items()}
        out.update(self.fixed)
        out.update(estimated or {})
        return out


def parameter_set(
    names: Iterable[str],
    *,
    law: str = "tape_spring",
    fixed: Mapping[str, float] | None = None,
    overrides: Mapping[str, Mapping[str, float | None]] | None = None,
    per_trial: Iterable[str] = (),
) -> ParameterSet:
    """A :class:`ParameterSet` from catalogue names (shared first, then per trial).

    ``overrides`` maps a name to replaced fields in SI (``{"damping_4_3": {"upper": 0.01}}``,
    ``nominal`` is the start value); ``fixed`` holds catalogue values (SI) that are not estimated;
    ``per_trial`` names shared catalogue parameters estimated once per trial instead (the
    trial-to-trial scatter of a tape's stiffness, of a damping).
    """
    chosen = []
    per_trial = set(per_trial)
    for name in names:
        if name not in CATALOGUE:
            raise ParameterError(f"unknown parameter {name!r} (known: {', '.join(CATALOGUE)})")
        par = replace(CATALOGUE[name], **dict((overrides or {}).get(name, {})))
        chosen.append(replace(par, scope="trial") if name in per_trial else par)
    if per_trial - set(names):
        raise ParameterError(f"per_trial names parameters not estimated: {sorted(per_trial - set(names))}")
    chosen.sort(key=lambda p: p.scope != "shared")
    fixed = dict(fixed or {})
    unknown = set(fixed) - set(CATALOGUE)
    if unknown:
        raise ParameterError(f"fixed values for unknown parameters {sorted(unknown)}")
    return ParameterSet(tuple(chosen), fixed, law)


def read_parameter_file(path: str | Path) -> ParameterSet:
    """A :class:`ParameterSet` from a YAML parameter file (see the module docstring).

    Raises:
        ParameterError: unreadable file, unknown parameter or key, a number without its unit or
            in a unit of the wrong kind; the message names the file, the parameter and why.
    """
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise ParameterError(f"{path}: cannot read the parameter file: {err}") from err
    if not isinstance(data, dict) or not isinstance(data.get("estimate"), dict):
        raise ParameterError(f"{path}: expected a mapping with an 'estimate' mapping")
    unknown_top = set(data) - {"law", "estimate", "fixed"}
    if unknown_top:
        raise ParameterError(f"{path}: unknown keys {sorted(unknown_top)} (law, estimate, fixed)")
    keys = {"start": "nominal", "lower": "lower", "upper": "upper", "prior_sd": "prior_sd",
            "per_trial": "per_trial"}
    overrides: dict[str, dict[str, float | None]] = {}
    per_trial = []
    for name, spec in data["estimate"].items():
        if name not in CATALOGUE:
            raise ParameterError(f"{path}: unknown parameter {name!r} (known: {', '.join(CATALOGUE)})")
        spec = spec or {}
        if not isinstance(spec, dict) or set(spec) - set(keys):
            raise ParameterError(f"{path}: {name}: expected a mapping with keys among {list(keys)}")
        par = CATALOGUE[name]
        fields: dict[str, float | None] = {}
        if spec.pop("per_trial", False) is True:
            per_trial.append(name)
        for key, value in spec.items():
            fields[keys[key]] = None if (key == "prior_sd" and value is None) else _si(
                value, par, key, str(path))
        if fields.get("prior_sd") is not None and not fields["prior_sd"] > 0:
            raise ParameterError(f"{path}: {name}.prior_sd must be > 0")
        overrides[name] = fields
    fixed = {}
    for name, value in (data.get("fixed") or {}).items():
        if name not in CATALOGUE:
            raise ParameterError(f"{path}: unknown fixed parameter {name!r}")
        fixed[name] = _si(value, CATALOGUE[name], "value", str(path))
    try:
        return parameter_set(list(overrides), law=str(data.get("law", "tape_spring")),
                             fixed=fixed, overrides=overrides, per_trial=per_trial)
    except ParameterError as err:
        raise ParameterError(f"{path}: {err}") from err


def prior_residuals(params: Iterable[Parameter], x: np.ndarray) -> np.ndarray:
    """Gaussian prior terms ``(x - nominal) / prior_sd`` of the parameters that have one."""
    return np.array([(v - p.nominal) / p.prior_sd for p, v in zip(params, x, strict=True)
                     if p.prior_sd is not None])


PER_TRIAL_SCATTER = ("tape_modulus_scale", "damping_4_3", "damping_kapton")
"""Shared catalogue parameters a joint fit estimates per trial by default: what scatters from
one test to the next (a tape's stiffness, the losses), beside each trial's own start."""
DEFAULT_JOINT_FIT = ("tape_peak_to_steady", "preload_onset", "preload_stiffness",
                     "stop_stiffness", "stop_damping", *PER_TRIAL_SCATTER, "initial_fold",
                     "release_offset")
"""What a joint fit of several trials estimates by default (with :data:`PER_TRIAL_SCATTER`
per trial): the hinge's shape shared, each test's stiffness, losses and start its own."""
DEFAULT_SELF_FIT = (*PER_TRIAL_SCATTER, "initial_fold", "release_offset")
"""What a fit to one trial estimates by default, the shared shape held at a joint fit's values."""
