"""Controllers: serpenoid (Eqs. 1, 3–5, 7), SHC movement primitives (Eqs. 8–18), steering.

A controller *family* is one module that defines

* ``Params`` — a NamedTuple of its parameters, built once by ``pack(cfg, spec, **kw)``
  (``spec`` is the controller's entry of ``cfg["controllers"]``; the keywords
  ``weights=`` and ``rho=`` reach families that use them);
* ``State`` — a NamedTuple of arrays, made by the compiled ``init_state(p, n_joints)``;
* the compiled kernels the time loop (:mod:`shcsnake.sim`) calls every step:
  ``reference(p, s, steer, err, t, ref, ref_d)`` before the plant step (writes the
  joint reference φ*, φ̇* or advances its own internal signals),
  ``advance(p, s, sensors, dt, ref, ref_d, rng)`` after it (``sensors``: the
  :class:`shcsnake.contact.Sensors` of the previous step, z_T and per-link contact),
  and
  ``observe(p, s, x_out, f_out)`` for the recorder (kernel activity, forcing term);
* the NumPy twins ``reference_numpy`` and ``advance_numpy``: the same laws written
  again in plain NumPy, the reference :func:`shcsnake.sim.run_numpy` runs and the
  kernels are tested against (``init_state`` and ``observe``, which set up and log
  but hold no law, run as the kernel's own ``.py_func`` there).

Optionally

* ``SECTION``, the config section holding the family's parameters and its
  ``steering`` (default: the family's name);
* ``SCHEMA``, that section's JSON schema, when the family brings a section of its own
  (a plugin's): merged into the validated schema as a required section
  (:func:`shcsnake.config.full_schema`), so its config is checked like the paper's;
* ``CONTROLLER_SCHEMA``, the JSON schemas of the keys its controllers' entries add
  (``{key: schema}``; every entry has ``id``, ``family``, ``tactile``, ``label``).

What a controller of the family reads (its stage key, :mod:`shcsnake.stages`) is its
entry and the family's section (:attr:`shcsnake.study.Controller.reads`); whether it
needs the learned weights is :func:`shcsnake.study.is_learned`.

``register(name, module)`` is the one registration a new family needs: the loop
dispatches on the type of ``Params`` at compile time, so the family's kernels are
inlined into a loop specialised (and cached) for it.
"""

from __future__ import annotations

from types import ModuleType
from typing import Any

from numba import types
from numba.extending import overload

from shcsnake import config
from shcsnake.control import serpenoid, shc

__all__ = [
    "FAMILIES",
    "TWINS",
    "advance",
    "family_of",
    "init_state",
    "observe",
    "reference",
    "register",
    "section",
    "twin",
]

# The kernels that hold a family's laws, and the name of each one's NumPy twin.
_LAWS = ("reference", "advance")
TWINS = {k: f"{k}_numpy" for k in _LAWS}

#: Registered families by name (the ``family`` key of a controller in the config).
FAMILIES: dict[str, ModuleType] = {}
_BY_PARAMS: dict[type, ModuleType] = {}


def register(name: str, module: ModuleType) -> None:
    """Make ``module`` the controller family ``name`` (see the module docstring)."""
    for attr in ("Params", "State", "pack", "init_state", *_LAWS, *TWINS.values()):
        if not hasattr(module, attr):
            raise TypeError(f"controller family {name!r} lacks {attr!r}")
    for attr in ("SCHEMA", "CONTROLLER_SCHEMA"):
        if not isinstance(getattr(module, attr, None), dict | None):
            raise TypeError(f"controller family {name!r}: {attr} must be a mapping")
    FAMILIES[name] = module
    _BY_PARAMS[module.Params] = module
    schema = getattr(module, "SCHEMA", None)
    config.extend(
        config.Extension(
            f"family {name}", module.__name__, section(name) if schema else None,
            schema, family=name,
            controller_keys=dict(getattr(module, "CONTROLLER_SCHEMA", None) or {}),
        )
    )  # fmt: skip


def section(family: str) -> str:
    """The config section holding ``family``'s parameters (its ``steering`` among them):
    the module's ``SECTION``, else the family's own name (``serpenoid``, ``shc``)."""
    module = FAMILIES.get(family)
    return getattr(module, "SECTION", family)


def family_of(params: Any) -> ModuleType:
    """The family module whose ``Params`` type ``params`` is."""
    try:
        return _BY_PARAMS[type(params)]
    except KeyError:
        raise TypeError(f"{type(params).__name__} is not a registered family") from None


def twin(params: Any, kernel: str) -> Any:
    """The plain-Python/NumPy version of ``kernel`` for the family of ``params``: the
    family's own twin of a law (:data:`TWINS`), the interpreted kernel otherwise."""
    module = family_of(params)
    if kernel in TWINS:
        return getattr(module, TWINS[kernel])
    return getattr(module, kernel).py_func


# ---- compile-time dispatch on the Params type (numba overloads) ----------------------


def _kernel(p: Any, name: str) -> Any:
    if isinstance(p, types.BaseNamedTuple):
        module = _BY_PARAMS.get(p.instance_class)
        if module is not None:
            return getattr(module, name)
    return None


def init_state(p, n_joints):  # pragma: no cover - replaced by the overload in jit code
    return family_of(p).init_state(p, n_joints)


def reference(p, s, steer, err, t, ref, ref_d):  # pragma: no cover
    family_of(p).reference(p, s, steer, err, t, ref, ref_d)


def advance(p, s, sensors, dt, ref, ref_d, rng):  # pragma: no cover
    family_of(p).advance(p, s, sensors, dt, ref, ref_d, rng)


def observe(p, s, x_out, f_out):  # pragma: no cover
    family_of(p).observe(p, s, x_out, f_out)


@overload(init_state, jit_options={"cache": True})
def _init_state(p, n_joints):
    fn = _kernel(p, "init_state")
    if fn is not None:
        return lambda p, n_joints: fn(p, n_joints)


@overload(reference, jit_options={"cache": True, "_nrt": False})
def _reference(p, s, steer, err, t, ref, ref_d):
    fn = _kernel(p, "reference")
    if fn is not None:
        return lambda p, s, steer, err, t, ref, ref_d: fn(
            p, s, steer, err, t, ref, ref_d
        )


@overload(advance, jit_options={"cache": True, "_nrt": False})
def _advance(p, s, sensors, dt, ref, ref_d, rng):
    fn = _kernel(p, "advance")
    if fn is not None:
        return lambda p, s, sensors, dt, ref, ref_d, rng: fn(
            p, s, sensors, dt, ref, ref_d, rng
        )


@overload(observe, jit_options={"cache": True, "_nrt": False})
def _observe(p, s, x_out, f_out):
    fn = _kernel(p, "observe")
    if fn is not None:
        return lambda p, s, x_out, f_out: fn(p, s, x_out, f_out)


register("serpenoid", serpenoid)
register("shc", shc)
