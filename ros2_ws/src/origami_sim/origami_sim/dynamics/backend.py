"""One formulation, two executions: the compiled kernels and their interpreted (numpy) twins.

Every dynamics kernel is written once as numba-compatible Python and decorated
``@kernel`` (:mod:`origami_sim.numba_cache`). :func:`interpreted` returns the same function
running in the Python interpreter on numpy: it rebuilds the function from its ``py_func`` code
with a globals table in which every compiled callee is replaced by its own interpreted twin,
recursively (otherwise ``py_func`` would still call compiled callees). A plain-Python function
of the engine that calls kernels (e.g. :func:`origami_sim.dynamics.integrators.integrate`,
which allocates and calls the compiled loop) is rebuilt the same way. Small linear-algebra
kernels written as loops for the compiler (:mod:`origami_sim.dynamics.linalg`) declare a numpy
equivalent, which is their twin. The benchmark times both executions to report the ratio;
tests check they agree.
"""

import types
from collections.abc import Callable
from typing import Any

from numba.core.registry import CPUDispatcher

_TWINS: dict[int, Callable[..., Any]] = {}


def numpy_equivalent(kernel: CPUDispatcher, fn: Callable[..., Any]) -> None:
    """Declare ``fn`` (numpy) as the interpreted twin of the compiled ``kernel``."""
    _TWINS[id(kernel)] = fn


def interpreted(fn: Callable[..., Any]) -> Callable[..., Any]:
    """The interpreted twin of a compiled kernel, or of a plain function calling kernels.

    Any other callable passes through unchanged.
    """
    if isinstance(fn, CPUDispatcher):
        py = fn.py_func
    elif isinstance(fn, types.FunctionType) and any(
        isinstance(v, CPUDispatcher) for v in fn.__globals__.values()
    ):
        py = fn
    else:
        return fn
    key = id(fn)
    if key in _TWINS:
        return _TWINS[key]
    table: dict[str, Any] = dict(py.__globals__)
    twin = types.FunctionType(py.__code__, table, py.__name__, py.__defaults__, py.__closure__)
    twin.__doc__ = py.__doc__
    _TWINS[key] = twin  # registered before recursing: recursive kernels resolve to the twin
    for name, value in list(table.items()):
        if isinstance(value, CPUDispatcher):
            table[name] = interpreted(value)
    return twin
