"""No output may depend on the host's CPU: no BLAS/LAPACK on a path to a result.

BLAS and LAPACK (OpenBLAS here) choose their kernels for the CPU they run on, so a
product or a solve can differ in the last bits between hosts, and the simulation
amplifies such differences. The package therefore does its linear algebra with
:mod:`shcsnake._fixed` (fixed summation order, element-wise IEEE operations only).

* A static scan (AST) of ``src/shcsnake`` finds every operation that dispatches to
  BLAS/LAPACK and fails on any outside :data:`ALLOWED`, the one allow-list.
* The scanner is shown to catch planted snippets, so it cannot pass by seeing nothing.
* The allow-listed NumPy twins are shown to be unreachable from the package's
  other code (they are test references).
* The helpers of ``_fixed`` match NumPy to ~1e-14 and equal a plain Python loop
  in ascending order bit for bit.
* The same scan finds every call of a NumPy ufunc whose float64 loops NumPy
  dispatches on the CPU (the list comes from NumPy's own ``__cpu_targets_info__``)
  and every ``**`` that could reach NumPy's dispatched ``power``, outside compiled
  kernels and :data:`ALLOWED_UFUNC`; the package uses :mod:`shcsnake._libm` instead,
  whose ufuncs are libm's, bit for bit, and NumPy's baseline loops' values.
* Two values that an AVX-512 host used to move are pinned at their baseline bytes.

``.ci/host_independence.sh`` checks the whole quick pipeline with NumPy's SIMD paths
and numba's target CPU switched (docs/guarantees.md, "Host independence").
"""

from __future__ import annotations

import ast
import math
from pathlib import Path

import numpy as np
import pytest

from shcsnake import _fixed

SRC = Path(__file__).resolve().parents[1] / "src" / "shcsnake"

_TWIN = (
    "a plain-NumPy twin of a compiled kernel, called only by the other twins "
    "(sim.run_numpy) and by tests: it cannot reach an output "
    "(test_numpy_twins_are_unreachable)"
)

#: The one allow-list: (file relative to src/shcsnake, function) -> why the BLAS call
#: there cannot reach an output.
ALLOWED: dict[tuple[str, str], str] = {
    ("dynamics.py", "link_states_numpy"): _TWIN,
    ("dynamics.py", "generalised_acceleration_numpy"): _TWIN,
    ("control/shc.py", "shc_forcing_numpy"): _TWIN,
    ("control/shc.py", "shc_step_numpy"): _TWIN,
    ("control/shc.py", "reference_numpy"): _TWIN,
}

#: Callables that run BLAS or LAPACK when given float arrays (NumPy and SciPy).
BLAS_FUNCTIONS = frozenset(
    {
        "dot",
        "vdot",
        "inner",
        "matmul",
        "tensordot",
        "einsum",
        "multi_dot",
        "matrix_power",
        "lstsq",
        "polyfit",
        "cov",
        "corrcoef",
    }
)
#: Modules whose every function is BLAS/LAPACK-backed.
BLAS_MODULES = ("numpy.linalg", "scipy.linalg", "scipy.sparse.linalg", "linalg")


def _dotted(node: ast.AST) -> str:
    """'np.linalg.solve' for the expression np.linalg.solve (else '')."""
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        parts.append(node.id)
        return ".".join(reversed(parts))
    return ""


