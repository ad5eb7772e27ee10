"""Fixed-order linear algebra: results that do not depend on the host's CPU.

``@``, ``np.dot``, ``np.linalg.norm`` and ``np.linalg.solve`` call BLAS/LAPACK, and
OpenBLAS picks its kernel (blocking, SIMD width, FMA) for the CPU it runs on, so the
same product can differ in the last bits between hosts (measured: the learned SHC
weights differed at ~1e-12 after five iterations with ``OPENBLAS_CORETYPE=Prescott``,
and wall contact amplifies that). The helpers here use only element-wise NumPy
multiplications, additions, divisions and ``sqrt``: each is one correctly rounded
IEEE 754 operation per element whatever SIMD path NumPy takes (they are separate
ufunc calls, so nothing is fused into an FMA), and every sum runs over its index in
ascending order. The same inputs therefore give the same bits on every host.

They are meant for the small matrices of the model (n × n with n = 6) and for
batches of them; the compiled hot loop has its own loops (``shcsnake.dynamics``).
``docs/guarantees.md`` ("Host independence") lists what uses them and why the
remaining BLAS calls (test references only) cannot reach an output.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["fixed_matmul", "fixed_norm", "fixed_solve", "fixed_sum", "line_slope"]


def fixed_matmul(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """``a @ b`` with NumPy's shapes, every sum Σ_k a_{…ik} b_{kj} in order k = 0, 1, ….

    a is (…, m, k) or (k,), b is (…, k, n) or (k,); leading axes broadcast and a
    1-D operand is a row (a) or column (b) vector that is dropped from the result,
    exactly as in :func:`numpy.matmul`.
    """
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.ndim == 0 or b.ndim == 0:
        raise ValueError("matmul needs arrays of at least one dimension, got a scalar")
    a2 = a[None, :] if a.ndim == 1 else a
    b2 = b[:, None] if b.ndim == 1 else b
    if a2.shape[-1] != b2.shape[-2]:
        raise ValueError(
            f"matmul: shapes {a.shape} and {b.shape} do not match "
            f"({a2.shape[-1]} != {b2.shape[-2]})"
        )
    n_k = a2.shape[-1]
    shape = np.broadcast_shapes(a2.shape[:-2], b2.shape[:-2])
    out = np.zeros((*shape, a2.shape[-2], b2.shape[-1]))
    for k in range(n_k):
        out = out + a2[..., :, k, None] * b2[..., k, None, :]
    if a.ndim == 1:
        out = out[..., 0, :]
    if b.ndim == 1:
        out = out[..., 0]
    return out


def fixed_sum(x: ArrayLike) -> float:
    """Σ x_k over all entries (in C order), one IEEE addition at a time in order
    k = 0, 1, …, starting from 0 (Python floats: no NumPy reduction, whatever its
    dispatch or blocking)."""
    total = 0.0
    for v in np.asarray(x, dtype=np.float64).ravel().tolist():
        total += v
    return total


def fixed_norm(x: ArrayLike, axis: int | None = None) -> NDArray[np.float64] | float:
    """Euclidean norm √(Σ x_k²), summed in order k = 0, 1, … over ``axis``.

    ``axis=None`` takes all entries (in C order) and returns a float, like
    ``np.linalg.norm(x)`` of a vector; an int returns the norms along that axis.
    """
    x = np.asarray(x, dtype=np.float64)
    if axis is None:
        return float(np.sqrt(fixed_matmul(x.ravel(), x.ravel())))
    xs = np.moveaxis(x, axis, -1)
    return np.sqrt(fixed_matmul(xs[..., None, :], xs[..., :, None])[..., 0, 0])


def fixed_solve(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """x with a x = b for a square non-singular a (n, n) and b (n,) or (n, m).

    Gaussian elimination with partial pivoting (the first row of largest |pivot|),
    then back substitution, in a fixed order. Raises ValueError for a singular a.
    """
    a = np.array(a, dtype=np.float64)
    x = np.array(b, dtype=np.float64)
    n = a.shape[0]
    if a.shape != (n, n) or x.shape[:1] != (n,) or x.ndim > 2:
        raise ValueError(
            f"solve needs a (n, n) and b (n,) or (n, m), got {a.shape}, {x.shape}"
        )
    for j in range(n):
        p = j + int(np.argmax(np.abs(a[j:, j])))
        if a[p, j] == 0.0:
            raise ValueError("solve: the matrix is singular")
        if p != j:
            a[[j, p]] = a[[p, j]]
            x[[j, p]] = x[[p, j]]
        for i in range(j + 1, n):
            f = a[i, j] / a[j, j]
            a[i, j:] = a[i, j:] - f * a[j, j:]
            x[i] = x[i] - f * x[j]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for k in range(i + 1, n):
            s = s - a[i, k] * x[k]
        x[i] = s / a[i, i]
    return x


def line_slope(x: ArrayLike, y: ArrayLike) -> float:
    """Least-squares slope of y on x: Σ(x − x̄)(y − ȳ) / Σ(x − x̄)², sums in order.

    The value of ``np.polyfit(x, y, 1)[0]`` (which calls LAPACK's lstsq); NaN when
    fewer than two points or all x are equal.
    """
    x = np.asarray(x, dtype=np.float64).ravel()
    y = np.asarray(y, dtype=np.float64).ravel()
    if x.shape != y.shape:
        raise ValueError(
            f"line_slope needs x and y of one length, got {x.size}, {y.size}"
        )
    if x.size < 2:
        return float("nan")
    ones = np.ones(x.size)
    dx = x - fixed_matmul(x, ones) / x.size
    dy = y - fixed_matmul(y, ones) / y.size
    sxx = float(fixed_matmul(dx, dx))
    return float(fixed_matmul(dx, dy)) / sxx if sxx > 0.0 else float("nan")
