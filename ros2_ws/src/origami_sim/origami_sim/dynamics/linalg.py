"""Small dense linear algebra for the compiled kernels (6x6 and smaller).

Inside numba, ``@`` and ``np.linalg`` call BLAS/LAPACK, whose per-call overhead (about 1 us)
dwarfs the arithmetic of a 6x6 product; these explicit loops compile to tight code instead.
The ``*_to`` forms write into a caller's buffer, so per-body loops need no heap allocation.
Their interpreted twins (:mod:`origami_sim.dynamics.backend`) are the numpy equivalents noted on
each function, so the numpy reference path evaluates the same equations with numpy.
"""

import numpy as np
from numba import njit

from origami_sim.dynamics.backend import numpy_equivalent


@njit(cache=True)
def mm_to(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> None:
    """``C[:] = A @ B`` in place (``C`` must not overlap ``A`` or ``B``)."""
    n, k = A.shape
    m = B.shape[1]
    for i in range(n):
        for j in range(m):
            C[i, j] = 0.0
        for r in range(k):
            a = A[i, r]
            if a != 0.0:
                for j in range(m):
                    C[i, j] += a * B[r, j]


@njit(cache=True)
def mm(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``A @ B``."""
    C = np.empty((A.shape[0], B.shape[1]))
    mm_to(A, B, C)
    return C


@njit(cache=True)
def tmm_to(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> None:
    """``C[:] = A.T @ B`` in place (``C`` must not overlap ``A`` or ``B``)."""
    k, n = A.shape
    m = B.shape[1]
    for i in range(n):
        for j in range(m):
            C[i, j] = 0.0
    for r in range(k):
        for i in range(n):
            a = A[r, i]
            if a != 0.0:
                for j in range(m):
                    C[i, j] += a * B[r, j]


@njit(cache=True)
def tmm(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``A.T @ B``."""
    C = np.empty((A.shape[1], B.shape[1]))
    tmm_to(A, B, C)
    return C


@njit(cache=True)
def mv_to(A: np.ndarray, x: np.ndarray, y: np.ndarray) -> None:
    """``y[:] = A @ x`` in place (``y`` must not overlap ``A`` or ``x``)."""
    n, k = A.shape
    for i in range(n):
        s = 0.0
        for r in range(k):
            s += A[i, r] * x[r]
        y[i] = s


@njit(cache=True)
def mv(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``A @ x``."""
    y = np.empty(A.shape[0])
    mv_to(A, x, y)
    return y


@njit(cache=True)
def tmv_to(A: np.ndarray, x: np.ndarray, y: np.ndarray) -> None:
    """``y[:] = A.T @ x`` in place (``y`` must not overlap ``A`` or ``x``)."""
    k, n = A.shape
    for i in range(n):
        y[i] = 0.0
    for r in range(k):
        xr = x[r]
        if xr != 0.0:
            for i in range(n):
                y[i] += A[r, i] * xr


@njit(cache=True)
def tmv(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``A.T @ x``."""
    y = np.empty(A.shape[1])
    tmv_to(A, x, y)
    return y


@njit(cache=True)
def congruence(X: np.ndarray, A: np.ndarray) -> np.ndarray:
    """``X.T @ A @ X``."""
    return tmm(X, mm(A, X))


@njit(cache=True)
def dot(x: np.ndarray, y: np.ndarray) -> float:
    """``x @ y`` for vectors."""
    s = 0.0
    for i in range(x.shape[0]):
        s += x[i] * y[i]
    return s


@njit(cache=True)
def cross_to(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> None:
    """``c[:] = np.cross(a, b)`` in place for 3-vectors (``c`` must not overlap ``a`` or ``b``)."""
    c[0] = a[1] * b[2] - a[2] * b[1]
    c[1] = a[2] * b[0] - a[0] * b[2]
    c[2] = a[0] * b[1] - a[1] * b[0]


@njit(cache=True)
def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.cross(a, b)`` for 3-vectors."""
    c = np.empty(3)
    cross_to(a, b, c)
    return c


@njit(cache=True)
def solve(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``np.linalg.solve(A, B)`` for a matrix right-hand side (Gaussian elimination, pivoting)."""
    n = A.shape[0]
    m = B.shape[1]
    M = A.copy()
    X = B.copy()
    for c in range(n):
        piv = c
        for r in range(c + 1, n):
            if abs(M[r, c]) > abs(M[piv, c]):
                piv = r
        if piv != c:
            for j in range(n):
                t = M[c, j]
                M[c, j] = M[piv, j]
                M[piv, j] = t
            for j in range(m):
                t = X[c, j]
                X[c, j] = X[piv, j]
                X[piv, j] = t
        d = M[c, c]
        for r in range(c + 1, n):
            f = M[r, c] / d
            if f != 0.0:
                for j in range(c, n):
                    M[r, j] -= f * M[c, j]
                for j in range(m):
                    X[r, j] -= f * X[c, j]
    for c in range(n - 1, -1, -1):
        for j in range(m):
            s = X[c, j]
            for k in range(c + 1, n):
                s -= M[c, k] * X[k, j]
            X[c, j] = s / M[c, c]
    return X


@njit(cache=True)
def inv(A: np.ndarray) -> np.ndarray:
    """``np.linalg.inv(A)``."""
    return solve(A, np.eye(A.shape[0]))


numpy_equivalent(mm_to, lambda A, B, C: np.matmul(A, B, out=C))
numpy_equivalent(tmm_to, lambda A, B, C: np.matmul(A.T, B, out=C))
numpy_equivalent(mv_to, lambda A, x, y: np.matmul(A, x, out=y))
numpy_equivalent(tmv_to, lambda A, x, y: np.matmul(A.T, x, out=y))
numpy_equivalent(mm, np.matmul)
numpy_equivalent(tmm, lambda A, B: A.T @ B)
numpy_equivalent(mv, np.matmul)
numpy_equivalent(tmv, lambda A, x: A.T @ x)
numpy_equivalent(congruence, lambda X, A: X.T @ A @ X)
numpy_equivalent(dot, np.dot)
numpy_equivalent(cross, np.cross)
numpy_equivalent(solve, np.linalg.solve)
numpy_equivalent(inv, np.linalg.inv)
