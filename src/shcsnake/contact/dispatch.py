"""Dispatch on the walls' kind: one entry point for every wall record, at compile time.

:func:`wall_forces` takes any registered walls record and calls its kind's kernel; in
compiled code the choice is made from the record's type when the caller is compiled
(a numba overload), so each loop carries only its own walls' kernel. The x-monotone
:class:`shcsnake.channels.Walls` go to
:func:`shcsnake.contact.monotone.monotone_wall_forces`; other kinds register
themselves (:func:`register_walls`; :mod:`shcsnake.contact.polyline` registers its
:class:`~shcsnake.contact.polyline.PolyWalls`).
"""

from __future__ import annotations

from typing import Any

from numba import types
from numba.extending import overload

from shcsnake.contact.monotone import monotone_wall_forces, monotone_wall_forces_numpy

__all__ = ["register_walls", "wall_forces", "wall_forces_numpy"]

#: Contact kernels (and their NumPy twins) of wall kinds other than the x-monotone
#: :class:`shcsnake.channels.Walls`, by record type (:func:`register_walls`).
_WALL_KINDS: dict[type, Any] = {}


def register_walls(walls_type: type, kernel_fn: Any, twin: Any) -> None:
    """Make ``kernel_fn(xc, yc, theta, vxc, vyc, thetad, half_length, half_width,
    walls, params, fx, fy, tau, counts, damp=None, load=None)`` the contact kernel of
    walls of ``walls_type`` (a NamedTuple; ``twin`` its NumPy reference, same
    arguments): :func:`wall_forces` dispatches on the type at compile time."""
    _WALL_KINDS[walls_type] = (kernel_fn, twin)


def wall_forces(xc, yc, theta, vxc, vyc, thetad, half_length, half_width, walls,
                params, fx, fy, tau, counts, damp=None, load=None):  # fmt: skip
    """Contact forces on every link from walls of any registered kind (the overload
    below dispatches on the walls' type in compiled code; the x-monotone
    :class:`shcsnake.channels.Walls` go to :func:`monotone_wall_forces`). ``damp``:
    the ``implicit`` stiction step's matrices, ``load``: the energy accounts' split
    of the load (:func:`monotone_wall_forces`); a registered kind's kernel takes them
    as its last arguments."""
    kind = _WALL_KINDS.get(type(walls))
    if kind is not None:
        return kind[0](xc, yc, theta, vxc, vyc, thetad, half_length, half_width,
                       walls, params, fx, fy, tau, counts, damp, load)  # fmt: skip
    return monotone_wall_forces(xc, yc, theta, vxc, vyc, thetad, half_length,
                                half_width, walls.x, walls.y_lower, walls.y_upper,
                                params, fx, fy, tau, counts, damp, load)  # fmt: skip


def wall_forces_numpy(xc, yc, theta, vxc, vyc, thetad, half_length, half_width,
                      walls, params, fx=None, fy=None, tau=None, counts=None,
                      damp=None, load=None):  # fmt: skip
    """NumPy twin of :func:`wall_forces`: the reference of the walls' kind."""
    kind = _WALL_KINDS.get(type(walls))
    if kind is not None:
        return kind[1](xc, yc, theta, vxc, vyc, thetad, half_length, half_width,
                       walls, params, fx, fy, tau, counts, damp, load)  # fmt: skip
    return monotone_wall_forces_numpy(xc, yc, theta, vxc, vyc, thetad, half_length,
                                      half_width, walls.x, walls.y_lower,
                                      walls.y_upper, params, fx, fy, tau, counts,
                                      damp, load)  # fmt: skip


@overload(wall_forces, jit_options={"cache": True, "_nrt": False})
def _wall_forces(xc, yc, theta, vxc, vyc, thetad, half_length, half_width, walls,
                 params, fx, fy, tau, counts, damp=None, load=None):  # fmt: skip
    kind = None
    if isinstance(walls, types.BaseNamedTuple):
        kind = _WALL_KINDS.get(walls.instance_class)
    if kind is not None:
        fn = kind[0]
        return lambda xc, yc, theta, vxc, vyc, thetad, half_length, half_width, \
            walls, params, fx, fy, tau, counts, damp=None, load=None: fn(
                xc, yc, theta, vxc, vyc, thetad, half_length, half_width, walls,
                params, fx, fy, tau, counts, damp, load)  # fmt: skip
    # the x-monotone Walls (x, y_lower, y_upper)
    return lambda xc, yc, theta, vxc, vyc, thetad, half_length, half_width, walls, \
        params, fx, fy, tau, counts, damp=None, load=None: monotone_wall_forces(
            xc, yc, theta, vxc, vyc, thetad, half_length, half_width, walls.x,
            walls.y_lower, walls.y_upper, params, fx, fy, tau, counts, damp,
            load)  # fmt: skip