class _Scanner(ast.NodeVisitor):
    def __init__(self) -> None:
        self.scope: list[str] = []
        self.found: list[tuple[str, int, str]] = []

    def _hit(self, node: ast.AST, what: str) -> None:
        self.found.append((".".join(self.scope) or "<module>", node.lineno, what))

    def _scoped(self, node: ast.FunctionDef | ast.ClassDef) -> None:
        self.scope.append(node.name)
        self.generic_visit(node)
        self.scope.pop()

    visit_FunctionDef = visit_AsyncFunctionDef = visit_ClassDef = _scoped

    def visit_BinOp(self, node: ast.BinOp) -> None:
        if isinstance(node.op, ast.MatMult):
            self._hit(node, "@")
        self.generic_visit(node)

    def visit_AugAssign(self, node: ast.AugAssign) -> None:
        if isinstance(node.op, ast.MatMult):
            self._hit(node, "@=")
        self.generic_visit(node)

    def visit_Call(self, node: ast.Call) -> None:
        f = node.func
        name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
        if name in BLAS_FUNCTIONS:
            self._hit(node, f"{_dotted(f) or name}()")
        self.generic_visit(node)

    def visit_Attribute(self, node: ast.Attribute) -> None:
        if node.attr == "linalg":
            self._hit(node, f"{_dotted(node) or 'linalg'}")
            return  # one hit per chain
        self.generic_visit(node)

    def visit_Import(self, node: ast.Import) -> None:
        for alias in node.names:
            if alias.name.endswith(BLAS_MODULES):
                self._hit(node, f"import {alias.name}")

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        mod = node.module or ""
        for alias in node.names:
            full = f"{mod}.{alias.name}"
            if (
                mod.endswith(BLAS_MODULES)
                or full.endswith(BLAS_MODULES)
                or (
                    mod.split(".")[0] in ("numpy", "scipy")
                    and alias.name in BLAS_FUNCTIONS
                )
            ):
                self._hit(node, f"from {mod} import {alias.name}")


def blas_operations(source: str) -> list[tuple[str, int, str]]:
    """(enclosing function, line, operation) of every BLAS/LAPACK dispatch in source."""
    scanner = _Scanner()
    scanner.visit(ast.parse(source))
    return scanner.found


def _package_findings() -> dict[tuple[str, str], list[str]]:
    found: dict[tuple[str, str], list[str]] = {}
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        for func, line, what in blas_operations(path.read_text()):
            found.setdefault((rel, func), []).append(f"line {line}: {what}")
    return found


def test_no_blas_outside_the_allow_list():
    found = _package_findings()
    unexpected = {k: v for k, v in found.items() if k not in ALLOWED}
    assert not unexpected, (
        "BLAS/LAPACK operations on a possible path to an output (use "
        f"shcsnake._fixed, or allow-list them with a reason): {unexpected}"
    )
    stale = sorted(set(ALLOWED) - set(found))
    assert not stale, f"allow-list entries with no BLAS operation left: {stale}"


PLANTED = [
    "y = a @ b",
    "a @= b",
    "y = np.dot(a, b)",
    "y = a.dot(b)",
    "y = numpy.matmul(a, b)",
    "y = np.vdot(a, b) + np.inner(a, b)",
    "y = np.einsum('i,i', a, b)",
    "y = np.tensordot(a, b, 1)",
    "x = np.linalg.solve(a, b)",
    "x = np.linalg.norm(a)",
    "x = scipy.linalg.cho_solve(c, b)",
    "import scipy.linalg",
    "import numpy.linalg as la",
    "from numpy.linalg import fixed_norm",
    "from scipy import linalg",
    "from numpy import dot",
    "k = np.polyfit(x, y, 1)",
    "c = np.cov(x)",
    "def f(a, b):\n    return a @ b",
]


@pytest.mark.parametrize("snippet", PLANTED)
def test_scanner_catches_planted_operations(snippet):
    assert blas_operations(snippet), f"the scanner missed: {snippet!r}"


def test_scanner_names_the_enclosing_function_and_passes_clean_code():
    source = "class C:\n    def f(self, a, b):\n        return (a * b).sum() + a @ b\n"
    assert blas_operations(source) == [("C.f", 3, "@")]
    clean = "y = np.outer(a, b) * 2 + np.sum(a * b)\nz = a.dotted + norm(a)\n"
    assert blas_operations(clean) == []


