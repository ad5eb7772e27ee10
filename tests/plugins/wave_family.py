"""A test-only controller family, ``wave`` (docs/interfaces.md, "Add a family").

Every joint follows a travelling wave φ*_i = s A sin(ω t + δ i): A, ω and δ are the
family's own config section ``wave`` (``amplitude`` rad, ``omega`` rad/s, ``delta``
rad), the scale s is its controllers' own key ``scale``. No steering section (its runs
have steering off), no tactile adaptation. This module and a ``wave`` section are all
it needs: the family declares the section's schema (``SCHEMA``) and its controllers'
key (``CONTROLLER_SCHEMA``), merged into the validated schema when the module is
loaded, and registers itself in its last line::

    plugins: [wave_family]
    wave: {amplitude: 0.5, omega: 1.75, delta: 0.7}
    controllers:
      wave: {id: 100, family: wave, tactile: false, scale: 1.0, label: Wave}
"""

from __future__ import annotations

import math
import sys
from typing import Any, NamedTuple

import numba
import numpy as np

from shcsnake import control
from shcsnake._jit import kernel

#: Its config section: the wave's shape.
SCHEMA = {
    "type": "object",
    "description": "The wave family's travelling wave (tests/plugins/wave_family.py)",
    "additionalProperties": False,
    "properties": {
        "amplitude": {"type": "number", "minimum": 0, "maximum": 1.5},
        "omega": {"type": "number", "exclusiveMinimum": 0, "maximum": 20},
        "delta": {"type": "number", "minimum": -3.2, "maximum": 3.2},
    },
    "required": ["amplitude", "omega", "delta"],
}
#: The key its controllers' entries add.
CONTROLLER_SCHEMA = {
    "scale": {
        "type": "number",
        "minimum": 0,
        "maximum": 2,
        "description": "The wave family's amplitude scale",
    },  # fmt: skip
}


class Params(NamedTuple):
    amplitude: float  # rad, s A
    omega: float  # rad/s
    delta: float  # rad


class State(NamedTuple):
    phase: np.ndarray  # (1,) ω t, advanced by the time loop


def pack(cfg: dict[str, Any], spec: dict[str, Any], **_: Any) -> Params:
    w = cfg["wave"]
    scale = float(spec.get("scale", 1.0))
    return Params(scale * float(w["amplitude"]), float(w["omega"]), float(w["delta"]))


@numba.njit(cache=True)
def init_state(p, n_joints):
    return State(np.zeros(1))


@kernel
def reference(p, s, steer, err, t, ref, ref_d):
    for i in range(ref.size):
        ref[i] = p.amplitude * math.sin(s.phase[0] + p.delta * i)
        ref_d[i] = p.amplitude * p.omega * math.cos(s.phase[0] + p.delta * i)


@kernel
def advance(p, s, sensors, dt, ref, ref_d, rng):
    s.phase[0] += p.omega * dt


@kernel
def observe(p, s, x_out, f_out):
    x_out[:] = 0.0
    f_out[:] = 0.0


def reference_numpy(p, s, steer, err, t, ref, ref_d):
    for i in range(ref.size):
        ref[i] = p.amplitude * math.sin(s.phase[0] + p.delta * i)
        ref_d[i] = p.amplitude * p.omega * math.cos(s.phase[0] + p.delta * i)


def advance_numpy(p, s, sensors, dt, ref, ref_d, rng):
    s.phase[0] += p.omega * dt


control.register("wave", sys.modules[__name__])
