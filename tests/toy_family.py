"""A toy controller family for the registration test: a standing wave.

Every joint follows φ*_i = A sin(ω t) (no phase offset between joints), and the
amplitude doubles while touching a wall. One module and one call to
``shcsnake.control.register("toy", toy_family)`` are all a family needs.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numba
import numpy as np

from shcsnake._jit import kernel


class Params(NamedTuple):
    amplitude: float  # rad
    omega: float  # rad/s


class State(NamedTuple):
    gain: np.ndarray  # (1,) 1, or 2 while touching


def pack(cfg: dict[str, Any], spec: dict[str, Any], **_: Any) -> Params:
    return Params(float(spec["amplitude"]), float(spec["omega"]))


@numba.njit(cache=True)
def init_state(p, n_joints):
    return State(np.ones(1))


@kernel
def reference(p, s, steer, err, t, ref, ref_d):
    a = p.amplitude * s.gain[0]
    for i in range(ref.size):
        ref[i] = a * np.sin(p.omega * t)
        ref_d[i] = a * p.omega * np.cos(p.omega * t)


@kernel
def advance(p, s, sensors, dt, ref, ref_d, rng):
    s.gain[0] = 1.0 + sensors.z_t[0]


@kernel
def observe(p, s, x_out, f_out):
    x_out[:] = 0.0
    f_out[:] = s.gain[0]


def reference_numpy(p, s, steer, err, t, ref, ref_d):
    a = p.amplitude * s.gain[0]
    ref[:] = a * np.sin(p.omega * t)
    ref_d[:] = a * p.omega * np.cos(p.omega * t)


def advance_numpy(p, s, sensors, dt, ref, ref_d, rng):
    s.gain[:] = 1.0 + sensors.z_t[0]