def test_numpy_twins_are_unreachable():
    """Every ``*_numpy`` function is used only by ``*_numpy`` functions (or exported).

    The allow-listed functions are such twins; with this, nothing outside the twins
    (e.g. a CLI, the simulation, the metrics) can call them, so their BLAS results
    never reach an output. ``run_numpy``, the root of the twins, is used by tests only.
    """
    assert all(func.endswith("_numpy") for _, func in ALLOWED)
    trees = {
        p.relative_to(SRC).as_posix(): ast.parse(p.read_text())
        for p in SRC.rglob("*.py")
    }
    functions = [
        n for t in trees.values() for n in ast.walk(t) if isinstance(n, ast.FunctionDef)
    ]
    twins = {f.name for f in functions if f.name.endswith("_numpy")}
    assert {func for _, func in ALLOWED} <= twins
    bad = []
    for rel, tree in sorted(trees.items()):
        for node in ast.walk(tree):
            if not isinstance(node, ast.FunctionDef) or node.name in twins:
                continue
            for sub in ast.walk(node):
                name = (
                    sub.attr
                    if isinstance(sub, ast.Attribute)
                    else getattr(sub, "id", "")
                )
                if name in twins:
                    bad.append(f"{rel}:{node.name} uses {name}")
    assert not bad, bad


# ------------------------------------------------------------ the fixed-order helpers


def _sequential(terms) -> float:
    """Σ terms in the order given, one IEEE addition at a time, starting from 0."""
    s = 0.0
    for t in terms:
        s += float(t)
    return s


@pytest.mark.parametrize("shape", [(6, 6, 6), (5, 37, 3), (1, 64, 9)])
def test_matmul_is_numpy_matmul_in_ascending_order(rng, shape):
    m, k, n = shape
    a, b = rng.normal(size=(m, k)), rng.normal(size=(k, n))
    got = _fixed.fixed_matmul(a, b)
    np.testing.assert_allclose(got, a @ b, rtol=1e-14, atol=1e-14 * k)
    want = np.array(
        [
            [_sequential(a[i, j] * b[j, c] for j in range(k)) for c in range(n)]
            for i in range(m)
        ]
    )
    assert got.tobytes() == want.tobytes()
    assert _fixed.fixed_matmul(a, b).tobytes() == got.tobytes()


def test_matmul_shapes_match_numpy(rng):
    a, b = rng.normal(size=(4, 3, 5)), rng.normal(size=(5, 2))
    v = rng.normal(size=5)
    for x, y in ((a, b), (a, v), (v, b), (v, v), (a[0], b), (v, a.transpose(0, 2, 1))):
        want = np.matmul(x, y)
        got = _fixed.fixed_matmul(x, y)
        assert np.shape(got) == np.shape(want)
        np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-14)
    with pytest.raises(ValueError, match="do not match"):
        _fixed.fixed_matmul(a, v[:4])


def test_norm_is_the_ordered_sum_of_squares(rng):
    x = rng.normal(size=(5, 4))
    got = _fixed.fixed_norm(x)
    assert math.isclose(got, float(np.linalg.norm(x)), rel_tol=1e-14)
    assert got == math.sqrt(_sequential(v * v for v in x.ravel()))
    rows = _fixed.fixed_norm(x, axis=-1)
    assert (
        rows.tobytes() == np.array([math.sqrt(_sequential(r * r)) for r in x]).tobytes()
    )
    np.testing.assert_allclose(
        _fixed.fixed_norm(x, axis=0), np.linalg.norm(x, axis=0), rtol=1e-14
    )


@pytest.mark.parametrize("n", [1, 5, 8])
def test_solve_matches_numpy_and_repeats_bit_for_bit(rng, n):
    a = rng.normal(size=(n, n)) + n * np.eye(n)
    b = rng.normal(size=(n, 3))
    x = _fixed.fixed_solve(a, b)
    np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-13, atol=1e-14)
    np.testing.assert_allclose(_fixed.fixed_matmul(a, x), b, atol=1e-13)
    assert _fixed.fixed_solve(a, b).tobytes() == x.tobytes()
    assert _fixed.fixed_solve(a, b[:, 0]).tobytes() == x[:, 0].copy().tobytes()


def test_solve_pivots_and_rejects_singular():
    # a zero leading entry needs a row exchange
    x = _fixed.fixed_solve([[0.0, 1.0], [2.0, 0.0]], [3.0, 4.0])
    assert x.tolist() == [2.0, 3.0]
    with pytest.raises(ValueError, match="singular"):
        _fixed.fixed_solve([[1.0, 2.0], [2.0, 4.0]], [1.0, 1.0])


