"""Hinge coefficient files (YAML) -> hinge laws in SI, converting units at this edge.

A file holds either ONE law (top-level ``law:`` key) or a sum of laws (``laws:`` list whose
items are inline law mappings or ``{file: <path relative to this file>, reading: <name>}``).
A single-law file may offer named ``readings`` (with ``default_reading``): each reading is a
``note`` plus overrides of any top-level key but ``law`` (``units`` is merged key by key;
``coefficient_scale`` maps a coefficient name to a factor). Every number that has a unit
either sits under a declared ``units:`` table or is a quantity string (``"0.15 mm"``).

Law keys per ``law:`` value:

- ``eq5_primary_moment``: units {moment, angle}, sign_map {theta1}, load_sign, eps,
  coefficients {a2..a6, b1..b4, c1, c2}.
- ``eq4_secondary_loads``: units {angle, length, moment, force}, sign_map {theta1..delta3},
  load_sign, loads {M01..N03: {a1.., b11..}}.
- ``tape_spring``: sign_map {theta1}, n_tapes, youngs_modulus, poisson_ratio, thickness,
  radius, arc_length, length, peak_moment_equal, peak_moment_opposite (per tape),
  optional linear_stiffness (per tape).
- ``spring_damper``: stiffness, damping, rest: {state name: quantity}; absent states are 0.
- ``contact_stop``: component (state name), sign_map {<component>}, stop, stiffness, damping.
- ``monotone_moment``: sign_map {theta1}, knots [angles, the first 0], moments [moments at the
  knots, non-decreasing].

A ``laws:`` file (a hinge set for fold 4-3) may also hold ``other_folds: {fold_1_4: [laws],
fold_2_1: [...], fold_3_2: [...]}`` (laws of the Kapton folds, same item format) and
``lab_loads: {gravity: "9.81 m/s^2", offload_line_length: "1.83 m"}`` (the rig's loads; the
line length is optional): a calibrated twin (``origami_calibrate``) writes both. Other top-level
keys (``provenance``, ``parameters``, ...) are documentation and ignored here.
"""

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import yaml

from origami_sim.hinges.base import HingeLaw, HingeModel, LabLoads
from origami_sim.hinges.contact import ContactStop
from origami_sim.hinges.monotone_moment import MonotoneMomentLaw
from origami_sim.hinges.primary_moment import COEFFICIENT_NAMES, PrimaryMomentEq5
from origami_sim.hinges.secondary_loads import STATE_NAMES, SecondaryLoadsEq4
from origami_sim.hinges.spring_damper import LinearSpringDamper
from origami_sim.hinges.tape_spring import TapeGeometry, TapeSpringLaw
from origami_sim.hinges.units import UnitError, parse_quantity, si_factor

COEFFICIENT_DIR = Path(__file__).resolve().parent / "coefficients"
"""The packaged coefficient files (published tables, physical law, stops, hinge sets)."""

_ANGLES = ("theta1", "theta2", "theta3")
MAX_HINGE_FILE_BYTES = 4 * 2**20
"""Largest hinge coefficient file parsed (bytes); the shipped ones are under 10 kB."""
MAX_INCLUDE_DEPTH = 8
"""Deepest chain of ``laws: [{file: ...}]`` includes followed."""


class HingeFileError(ValueError):
    """A hinge coefficient file that cannot be read; the message names the file and reason."""


def _need(spec: Mapping[str, Any], key: str, where: str) -> Any:
    if key not in spec:
        raise HingeFileError(f"{where}: missing key '{key}'")
    return spec[key]


def _sign(value: Any, where: str) -> float:
    if value not in (1, -1):
        raise HingeFileError(f"{where}: sign must be 1 or -1, got {value!r}")
    return float(value)


def _unit(units: Mapping[str, Any], quantity: str, where: str) -> float:
    try:
        return si_factor(quantity, _need(units, quantity, f"{where}: units"))
    except UnitError as err:
        raise HingeFileError(f"{where}: {err}") from err


def _quantity(spec: Mapping[str, Any], key: str, quantity: str, where: str) -> float:
    try:
        return parse_quantity(_need(spec, key, where), quantity)
    except UnitError as err:
        raise HingeFileError(f"{where}: '{key}': {err}") from err


def _state_quantity(state: str) -> str:
    return "angle" if state in _ANGLES else "length"


