"""Host-independent transcendental functions: NumPy's ufuncs without CPU dispatch.

NumPy dispatches its float64 transcendental ufuncs on the CPU it runs on: on a host
with AVX-512, ``np.exp``, ``log``, ``log1p``, ``expm1``, ``power``, ``arctan2``,
``arctan``, ``tan``, ``sinh``... take SVML-derived loops, elsewhere the C library's
(measured: 5-15 % of 10⁵ values of each differ in the last bit under
``NPY_DISABLE_CPU_FEATURES="X86_V4 AVX512_ICL"``; ``tanh`` also differs between the
AVX2 and the baseline loops). The list is NumPy's own (``__cpu_targets_info__``);
``tests/test_host_independence.py`` derives it from there and fails on a call of any
of them outside a compiled kernel.

The ufuncs here are compiled by numba as scalar loops over the C library's functions
(glibc's libm, the same on every x86-64 host with FMA). numba vectorises no libm call
without SVML (``numba.config.USING_SVML`` is False, asserted by the tests), so each
element is one call of the C function, exactly the value Python's ``math`` module gives
(and NumPy's baseline loops: tested bit for bit). They take NumPy's broadcasting and
return float64 arrays (NumPy scalars for scalars); out-of-domain arguments give NaN or
±inf as NumPy's do, with no warning. ``docs/guarantees.md`` ("Host independence") says
what this guarantees and what not.

This module imports numba: modules that must stay light (the tables, the scorecard)
import it inside the functions that need it.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "angle",
    "arctan",
    "arctan2",
    "cos",
    "exp",
    "expm1",
    "hanning",
    "log",
    "log10",
    "log1p",
    "power",
    "sin",
]

_ufunc = numba.vectorize(["float64(float64)"], cache=True)
_ufunc2 = numba.vectorize(["float64(float64, float64)"], cache=True)


@_ufunc
def exp(x):  # pragma: no cover - compiled
    """e**x (libm ``exp``)."""
    return math.exp(x)


@_ufunc
def expm1(x):  # pragma: no cover - compiled
    """e**x − 1 (libm ``expm1``)."""
    return math.expm1(x)


@_ufunc
def log(x):  # pragma: no cover - compiled
    """Natural logarithm (libm ``log``; −inf at 0, NaN below)."""
    return math.log(x) if x > 0.0 else (-math.inf if x == 0.0 else math.nan)


@_ufunc
def log1p(x):  # pragma: no cover - compiled
    """log(1 + x) (libm ``log1p``; −inf at −1, NaN below)."""
    return math.log1p(x) if x > -1.0 else (-math.inf if x == -1.0 else math.nan)


@_ufunc
def log10(x):  # pragma: no cover - compiled
    """Base-10 logarithm (libm ``log10``; −inf at 0, NaN below)."""
    return math.log10(x) if x > 0.0 else (-math.inf if x == 0.0 else math.nan)


@_ufunc2
def power(x, y):  # pragma: no cover - compiled
    """x**y (libm ``pow``)."""
    return math.pow(x, y)


@_ufunc
def arctan(x):  # pragma: no cover - compiled
    """Inverse tangent (libm ``atan``)."""
    return math.atan(x)


@_ufunc2
def arctan2(y, x):  # pragma: no cover - compiled
    """Four-quadrant inverse tangent of y/x (libm ``atan2``)."""
    return math.atan2(y, x)


@_ufunc
def sin(x):  # pragma: no cover - compiled
    """Sine (libm ``sin``)."""
    return math.sin(x)


@_ufunc
def cos(x):  # pragma: no cover - compiled
    """Cosine (libm ``cos``)."""
    return math.cos(x)


def angle(z: ArrayLike) -> NDArray[np.float64]:
    """The argument of complex z (rad), as ``np.angle``: atan2(imag, real)."""
    z = np.asarray(z)
    return arctan2(z.imag.astype(np.float64), z.real.astype(np.float64))


def hanning(m: int) -> NDArray[np.float64]:
    """The Hann window of ``np.hanning(m)``: 0.5 + 0.5 cos(π n/(m − 1)), n = 1−m … m−1
    in steps of 2, with the cosine of :func:`cos`."""
    if m < 1:
        return np.array([], dtype=np.float64)
    if m == 1:
        return np.ones(1)
    n = np.arange(1 - m, m, 2)
    return 0.5 + 0.5 * cos(np.pi * n / (m - 1))
