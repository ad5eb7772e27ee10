from __future__ import annotations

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
