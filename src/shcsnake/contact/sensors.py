"""What a controller senses of the walls: one :class:`Sensors` record per run.

:func:`feel` marks, after each sub-step's contact, the links with points in contact;
:func:`sense` writes the step's record after the step (z_T, and per link whether it
touched and the contact force on it), and the family's ``advance`` reads it on the
next step (:mod:`shcsnake.control`). z_T = 1 when any link touched a wall.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np
from numpy.typing import NDArray

from shcsnake._jit import kernel

__all__ = [
    "Sensors",
    "feel",
    "init_sensors",
    "init_sensors_numpy",
    "sense",
    "sense_numpy",
]


class Sensors(NamedTuple):
    """What the controller senses of the walls, from the last finished step.

    Every field is a float64 array, written in place by :func:`sense`
    (:func:`init_sensors` makes a blank record: nothing touched).
    """

    z_t: NDArray[np.float64]  # (1,) z_T: 1 if any link touched a wall, else 0
    touch: NDArray[np.float64]  # (n,) 1 if link i touched a wall, else 0
    fx: NDArray[np.float64]  # (n,) contact force on link i, last sub-step (N)
    fy: NDArray[np.float64]


@numba.njit(cache=True)
def init_sensors(n):
    """A blank :class:`Sensors` record for ``n`` links (nothing touched yet)."""
    return Sensors(np.zeros(1), np.zeros(n), np.zeros(n), np.zeros(n))


@kernel
def feel(counts, touch):
    """Mark the links with points in contact (``counts``, one sub-step) in ``touch``."""
    for i in range(counts.size):
        if counts[i] > 0.0:
            touch[i] = 1.0


@kernel
def sense(sensors, touch, fx, fy):
    """Write the step's :class:`Sensors` (z_T, per-link touch and contact force from
    ``touch``, ``fx``, ``fy``) and clear ``touch`` for the next step."""
    z_t = 0.0
    for i in range(touch.size):
        sensors.touch[i] = touch[i]
        sensors.fx[i] = fx[i]
        sensors.fy[i] = fy[i]
        if touch[i] > 0.0:
            z_t = 1.0
        touch[i] = 0.0
    sensors.z_t[0] = z_t


def init_sensors_numpy(n: int) -> Sensors:
    """Reference of :func:`init_sensors`."""
    return Sensors(np.zeros(1), np.zeros(n), np.zeros(n), np.zeros(n))


def sense_numpy(sensors: Sensors, touch, fx, fy) -> None:
    """Reference of :func:`sense` (``touch``: 1 for the links that touched)."""
    sensors.touch[:] = touch
    sensors.fx[:] = fx
    sensors.fy[:] = fy
    sensors.z_t[0] = 1.0 if np.any(touch > 0) else 0.0
