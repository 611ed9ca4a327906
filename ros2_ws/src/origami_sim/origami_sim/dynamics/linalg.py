"""Small dense linear algebra for the compiled kernels (6x6 and smaller), in place.

Inside numba, ``@`` and ``np.linalg`` call BLAS/LAPACK, whose per-call overhead (about 1 us)
and result allocation dwarf the arithmetic of a 6x6 product; these explicit loops compile to
tight code instead and write into a caller's buffer (a :class:`Workspace` field), so the step
loop allocates nothing. Operands are whole C-contiguous arrays (no column slices), so each
kernel compiles to one specialisation. Their interpreted twins
(:mod:`origami_sim.dynamics.backend`) are the numpy equivalents declared at the bottom.
"""

import numpy as np

from origami_sim.dynamics.backend import numpy_equivalent
from origami_sim.numba_cache import kernel


@kernel
def mm_to(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> None:
    """``C[:] = A @ B`` (``C`` must not overlap ``A`` or ``B``)."""
    n, k = A.shape
    m = B.shape[1]
    for i in range(n):
        for j in range(m):
            s = 0.0
            for r in range(k):
                s += A[i, r] * B[r, j]
            C[i, j] = s


@kernel
def tmm_to(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> None:
    """``C[:] = A.T @ B`` (``C`` must not overlap ``A`` or ``B``)."""
    k, n = A.shape
    m = B.shape[1]
    for i in range(n):
        for j in range(m):
            s = 0.0
            for r in range(k):
                s += A[r, i] * B[r, j]
            C[i, j] = s


@kernel
def mv_to(A: np.ndarray, x: np.ndarray, y: np.ndarray) -> None:
    """``y[:] = A @ x`` (``y`` must not overlap ``A`` or ``x``)."""
    n, k = A.shape
    for i in range(n):
        s = 0.0
        for r in range(k):
            s += A[i, r] * x[r]
        y[i] = s


@kernel
def tmv_to(A: np.ndarray, x: np.ndarray, y: np.ndarray) -> None:
    """``y[:] = A.T @ x`` (``y`` must not overlap ``A`` or ``x``)."""
    k, n = A.shape
    for i in range(n):
        s = 0.0
        for r in range(k):
            s += A[r, i] * x[r]
        y[i] = s


@kernel
def mm_cols_add_to(A: np.ndarray, m: int, n: int, X: np.ndarray, c0: int, c1: int,
                   out: np.ndarray) -> None:
    """``out[:m, c] += A[:m, :n] @ X[:n, c]`` for columns ``c0 <= c < c1``, the column loop
    innermost (it vectorises across right-hand sides); each column sums in ``k`` order."""
    for a in range(m):
        for k in range(n):
            Aak = A[a, k]
            for c in range(c0, c1):
                out[a, c] += Aak * X[k, c]


@kernel
def tmm_cols_sub_to(A: np.ndarray, m: int, n: int, X: np.ndarray, c0: int, c1: int,
                    out: np.ndarray) -> None:
    """``out[:n, c] -= A[:m, :n].T @ X[:m, c]`` for columns ``c0 <= c < c1``, the column loop
    innermost; each column subtracts in row order of ``A``."""
    for k in range(n):
        for b in range(m):
            Abk = A[b, k]
            for c in range(c0, c1):
                out[k, c] -= Abk * X[b, c]


@kernel
def dot(x: np.ndarray, y: np.ndarray) -> float:
    """``x @ y`` for vectors."""
    s = 0.0
    for i in range(x.shape[0]):
        s += x[i] * y[i]
    return s


@kernel
def cross_to(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> None:
    """``c[:] = a × b`` for 3-vectors (``c`` must not overlap ``a`` or ``b``)."""
    c0 = a[1] * b[2] - a[2] * b[1]
    c1 = a[2] * b[0] - a[0] * b[2]
    c2 = a[0] * b[1] - a[1] * b[0]
    c[0] = c0
    c[1] = c1
    c[2] = c2


@kernel
def cholesky_to(A: np.ndarray, n: int, L: np.ndarray) -> None:
    """Lower Cholesky factor of the leading ``n x n`` block of SPD ``A``: ``A = L L^T`` (upper part 0)."""
    for j in range(n):
        s = A[j, j]
        for k in range(j):
            s -= L[j, k] * L[j, k]
        d = np.sqrt(s)
        L[j, j] = d
        for i in range(j + 1, n):
            t = A[i, j]
            for k in range(j):
                t -= L[i, k] * L[j, k]
            L[i, j] = t / d
        for i in range(j):
            L[i, j] = 0.0


@kernel
def cholesky_solve_to(L: np.ndarray, n: int, b: np.ndarray) -> None:
    """``b[:n] = (L L^T)^-1 b[:n]`` in place (forward then back substitution)."""
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * b[k]
        b[i] = s / L[i, i]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for k in range(i + 1, n):
            s -= L[k, i] * b[k]
        b[i] = s / L[i, i]


@kernel
def spd_inverse_to(A: np.ndarray, n: int, L: np.ndarray, Ainv: np.ndarray) -> None:
    """``Ainv[:n, :n] = A[:n, :n]^-1`` of an SPD block via its Cholesky factor (``L`` is scratch)."""
    cholesky_to(A, n, L)
    for j in range(n):
        for i in range(n):
            Ainv[i, j] = 1.0 if i == j else 0.0
    for j in range(n):  # column j of the inverse: L L^T x = e_j, written into row j (symmetric)
        col = Ainv[j]
        cholesky_solve_to(L, n, col)


numpy_equivalent(mm_to, lambda A, B, C: np.matmul(A, B, out=C))
numpy_equivalent(tmm_to, lambda A, B, C: np.matmul(A.T, B, out=C))
numpy_equivalent(mv_to, lambda A, x, y: np.matmul(A, x, out=y))
numpy_equivalent(tmv_to, lambda A, x, y: np.matmul(A.T, x, out=y))
numpy_equivalent(mm_cols_add_to, lambda A, m, n, X, c0, c1, out:
                 out[:m, c0:c1].__iadd__(A[:m, :n] @ X[:n, c0:c1]))
numpy_equivalent(tmm_cols_sub_to, lambda A, m, n, X, c0, c1, out:
                 out[:n, c0:c1].__isub__(A[:m, :n].T @ X[:m, c0:c1]))
numpy_equivalent(dot, np.dot)
