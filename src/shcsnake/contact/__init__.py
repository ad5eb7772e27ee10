"""Wall contact: penalty normal force and friction with stiction (§2.3.2, Eq. (23)).

One module per concept:

* :mod:`~shcsnake.contact.records`: :class:`ContactParams` from ``config["contact"]``
  (:func:`pack`) and the front end's :class:`ContactForces`;
* :mod:`~shcsnake.contact.law`: the point law, each outline point's normal force
  F_N and Eq. (23) friction (with the stiction ramp's slope), and its split for the
  energy accounts;
* :mod:`~shcsnake.contact.outline`: a link's outline points (spacing, force factor)
  and the sum of the point law over them, shared by both wall kinds;
* :mod:`~shcsnake.contact.monotone`: x-monotone walls (:class:`shcsnake.channels.
  Walls`), :func:`monotone_wall_forces` and its allocating front end
  :func:`link_contact_forces`;
* :mod:`~shcsnake.contact.polyline`: polyline walls (:class:`PolyWalls`, a grid over
  their segments), :func:`polyline_wall_forces`;
* :mod:`~shcsnake.contact.stiction`: the ``implicit`` step's damping of the ramp
  (``contact.stiction``): :func:`add_ramp_damping`, :func:`add_stiction_damping`;
* :mod:`~shcsnake.contact.sensors`: what the controller senses (:class:`Sensors`,
  :func:`sense`, :func:`feel`);
* :mod:`~shcsnake.contact.dispatch`: :func:`wall_forces`, compile-time dispatch on
  the walls' record type (:func:`register_walls`).

Every kernel is ``numba.njit(cache=True)``, without numba's runtime where it runs per
step (:data:`shcsnake._jit.kernel`), and allocates nothing. Each has a plain-NumPy
twin (``*_numpy``), the test reference.

Notes
-----
Benchmarks (``benchmarks/bench_contact.py``, one core, numba 0.68, called from jitted
code). A 6-link robot pressed flat 0.5 mm into the wall of a 0.25 m straight channel
(118 contact points) takes ≈ 2.0 µs per call. Resting on a wall of seeded uneven
channel 0 (12–15 points) it takes ≈ 1.1–1.2 µs, and free in a 0.7 m channel ≈ 0.1 µs.
A call from Python adds ≈ 1 µs of dispatch. The NumPy reference takes ≈ 1 ms.
"""

from __future__ import annotations

from shcsnake.contact.dispatch import register_walls, wall_forces, wall_forces_numpy
from shcsnake.contact.law import (
    N_PARTS,
    NO_PARTS,
    add_point_energy,
    friction_eq23,
    friction_eq23_numpy,
    friction_slope_eq23,
    friction_slope_eq23_numpy,
    point_energy_numpy,
    store_point_energy,
)
from shcsnake.contact.monotone import (
    link_contact_forces,
    monotone_wall_forces,
    monotone_wall_forces_numpy,
)
from shcsnake.contact.outline import clear_outputs, link_outline
from shcsnake.contact.polyline import (
    PolyWalls,
    polyline_wall_forces,
    polyline_wall_forces_numpy,
)
from shcsnake.contact.records import ContactForces, ContactParams, pack
from shcsnake.contact.sensors import (
    Sensors,
    feel,
    init_sensors,
    init_sensors_numpy,
    sense,
    sense_numpy,
)
from shcsnake.contact.stiction import (
    STICTION_MODES,
    add_ramp_damping,
    add_stiction_damping,
    stiction_damping_numpy,
    stiction_mode,
)

__all__ = [
    "ContactForces",
    "ContactParams",
    "NO_PARTS",
    "N_PARTS",
    "PolyWalls",
    "STICTION_MODES",
    "Sensors",
    "add_point_energy",
    "add_ramp_damping",
    "add_stiction_damping",
    "clear_outputs",
    "feel",
    "friction_eq23",
    "friction_eq23_numpy",
    "friction_slope_eq23",
    "friction_slope_eq23_numpy",
    "init_sensors",
    "init_sensors_numpy",
    "link_contact_forces",
    "link_outline",
    "monotone_wall_forces",
    "monotone_wall_forces_numpy",
    "pack",
    "point_energy_numpy",
    "polyline_wall_forces",
    "polyline_wall_forces_numpy",
    "register_walls",
    "sense",
    "sense_numpy",
    "stiction_damping_numpy",
    "stiction_mode",
    "store_point_energy",
    "wall_forces",
    "wall_forces_numpy",
]