def test_sum_is_the_ordered_sum(rng, cfg):
    x = rng.normal(size=(5, 4))
    assert _fixed.fixed_sum(x) == _sequential(x.ravel())
    assert math.isclose(_fixed.fixed_sum(x), float(x.sum()), rel_tol=1e-14)
    assert _fixed.fixed_sum([]) == 0.0
    # the robot's sums (m_t of KL, the total mass, the length): for the paper's six
    # links the same floats as NumPy's sum, which they replaced
    from shcsnake.robot import Robot

    r = Robot.from_config(cfg)
    assert r.total_mass == float(r.mass.sum()) == 3.44
    assert r.length == float(2.0 * r.half_length.sum())
    assert _fixed.fixed_sum(r.mass).hex() == float(np.sum(r.mass)).hex()


def test_line_slope_is_polyfit(rng):
    x, y = np.arange(1.0, 6.0), rng.normal(size=5)
    assert math.isclose(_fixed.line_slope(x, y), np.polyfit(x, y, 1)[0], rel_tol=1e-13)
    assert _fixed.line_slope(x, 3.0 * x - 1.0) == 3.0
    assert math.isnan(_fixed.line_slope([1.0, 1.0], [0.0, 2.0]))


def test_kl_matrix_is_the_spec_formula(cfg):
    """KL (robot.kl_matrix, now in fixed order) is SPEC §2's formula to ~1e-16."""
    from shcsnake.robot import Robot, difference_matrix

    r = Robot.from_config(cfg)
    n, m = r.n, r.mass
    d = difference_matrix(n)
    want = (
        (np.eye(n) - np.outer(np.ones(n), m) / m.sum())
        @ d.T
        @ np.linalg.solve(d @ d.T, np.abs(d))
        @ np.diag(r.half_length)
    )
    np.testing.assert_allclose(r.kl, want, rtol=0, atol=1e-15)


# ------------------------------------------- CPU-dispatched transcendental ufuncs

#: float64 ufuncs NumPy dispatches but whose every loop is exact (correctly rounded
#: IEEE 754 arithmetic, comparisons, rounding, min/max): the SIMD width cannot change
#: their results, so they are not banned.
EXACT_UFUNCS = frozenset(
    {
        "absolute", "add", "subtract", "multiply", "divide", "negative", "positive",
        "sqrt", "square", "reciprocal", "maximum", "minimum", "fmax", "fmin",
        "floor", "ceil", "rint", "trunc", "frexp", "ldexp", "argmax", "argmin",
        "equal", "not_equal", "less", "less_equal", "greater", "greater_equal",
        "isnan", "isinf", "isfinite", "signbit", "copysign", "nextafter", "spacing",
        "logical_and", "logical_or", "logical_xor", "logical_not", "sign",
        "conjugate", "fmod", "remainder", "divmod", "floor_divide", "modf",
    }
)  # fmt: skip

#: NumPy functions that call a dispatched ufunc on float64 data (not ufuncs themselves).
DERIVED = {
    "angle": "arctan2",
    "hanning": "cos",
    "hamming": "cos",
    "blackman": "cos",
    "kaiser": "i0 (exp)",
    "sinc": "sin",
    "i0": "exp",
    "logspace": "power",
    "geomspace": "log, exp",
    "float_power": "power",
    "logaddexp": "exp, log1p",
    "logaddexp2": "exp2, log1p",
    "tan": "tan",
    "deg2rad": None,  # a multiplication: exact
}


def dispatched_float64_ufuncs() -> set[str]:
    """NumPy's float64 ufuncs with a CPU-dispatched loop that is not exact, read from
    the pinned NumPy's own table of its dispatch targets."""
    from numpy._core import _multiarray_umath as m

    out = set()
    for name, sigs in m.__cpu_targets_info__.items():
        for sig in ("dd", "ddd"):
            targets = sigs.get(sig, {}).get("available", "baseline")
            if targets.split() != [t for t in targets.split() if "baseline" in t]:
                out.add(name)
    return out - EXACT_UFUNCS


