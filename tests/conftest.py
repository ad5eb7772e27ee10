from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from shcsnake.config import load_config

# Plugin modules register what they define when imported; --doctest-modules would
# import them while collecting and leave a test-only experiment registered for every
# test of the worker. The tests that use them import them (and clean up) themselves.
collect_ignore = ["one_wall_environment.py", "plugins"]


@pytest.fixture(scope="session")
def cfg():
    """The paper configuration (validated); tests must copy before mutating."""
    return load_config()


@pytest.fixture
def rng():
    return np.random.default_rng(20250101)


def make_body(
    kl, mass, mu_n, j_total, *, half_length=None, coefficients=None, e1=0.09,
    kirchhoff=False,
):  # fmt: skip
    """A :class:`shcsnake.dynamics.Body` from chosen arrays (tests of the dynamics)."""
    from shcsnake.dynamics import Body

    n = len(mass)
    z = np.zeros(n)
    c = coefficients
    return Body(
        half_length=np.asarray(half_length if half_length is not None else z, float),
        mass=np.asarray(mass, float),
        j_total=np.asarray(j_total, float),
        c_t=z if c is None else c.c_t,
        c_n=z if c is None else c.c_n,
        mu_n=np.asarray(mu_n, float),
        lambda2=z if c is None else c.lambda2,
        lambda3=z if c is None else c.lambda3,
        kl=np.ascontiguousarray(kl, float),
        v=np.ascontiguousarray(np.asarray(kl).T @ np.diag(mass) @ np.asarray(kl)),
        half_width=float(e1),
        total_mass=float(np.sum(mass)),
        links=tuple(range(n)),
        kirchhoff_links=tuple(range(n)) if kirchhoff else (),
    )


def numpy_host_features() -> str:
    """The CPU features NumPy dispatches on beyond its baseline that this host has."""
    from numpy._core import _multiarray_umath as m

    return " ".join(f for f in m.__cpu_dispatch__ if m.__cpu_features__.get(f))


def _run_at_numpy_baseline(code: str) -> str:
    """stdout of ``python -c code`` with every dispatched CPU feature of NumPy off
    (``NPY_DISABLE_CPU_FEATURES``): what a host without SIMD dispatch computes."""
    # a parent already run with dispatch off (NPY_DISABLE_CPU_FEATURES set) reports
    # those features as absent: keep its list, or the child would turn them back on
    off = os.environ.get("NPY_DISABLE_CPU_FEATURES", "").split()
    off += [f for f in numpy_host_features().split() if f not in off]
    env = {**os.environ, "NPY_DISABLE_CPU_FEATURES": " ".join(off)}
    done = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


@pytest.fixture(scope="session")
def at_numpy_baseline():
    """Run Python code as a host without NumPy's SIMD dispatch would; returns stdout."""
    return _run_at_numpy_baseline


#: The only skips a CI run (CI=true) accepts: reason text -> why a CI host may
#: legitimately lack what the test needs. Any other skip fails the run there
#: (issue 28 §3: a skipped test must not count as a pass).
ALLOWED_CI_SKIPS = {
    "chattr +i not permitted": "a filesystem that refuses the immutable flag (e.g. "
    "overlayfs or tmpfs) cannot make the read-only directory the test needs",
}


def pytest_sessionfinish(session, exitstatus):
    if os.environ.get("CI") != "true" or hasattr(session.config, "workerinput"):
        return
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    skipped = reporter.stats.get("skipped", []) if reporter else []
    bad = [
        r
        for r in skipped
        if not any(reason in str(r.longrepr) for reason in ALLOWED_CI_SKIPS)
    ]
    if bad:
        lines = [
            f"  {r.nodeid}: {r.longrepr[-1] if isinstance(r.longrepr, tuple) else r.longrepr}"
            for r in bad
        ]
        reporter.write_line(
            f"CI=true: {len(bad)} test(s) skipped outside ALLOWED_CI_SKIPS "
            "(tests/conftest.py):\n" + "\n".join(lines),
            red=True,
        )
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