def apply_reading(spec: Mapping[str, Any], reading: str | None, where: str) -> dict[str, Any]:
    """The law spec with the named reading (or the default one) applied."""
    out = {k: v for k, v in spec.items() if k not in ("readings", "default_reading")}
    readings = spec.get("readings")
    if readings is None:
        if reading is not None:
            raise HingeFileError(f"{where}: no readings defined, cannot select {reading!r}")
        return out
    name = reading if reading is not None else _need(spec, "default_reading", where)
    if name not in readings:
        raise HingeFileError(f"{where}: unknown reading {name!r} (available: {list(readings)})")
    chosen = readings[name]
    if not isinstance(chosen, dict) or "note" not in chosen or "law" in chosen:
        raise HingeFileError(f"{where}: reading {name!r} needs a 'note' and cannot change 'law'")
    for key, value in chosen.items():
        if key == "units":
            out["units"] = {**out.get("units", {}), **value}
        elif key != "note":
            out[key] = value
    out["reading"] = name
    out["reading_note"] = chosen["note"]
    return out


def _eq5(spec: Mapping[str, Any], where: str) -> HingeLaw:
    units = _need(spec, "units", where)
    coefficients = dict(_need(spec, "coefficients", where))
    missing = [k for k in COEFFICIENT_NAMES if k not in coefficients]
    if missing:
        raise HingeFileError(f"{where}: coefficients missing: {', '.join(missing)}")
    for key, factor in spec.get("coefficient_scale", {}).items():
        if key not in coefficients:
            raise HingeFileError(f"{where}: coefficient_scale names unknown coefficient {key!r}")
        coefficients[key] = float(coefficients[key]) * float(factor)
    return PrimaryMomentEq5(
        coefficients,
        angle_scale=1.0 / _unit(units, "angle", where),
        moment_scale=_unit(units, "moment", where),
        angle_sign=_sign(_need(_need(spec, "sign_map", where), "theta1", where), where),
        load_sign=_sign(_need(spec, "load_sign", where), where),
        eps=float(_need(spec, "eps", where)),
        name=where,
    )


def _eq4(spec: Mapping[str, Any], where: str) -> HingeLaw:
    units = _need(spec, "units", where)
    sign_map = _need(spec, "sign_map", where)
    loads = _need(spec, "loads", where)
    load_unit = {
        name: _unit(units, "moment" if name.startswith("M") else "force", where) for name in loads
    }
    return SecondaryLoadsEq4(
        loads,
        state_scale=[1.0 / _unit(units, _state_quantity(s), where) for s in STATE_NAMES],
        load_unit=load_unit,
        state_sign=[_sign(_need(sign_map, s, f"{where}: sign_map"), where) for s in STATE_NAMES],
        load_sign=_sign(_need(spec, "load_sign", where), where),
        name=where,
    )


def _tape(spec: Mapping[str, Any], where: str) -> HingeLaw:
    try:
        geometry = TapeGeometry(
            youngs_modulus=_quantity(spec, "youngs_modulus", "pressure", where),
            poisson_ratio=float(_need(spec, "poisson_ratio", where)),
            thickness=_quantity(spec, "thickness", "length", where),
            radius=_quantity(spec, "radius", "length", where),
            arc_length=_quantity(spec, "arc_length", "length", where),
            length=_quantity(spec, "length", "length", where),
        )
    except HingeFileError:
        raise
    except (ValueError, TypeError) as err:  # a geometry no tape has (TapeGeometry says why)
        raise HingeFileError(f"{where}: {err}") from err
    k = spec.get("linear_stiffness")
    return TapeSpringLaw(
        geometry,
        peak_moment_equal=_quantity(spec, "peak_moment_equal", "moment", where),
        peak_moment_opposite=_quantity(spec, "peak_moment_opposite", "moment", where),
        n_tapes=int(_need(spec, "n_tapes", where)),
        angle_sign=_sign(_need(_need(spec, "sign_map", where), "theta1", where), where),
        linear_stiffness=None if k is None else _quantity(spec, "linear_stiffness",
                                                          "rotational_stiffness", where),
        name=where,
    )


