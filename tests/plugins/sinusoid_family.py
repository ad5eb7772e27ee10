"""A test-only controller family, loaded as a plugin (the config's ``plugins`` key).

Every joint follows a travelling sine wave φ*_i = α_h sin(ω_h t + δ_h i) with the
serpenoid's α_h, ω_h, δ_h (config section ``serpenoid``), no steering and no tactile
adaptation. One module, whose last line is the one registration a family needs.
"""

from __future__ import annotations

import sys
from typing import Any, NamedTuple

import numba
import numpy as np

from shcsnake import control
from shcsnake._jit import kernel

#: Its parameters, and the heading control of the open-water runs, are the serpenoid's.
SECTION = "serpenoid"


class Params(NamedTuple):
    alpha: float  # rad
    omega: float  # rad/s
    delta: float  # rad


class State(NamedTuple):
    phase: np.ndarray  # (1,) ω_h t, advanced by the time loop


def pack(cfg: dict[str, Any], spec: dict[str, Any], **_: Any) -> Params:
    s = cfg[SECTION]
    return Params(float(s["alpha_h"]), float(s["omega_h"]), float(s["delta_h"]))


@numba.njit(cache=True)
def init_state(p, n_joints):
    return State(np.zeros(1))


@kernel
def reference(p, s, steer, err, t, ref, ref_d):
    for i in range(ref.size):
        ref[i] = p.alpha * np.sin(s.phase[0] + p.delta * i)
        ref_d[i] = p.alpha * p.omega * np.cos(s.phase[0] + p.delta * i)


@kernel
def advance(p, s, z_t, dt, ref, ref_d, rng):
    s.phase[0] += p.omega * dt


@kernel
def observe(p, s, x_out, f_out):
    x_out[:] = 0.0
    f_out[:] = 0.0


def reference_numpy(p, s, steer, err, t, ref, ref_d):
    arg = s.phase[0] + p.delta * np.arange(ref.size)
    ref[:] = p.alpha * np.sin(arg)
    ref_d[:] = p.alpha * p.omega * np.cos(arg)


def advance_numpy(p, s, z_t, dt, ref, ref_d, rng):
    s.phase[:] = s.phase + p.omega * dt


control.register("sinusoid", sys.modules[__name__])