#: The banned names: every dispatched float64 ufunc of the pinned NumPy, the functions
#: built on one, and the aliases NumPy exports for them.
BANNED_UFUNCS = frozenset(
    dispatched_float64_ufuncs()
    | {k for k, v in DERIVED.items() if v}
    | {"power", "exp", "log", "arctan2", "asin", "acos", "atan", "atan2", "pow"}
)

_COMPILED = ("kernel", "njit", "jit", "overload", "vectorize", "_ufunc", "_ufunc2")

#: (file, function) -> why a banned operation there cannot reach an output.
ALLOWED_UFUNC: dict[tuple[str, str], str] = {
    ("stats/bca.py", "_acceleration"): "a Python float ** 1.5: libm's pow, not NumPy's",
    ("figures/fig10.py", "gaussian_kde"): "a Python int ** -0.2: libm's pow",
}


def _decorator_name(node: ast.expr) -> str:
    node = node.func if isinstance(node, ast.Call) else node
    return node.attr if isinstance(node, ast.Attribute) else getattr(node, "id", "")


class _UfuncScanner(_Scanner):
    """Calls of a banned NumPy function (``np.f``, ``numpy.f``, ``from numpy import
    f``) and every ``**`` whose exponent is not the literal 2 (NumPy's exact
    ``square``) or whose operands are not both literals, outside compiled functions."""

    def __init__(self) -> None:
        super().__init__()
        self.numpy_names: set[str] = set()

    def _scoped(self, node):
        if any(
            _decorator_name(d) in _COMPILED for d in getattr(node, "decorator_list", [])
        ):
            return  # compiled by numba: its math is libm's (scalar), never NumPy's loops
        super()._scoped(node)

    visit_FunctionDef = visit_AsyncFunctionDef = visit_ClassDef = _scoped

    def visit_BinOp(self, node: ast.BinOp) -> None:
        if isinstance(node.op, ast.Pow):
            literal2 = isinstance(node.right, ast.Constant) and node.right.value == 2
            constants = isinstance(node.left, ast.Constant) and isinstance(
                node.right, ast.Constant
            )
            if not (literal2 or constants):
                self._hit(node, "**")
        self.generic_visit(node)

    def visit_AugAssign(self, node: ast.AugAssign) -> None:
        if isinstance(node.op, ast.Pow):
            self._hit(node, "**=")
        self.generic_visit(node)

    def visit_Call(self, node: ast.Call) -> None:
        dotted = _dotted(node.func)
        parts = dotted.split(".")
        if (
            len(parts) >= 2
            and parts[0] in ("np", "numpy")
            and parts[-1] in BANNED_UFUNCS
            or dotted in self.numpy_names
        ):
            self._hit(node, f"{dotted}()")
        if (
            dotted == "pow"
            or parts[-1] in ("reduce", "accumulate")
            and any(p in BANNED_UFUNCS for p in parts[:-1])
        ):
            self._hit(node, f"{dotted}()")
        self.generic_visit(node)

    def visit_Attribute(self, node: ast.Attribute) -> None:
        self.generic_visit(node)

    def visit_Import(self, node: ast.Import) -> None:
        pass

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        if (node.module or "").split(".")[0] == "numpy":
            for alias in node.names:
                if alias.name in BANNED_UFUNCS:
                    self.numpy_names.add(alias.asname or alias.name)
                    self._hit(node, f"from {node.module} import {alias.name}")


def dispatched_operations(source: str) -> list[tuple[str, int, str]]:
    """(enclosing function, line, operation) of every banned ufunc call or ``**``."""
    scanner = _UfuncScanner()
    scanner.visit(ast.parse(source))
    return scanner.found


def _package_ufunc_findings() -> dict[tuple[str, str], list[str]]:
    found: dict[tuple[str, str], list[str]] = {}
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        for func, line, what in dispatched_operations(path.read_text()):
            if func.split(".")[-1].endswith("_numpy"):
                continue  # a twin: unreachable from outputs (test_numpy_twins_...)
            found.setdefault((rel, func), []).append(f"line {line}: {what}")
    return found