def _per_state(spec: Mapping[str, Any], key: str, kind: str, where: str) -> list[float]:
    table = spec.get(key, {})
    unknown = set(table) - set(STATE_NAMES)
    if unknown:
        raise HingeFileError(f"{where}: '{key}' names unknown states {sorted(unknown)}")
    values = []
    for s in STATE_NAMES:
        if s not in table:
            values.append(0.0)
            continue
        rot = s in _ANGLES
        quantity = {"stiffness": "rotational_stiffness" if rot else "linear_stiffness",
                    "damping": "rotational_damping" if rot else "linear_damping",
                    "rest": _state_quantity(s)}[kind]
        values.append(_quantity(table, s, quantity, f"{where}: {key}"))
    return values


def _spring(spec: Mapping[str, Any], where: str) -> HingeLaw:
    return LinearSpringDamper(
        _per_state(spec, "stiffness", "stiffness", where),
        _per_state(spec, "damping", "damping", where),
        _per_state(spec, "rest", "rest", where),
        name=where,
    )


def _contact(spec: Mapping[str, Any], where: str) -> HingeLaw:
    state = _need(spec, "component", where)
    if state not in STATE_NAMES:
        raise HingeFileError(f"{where}: unknown component {state!r} (one of {STATE_NAMES})")
    rot = state in _ANGLES
    return ContactStop(
        component=STATE_NAMES.index(state),
        stiffness=_quantity(spec, "stiffness",
                            "rotational_stiffness" if rot else "linear_stiffness", where),
        damping=_quantity(spec, "damping", "rotational_damping" if rot else "linear_damping",
                          where),
        stop=_quantity(spec, "stop", _state_quantity(state), where),
        sign=_sign(_need(_need(spec, "sign_map", where), state, where), where),
        name=where,
    )


def _monotone(spec: Mapping[str, Any], where: str) -> HingeLaw:
    knots, moments = _need(spec, "knots", where), _need(spec, "moments", where)
    if not isinstance(knots, list) or not isinstance(moments, list):
        raise HingeFileError(f"{where}: 'knots' and 'moments' must be lists of quantities")
    try:
        x = [parse_quantity(k, "angle") for k in knots]
        m = [parse_quantity(v, "moment") for v in moments]
    except UnitError as err:
        raise HingeFileError(f"{where}: {err}") from err
    return MonotoneMomentLaw(
        x, m, angle_sign=_sign(_need(_need(spec, "sign_map", where), "theta1", where), where),
        name=where,
    )


LAW_BUILDERS: dict[str, Callable[[Mapping[str, Any], str], HingeLaw]] = {
    "eq5_primary_moment": _eq5,
    "eq4_secondary_loads": _eq4,
    "tape_spring": _tape,
    "spring_damper": _spring,
    "contact_stop": _contact,
    "monotone_moment": _monotone,
}
"""``law:`` value -> builder taking (spec with reading applied, label for messages)."""


def law_from_spec(spec: Mapping[str, Any], where: str, reading: str | None = None) -> HingeLaw:
    """Build one law from a parsed mapping; ``where`` names the source in error messages."""
    kind = _need(spec, "law", where)
    if not isinstance(kind, str) or kind not in LAW_BUILDERS:
        raise HingeFileError(f"{where}: unknown law {kind!r} (known: {', '.join(LAW_BUILDERS)})")
    label = f"{where} [{reading}]" if reading else where
    try:
        return LAW_BUILDERS[kind](apply_reading(spec, reading, where), label)
    except HingeFileError:
        raise
    except (ValueError, TypeError, KeyError, AttributeError, IndexError, OverflowError) as err:
        raise HingeFileError(f"{label}: {type(err).__name__}: {err}") from err


def read_yaml(path: Path) -> dict[str, Any]:
    """Parse a YAML mapping (at most :data:`MAX_HINGE_FILE_BYTES`), with errors naming the file."""
    try:
        if (size := path.stat().st_size) > MAX_HINGE_FILE_BYTES:
            raise HingeFileError(f"{path}: {size} bytes; the limit is {MAX_HINGE_FILE_BYTES}")
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as err:
        raise HingeFileError(f"{path}: cannot read: {err.strerror or err}") from err
    except UnicodeDecodeError as err:
        raise HingeFileError(f"{path}: not UTF-8 text (offset {err.start})") from err
    except (yaml.YAMLError, RecursionError) as err:
        reason = " ".join(str(err).split()) or type(err).__name__
        raise HingeFileError(f"{path}: not valid YAML: {reason}") from err
    if not isinstance(data, dict):
        raise HingeFileError(f"{path}: expected a mapping at the top level")
    return data


