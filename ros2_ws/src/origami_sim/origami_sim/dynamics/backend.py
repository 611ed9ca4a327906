"""One formulation, two executions: the compiled kernels and their interpreted (numpy) twins.

Every dynamics kernel is written once as numba-compatible Python and decorated
``@njit(cache=True)``. :func:`interpreted` returns the same function running in the Python
interpreter on numpy: it rebuilds the function from its ``py_func`` code with a globals table
in which every compiled callee is replaced by its own interpreted twin, recursively (otherwise
``py_func`` would still call compiled callees). The benchmark times both to report the ratio;
tests use it to check that the two executions agree.
"""

import types
from collections.abc import Callable
from typing import Any

from numba.core.registry import CPUDispatcher

_TWINS: dict[int, Callable[..., Any]] = {}


def interpreted(fn: Callable[..., Any]) -> Callable[..., Any]:
    """The interpreted twin of a compiled kernel ``fn`` (plain Python functions pass through)."""
    if not isinstance(fn, CPUDispatcher):
        return fn
    key = id(fn)
    if key in _TWINS:
        return _TWINS[key]
    py = fn.py_func
    table: dict[str, Any] = dict(py.__globals__)
    twin = types.FunctionType(py.__code__, table, py.__name__, py.__defaults__, py.__closure__)
    twin.__doc__ = py.__doc__
    _TWINS[key] = twin  # registered before recursing: recursive kernels resolve to the twin
    for name, value in list(table.items()):
        if isinstance(value, CPUDispatcher):
            table[name] = interpreted(value)
    return twin