def test_the_banned_list_is_numpys_dispatch_table():
    """Every non-exact float64 loop NumPy dispatches on the CPU is banned, and the list
    holds the functions the issue measured moving on AVX-512 (a NumPy upgrade that
    dispatches more functions extends the list by itself)."""
    derived = dispatched_float64_ufuncs()
    assert derived <= BANNED_UFUNCS
    assert {"exp", "log", "log1p", "expm1", "power", "arctan2", "arctan"} <= derived
    assert {"sin", "cos", "tanh", "tan", "log10", "cbrt"} <= derived


def test_no_dispatched_ufunc_outside_the_allow_list():
    found = _package_ufunc_findings()
    unexpected = {k: v for k, v in found.items() if k not in ALLOWED_UFUNC}
    assert not unexpected, (
        "CPU-dispatched NumPy ufuncs (or **) on a possible path to an output (use "
        f"shcsnake._libm, or allow-list them with a reason): {unexpected}"
    )
    stale = sorted(set(ALLOWED_UFUNC) - set(found))
    assert not stale, f"allow-list entries with nothing left to allow: {stale}"


PLANTED_UFUNC = [
    "y = np.exp(x)",
    "y = numpy.log(x)",
    "y = np.log1p(-p)",
    "y = np.expm1(x)",
    "y = np.power(x, 1.5)",
    "y = x ** 3",
    "y = x ** 0.5",
    "x **= 1.5",
    "y = pow(x, 3)",
    "y = np.arctan2(a, b)",
    "y = np.angle(z)",
    "y = np.hanning(64)",
    "y = np.tanh(x)",
    "y = np.sin(x) + np.cos(x)",
    "from numpy import exp\ny = exp(x)",
    "y = np.add.reduce(x) + np.exp.reduce(x)",
    "def f(x):\n    return np.log10(x)",
    "@numba.njit\ndef g(x):\n    return 1.0\ndef f(x):\n    return np.exp(x)",
]


@pytest.mark.parametrize("snippet", PLANTED_UFUNC)
def test_ufunc_scanner_catches_planted_operations(snippet):
    assert dispatched_operations(snippet), f"the scanner missed: {snippet!r}"


def test_ufunc_scanner_passes_compiled_kernels_and_exact_operations():
    clean = (
        "@kernel\ndef k(x):\n    return np.exp(x) + math.atan2(x, 1.0) + x ** 3\n"
        "@numba.njit(cache=True)\ndef j(x):\n    return np.tanh(x)\n"
        "y = np.sqrt(x) + x ** 2 + np.maximum(a, b) + 2 ** 63\n"
        "z = _libm.exp(x) + math.exp(1.0)\n"
    )
    assert dispatched_operations(clean) == []


def test_numba_has_no_vector_math_library():
    """Without SVML numba calls libm once per element: _libm's loops are libm's."""
    import numba

    assert not numba.config.USING_SVML


def _libm_cases() -> dict[str, tuple]:
    rng = np.random.default_rng(19)
    x = np.concatenate([rng.uniform(-20, 20, 4000), [0.0, -0.0, 1.0, -1.0, 1e-300]])
    pos = np.concatenate([rng.uniform(0, 50, 4000), rng.uniform(0, 1e-6, 100), [1.0]])
    y = rng.uniform(-3, 3, x.size)
    return {
        "exp": (math.exp, (x,)),
        "expm1": (math.expm1, (x,)),
        "log": (math.log, (pos + 1e-12,)),
        "log10": (math.log10, (pos + 1e-12,)),
        "log1p": (math.log1p, (pos,)),
        "arctan": (math.atan, (x,)),
        "sin": (math.sin, (x,)),
        "cos": (math.cos, (x,)),
        "arctan2": (math.atan2, (y, x)),
        "power": (math.pow, (pos[: x.size], y)),
    }


@pytest.mark.parametrize("name", sorted(_libm_cases()))
def test_libm_ufuncs_are_the_c_librarys_functions(name):
    """Each fixed ufunc is Python's math function (the C library's) element by element."""
    from shcsnake import _libm

    fn, args = _libm_cases()[name]
    got = getattr(_libm, name)(*args)
    want = np.array([fn(*v) for v in zip(*[a.tolist() for a in args], strict=True)])
    assert got.dtype == np.float64 and got.tobytes() == want.tobytes()