def model_from_laws(
    items: Any, base_dir: Path, where: str, name: str, *, including: tuple[Path, ...] = ()
) -> HingeModel:
    """A :class:`HingeModel` from a ``laws:`` list (inline specs or file references).

    ``including`` is the chain of files being loaded (resolved paths), so that a file that
    includes itself, directly or through others, is refused instead of recursing.
    """
    if not isinstance(items, list) or not items:
        raise HingeFileError(f"{where}: 'laws' must be a non-empty list")
    laws: list[HingeLaw] = []
    for i, item in enumerate(items):
        if not isinstance(item, dict):
            raise HingeFileError(f"{where}: laws[{i}] must be a mapping")
        if "file" in item:
            if not isinstance(item["file"], str) or not item["file"]:
                raise HingeFileError(f"{where}: laws[{i}].file must be a path (text)")
            reading = item.get("reading")
            if reading is not None and not isinstance(reading, str):
                raise HingeFileError(f"{where}: laws[{i}].reading must be a name (text)")
            laws.extend(load_hinge_file(base_dir / item["file"], reading, including=including).laws)
        else:
            laws.append(law_from_spec(item, f"{where}: laws[{i}]", item.get("reading")))
    return HingeModel(laws, name=name)


OTHER_FOLDS = ("fold_1_4", "fold_2_1", "fold_3_2")
"""Folds a hinge-set file's ``other_folds`` may name (fold 4-3 is the set's own ``laws``)."""


def _other_folds(spec: Any, path: Path) -> dict[str, HingeModel]:
    if spec is None:
        return {}
    where = f"{path}: other_folds"
    if not isinstance(spec, dict) or set(spec) - set(OTHER_FOLDS):
        raise HingeFileError(f"{where}: expected a mapping with keys among {OTHER_FOLDS}")
    return {fold: model_from_laws(items, path.parent, f"{where}: {fold}", fold)
            for fold, items in spec.items()}


def _lab_loads(spec: Any, path: Path) -> LabLoads | None:
    if spec is None:
        return None
    where = f"{path}: lab_loads"
    if not isinstance(spec, dict) or set(spec) - {"gravity", "offload_line_length"}:
        raise HingeFileError(f"{where}: expected keys 'gravity' and optional 'offload_line_length'")
    gravity = _quantity(spec, "gravity", "acceleration", where)
    line = spec.get("offload_line_length")
    length = None if line is None else _quantity(spec, "offload_line_length", "length", where)
    if not gravity >= 0 or (length is not None and not length > 0):
        raise HingeFileError(f"{where}: need gravity >= 0 and a positive line length")
    return LabLoads(gravity, length)


def load_hinge_file(
    path: str | Path, reading: str | None = None, *, including: tuple[Path, ...] = ()
) -> HingeModel:
    """Load a coefficient file (one law, or a ``laws:`` sum) as a :class:`HingeModel` in SI.

    Raises:
        HingeFileError: An unreadable or invalid file, a file that includes itself (directly or
            through others), or includes nested deeper than :data:`MAX_INCLUDE_DEPTH`.
    """
    path = Path(path)
    resolved = path.resolve()
    if resolved in including:
        chain = " -> ".join(p.name for p in (*including, resolved))
        raise HingeFileError(f"{path}: includes itself ({chain})")
    if len(including) >= MAX_INCLUDE_DEPTH:
        raise HingeFileError(f"{path}: includes nested deeper than {MAX_INCLUDE_DEPTH} files")
    data = read_yaml(path)
    name = str(data.get("name", path.stem))
    if "laws" in data:
        if reading is not None:
            raise HingeFileError(f"{path}: readings apply to single-law files, not to a 'laws' sum")
        model = model_from_laws(
            data["laws"], path.parent, str(path), name, including=(*including, resolved)
        )
        model.other_folds = _other_folds(data.get("other_folds"), path)
        model.lab_loads = _lab_loads(data.get("lab_loads"), path)
        return model
    if "law" not in data:
        raise HingeFileError(f"{path}: neither a 'law' nor a 'laws' key")
    law = law_from_spec(data, str(path), reading)
    chosen = reading if reading is not None else data.get("default_reading")
    law.name = f"{name} [{chosen}]" if chosen else name
    return HingeModel([law], name=name)
