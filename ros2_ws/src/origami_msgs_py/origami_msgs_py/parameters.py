"""Node parameters as data: one table per node, from which everything about them is derived.

A :class:`ParameterSpec` row holds a parameter's name, type, default, unit, range and meaning.
From a node's table (a tuple of rows) come:

- the values a node runs with, checked ROS-free (:func:`check`: one line naming the parameter,
  the value and what was expected; :class:`ParameterError`),
- the rclpy declarations (:func:`declare`: ``ParameterDescriptor`` with ``floating_point_range``
  / ``integer_range``, ``read_only`` unless settable at run time),
- the ``--help`` text (:func:`help_text`, :func:`wants_help`) and the README's parameter tables
  (:func:`markdown_table`, kept equal by ``tests/test_readme.py``).

Types are the ROS 2 parameter types, spelled as ``ros2 param`` does: ``string``, ``double``,
``integer``, ``bool``, ``string_array``. As in ROS, an integer is not a double: ``rate:=2`` is
refused (``rate:=2.0``). Ranges are inclusive (``minimum``/``maximum``); ``positive`` asks for a
value strictly above zero (not expressible as an rclpy range, so checked here and stated in
``additional_constraints``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

TYPES = ("string", "double", "integer", "bool", "string_array")


class ParameterError(ValueError):
    """A parameter value a node cannot run with; the text is one line naming it."""


@dataclass(frozen=True)
class ParameterSpec:
    """One node parameter.

    Attributes:
        name: Parameter name.
        type: One of :data:`TYPES`.
        default: Default value (of ``type``; ``()`` for an empty string array).
        text: What it means (one sentence or two; Markdown allowed, no ``|``).
        unit: SI unit of a number (``s``, ``Hz``, ``deg``...), ``""`` when dimensionless.
        minimum: Inclusive lower bound of a number, or ``None``.
        maximum: Inclusive upper bound of a number, or ``None``.
        positive: The number must be strictly greater than zero.
        choices: The allowed values of a string (empty: any).
        required: A non-empty value must be given.
        runtime: Settable while the node runs (otherwise read-only).
        constraint: Further constraint in words (shown in help, README, descriptor).
        placeholder: What to write for a required value in examples (``<bag directory>``).
    """

    name: str
    type: str
    default: Any
    text: str
    unit: str = ""
    minimum: float | None = None
    maximum: float | None = None
    positive: bool = False
    choices: tuple[str, ...] = ()
    required: bool = False
    runtime: bool = False
    constraint: str = ""
    placeholder: str = ""

    def __post_init__(self) -> None:
        if self.type not in TYPES:
            raise ValueError(f"parameter {self.name}: type {self.type!r} is not one of {TYPES}")

    @property
    def range_text(self) -> str:
        """The allowed values in words: ``> 0``, ``0 to 99``, ``rk4 | adaptive``, ``""``."""
        parts = []
        if self.choices:
            parts.append(" \\| ".join(f"`{c}`" if c else '`""`' for c in self.choices))
        if self.positive:
            parts.append("> 0")
        if self.minimum is not None and self.maximum is not None:
            parts.append(f"{_number(self.minimum)} to {_number(self.maximum)}")
        elif self.minimum is not None:
            parts.append(f">= {_number(self.minimum)}")
        elif self.maximum is not None:
            parts.append(f"<= {_number(self.maximum)}")
        if self.constraint:
            parts.append(self.constraint)
        return ", ".join(parts)

    @property
    def default_text(self) -> str:
        """The default as it would be written on the command line."""
        if self.required:
            return "(required)"
        return _literal(self.default, self.type)

    def example(self) -> str:
        """A well-typed ``name:=value`` (the default, or a placeholder)."""
        value = self.default
        if self.placeholder:
            return f"{self.name}:={self.placeholder}"
        if self.type == "string_array" and not value:
            return f"{self.name}:=[a, b]"
        if self.type == "string" and value == "":
            return f"{self.name}:=text"
        return f"{self.name}:={_literal(value, self.type)}"

    def check(self, value: Any) -> Any:
        """``value`` (as rcl parsed it; ``None`` = not given) checked and normalised.

        Raises:
            ParameterError: Wrong type or out of range; the text names the parameter, the value
                and what was expected.
        """
        if value is None:
            value = self.default
        expected = _TYPE_CHECKS[self.type]
        if not expected(value):
            given = _literal(value, _type_of(value))
            raise ParameterError(
                f"parameter {self.name}:={given} is {_article(_type_of(value))}; expected "
                f"{_article(self.type)}{self._in_range()} (e.g. {self.example()})"
            )
        if self.type == "string_array":
            value = tuple(value)
        if self.required and not value:
            raise ParameterError(
                f"parameter {self.name} is required: --ros-args -p {self.example()}"
            )
        if self.choices and value not in self.choices:
            raise ParameterError(
                f"parameter {self.name}:={_literal(value, self.type)} is not one of "
                f"{', '.join(repr(c) for c in self.choices)}"
            )
        if self.type in ("double", "integer") and not self._within(value):
            raise ParameterError(
                f"parameter {self.name}:={_literal(value, self.type)} is out of range; expected "
                f"{_article(self.type)}{self._in_range()}"
            )
        return value

    def _within(self, value: float) -> bool:
        return (
            math.isfinite(value)
            and (not self.positive or value > 0)
            and (self.minimum is None or value >= self.minimum)
            and (self.maximum is None or value <= self.maximum)
        )

    def _in_range(self) -> str:
        text = self.range_text.replace("\\|", "|").replace("`", "")
        unit = f" {self.unit}" if self.unit else ""
        return f" ({text}{unit})" if text else (f" ({self.unit})" if self.unit else "")

    def descriptor(self) -> Any:
        """The rclpy ``ParameterDescriptor`` (type, description with unit, range, read-only)."""
        from rcl_interfaces.msg import (
            FloatingPointRange,
            IntegerRange,
            ParameterDescriptor,
            ParameterType,
        )

        kinds = {
            "string": ParameterType.PARAMETER_STRING,
            "double": ParameterType.PARAMETER_DOUBLE,
            "integer": ParameterType.PARAMETER_INTEGER,
            "bool": ParameterType.PARAMETER_BOOL,
            "string_array": ParameterType.PARAMETER_STRING_ARRAY,
        }
        unit = f" ({self.unit})" if self.unit else ""
        descriptor = ParameterDescriptor(
            name=self.name,
            type=kinds[self.type],
            description=_plain(self.text) + unit,
            additional_constraints=_plain(self.range_text),
            read_only=not self.runtime,
        )
        low = self.minimum if self.minimum is not None else (0 if self.positive else None)
        if self.type == "double" and (low is not None or self.maximum is not None):
            descriptor.floating_point_range = [
                FloatingPointRange(
                    from_value=float(low if low is not None else -math.inf),
                    to_value=float(self.maximum if self.maximum is not None else math.inf),
                    step=0.0,
                )
            ]
        elif self.type == "integer" and (low is not None or self.maximum is not None):
            descriptor.integer_range = [
                IntegerRange(
                    from_value=int(low if low is not None else -(2**63)),
                    to_value=int(self.maximum if self.maximum is not None else 2**63 - 1),
                    step=1,
                )
            ]
        return descriptor


ParameterTable = Sequence[ParameterSpec]


def check(table: ParameterTable, given: Mapping[str, Any]) -> dict[str, Any]:
    """Every parameter's value: ``given`` (``None`` = not given) checked against ``table``.

    Raises:
        ParameterError: The first bad value (one line naming it).
    """
    return {spec.name: spec.check(given.get(spec.name)) for spec in table}


def declare(node: Any, table: ParameterTable) -> dict[str, Any]:
    """Declare ``table`` on an rclpy node from its overrides; returns the checked values.

    Each parameter is first declared dynamically typed, so a wrongly typed override reaches
    :meth:`ParameterSpec.check` (one line) instead of an rclpy traceback, then re-declared with
    its typed descriptor and the checked value.

    Raises:
        ParameterError: A value of the wrong type or out of range.
    """
    from rcl_interfaces.msg import ParameterDescriptor
    from rclpy.parameter import Parameter

    values: dict[str, Any] = {}
    for spec in table:
        untyped = ParameterDescriptor(name=spec.name, dynamic_typing=True)
        given = node.declare_parameter(spec.name, None, untyped).value
        node.undeclare_parameter(spec.name)
        value = spec.check(given)
        values[spec.name] = value
        if spec.type == "string_array" and not value:
            node.declare_parameter(spec.name, Parameter.Type.STRING_ARRAY, spec.descriptor())
        else:
            declared = list(value) if spec.type == "string_array" else value
            node.declare_parameter(spec.name, declared, spec.descriptor(), ignore_override=True)
    return values


def wants_help(argv: Iterable[str]) -> bool:
    """Whether the command line asks for ``-h`` / ``--help`` (before any ``--ros-args``)."""
    for arg in argv:
        if arg == "--ros-args":
            return False
        if arg in ("-h", "--help"):
            return True
    return False


def help_text(node: str, summary: str, table: ParameterTable) -> str:
    """``--help`` of a node: usage, what it does, and its parameters."""
    width = max(len(spec.name) for spec in table)
    lines = [
        f"usage: {node} [--ros-args -p name:=value ...]",
        "",
        summary.strip(),
        "",
        "parameters (type, default, unit and range; read-only unless marked 'settable'):",
    ]
    for spec in table:
        facts = [spec.type, "required" if spec.required else f"default {spec.default_text}"]
        if spec.unit:
            facts.append(spec.unit)
        if spec.range_text:
            facts.append(_plain(spec.range_text))
        if spec.runtime:
            facts.append("settable")
        lines.append(f"  {spec.name:<{width}}  {_plain(spec.text)}")
        lines.append(f"  {'':<{width}}  [{'; '.join(facts)}]")
    return "\n".join(lines) + "\n"


def markdown_table(table: ParameterTable) -> str:
    """The README table of a node's parameters."""
    rows = [
        "| parameter | type | default | unit | range | meaning |",
        "|---|---|---|---|---|---|",
    ]
    for spec in table:
        default = spec.default_text if spec.required else f"`{spec.default_text}`"
        text = spec.text + ("; settable at run time" if spec.runtime else "")
        rows.append(
            f"| `{spec.name}` | {spec.type} | {default} | {spec.unit or '-'} "
            f"| {spec.range_text or '-'} | {text} |"
        )
    return "\n".join(rows) + "\n"


def _plain(text: str) -> str:
    return text.replace("\\|", "|").replace("`", "")


def _number(value: float) -> str:
    return f"{value:g}"


def _literal(value: Any, kind: str) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if kind == "string" or isinstance(value, str):
        return '""' if value == "" else str(value)
    if isinstance(value, float):
        text = repr(value)
        return text if any(c in text for c in ".en") else text + ".0"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_literal(v, "string") for v in value) + "]"
    return str(value)


def _type_of(value: Any) -> str:
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, float):
        return "double"
    if isinstance(value, str):
        return "string"
    if isinstance(value, list | tuple) and all(isinstance(v, str) for v in value):
        return "string_array"
    return "array" if isinstance(value, list | tuple) else type(value).__name__


def _article(kind: str) -> str:
    names = {"string_array": "a string array", "integer": "an integer", "array": "an array"}
    return names.get(kind, f"a {kind}")


_TYPE_CHECKS = {
    "string": lambda v: isinstance(v, str),
    "double": lambda v: isinstance(v, float),
    "integer": lambda v: isinstance(v, int) and not isinstance(v, bool),
    "bool": lambda v: isinstance(v, bool),
    "string_array": lambda v: isinstance(v, list | tuple) and all(isinstance(x, str) for x in v),
}