def test_libm_ufuncs_follow_numpys_special_values():
    from shcsnake import _libm

    with np.errstate(all="ignore"):
        for name, x in (
            ("log", [0.0, -1.0, np.inf, np.nan]),
            ("log10", [0.0, -1.0, np.inf]),
            ("log1p", [-1.0, -2.0, np.inf]),
            ("exp", [1000.0, -1000.0, np.nan, -np.inf]),
        ):
            got, want = (
                getattr(_libm, name)(np.array(x)),
                getattr(np, name)(np.array(x)),
            )
            np.testing.assert_array_equal(got, want)
    assert _libm.angle(np.array([1j, -1.0])).tolist() == [math.pi / 2, math.pi]
    assert _libm.hanning(7).tobytes() == np.hanning(7).tobytes() or np.allclose(
        _libm.hanning(7), np.hanning(7), rtol=0, atol=1e-16
    )


_BASELINE_PROBE = """
import sys, numpy as np
from shcsnake import _libm
rng = np.random.default_rng(5)
x = rng.uniform(-10, 10, 20000); p = np.abs(x) + 1e-3; y = rng.uniform(-2, 2, x.size)
cases = [("exp", (x,)), ("expm1", (x,)), ("log", (p,)), ("log1p", (p,)), ("log10", (p,)),
         ("arctan", (x,)), ("arctan2", (y, x)), ("power", (p, y)), ("sin", (x,)), ("cos", (x,))]
bad = [n for n, a in cases if getattr(np, n)(*a).tobytes() != getattr(_libm, n)(*a).tobytes()]
bad += ["angle"] * (np.angle(x + 1j * y).tobytes() != _libm.angle(x + 1j * y).tobytes())
bad += ["hanning"] * (np.hanning(999).tobytes() != _libm.hanning(999).tobytes())
print(" ".join(bad))
"""


def test_libm_ufuncs_are_numpys_baseline_loops(at_numpy_baseline):
    """With every dispatched CPU feature off, NumPy's own loops give _libm's bytes: the
    fixed values are the ones a host without SIMD dispatch (the references) computes."""
    assert at_numpy_baseline(_BASELINE_PROBE).split() == []


def test_pinned_values_an_avx512_host_moved():
    """Issue 28: on an AVX-512 host a Šidák-adjusted p of the quick reference became
    0.6814763844070536 and the full run's learned-gait phase prediction
    2.214034866140757. Pinned at the baseline bytes (any host must give these)."""
    from shcsnake.stats import sidak_adjust

    # reports/reference/stats/v_avg/dunn.csv: serpenoid_T vs shc_learned_T, 10 pairs
    assert (
        float(sidak_adjust(np.full(10, 0.10810410784381894))[0]) == 0.6814763844070537
    )


def test_pinned_learned_gait_phase_prediction():
    """Issue 28: an AVX-512 host gave the full run's ow.phase_pred.shc_learned as
    2.214034866140757 (np.angle of the joint spectra); the baseline bytes are
    2.2140348661407643. The learned λ of that full run (tests/data, from
    reports/full's run at 6fc365f) swim 60 s in open water as the pipeline's job does;
    the claim's value from the run and the weights is pinned."""
    from shcsnake.config import load_config
    from shcsnake.control.shc import weight_matrix
    from shcsnake.control.weight_phases import weight_phase_offsets_deg
    from shcsnake.experiments import run_experiment
    from shcsnake.metrics import wrap_deg
    from shcsnake.weights import read_weights

    cfg = load_config()
    lam = read_weights(Path(__file__).parent / "data" / "full_learned_weights.json")
    rows, _ = run_experiment(
        cfg, "open_water", "shc_learned", weights=lam, progress=False
    )
    jo = rows[[f"phase_{i}" for i in range(1, 5)]].to_numpy(float)[0]
    wo = weight_phase_offsets_deg(weight_matrix(lam))
    assert float(np.mean(np.abs(wrap_deg(jo - wo)))) == 2.2140348661407643
