"""The study's environments as plugins: one module per experiment, registered once.

An *experiment* (§2.3: open water, straight channels, uneven channels; and, beyond the
paper, issue 22's S and T channels, ``future``) is an object of
a subclass of :class:`Experiment`, defined in one module of this package (or of any
installed package) and registered once, with :func:`register` at the end of its module. A plugin's module
is named by the config's ``plugins`` key, the one plugin mechanism of the package
(controller families use it too): :func:`shcsnake.config.load_plugins` imports it
when the config is loaded, in every process the workflow starts::

    plugins: [one_wall]            # one_wall.py ends with register(ONE_WALL)

It owns everything that differs between experiments:

* its name (the config section it reads, the results directory
  ``results/<name>/``, the ``experiment`` column of its run rows);
* its environments (:meth:`Experiment.environments`): the walls (or none) of each run,
  its start, whether steering is on, its reference path (:class:`Line`) and its seed
  identity (``env_id``; the spawn key is ``(NAMESPACES[stage], controller id, env_id)``,
  :func:`shcsnake.seeds.spawn_key`);
* its one-line syntax for ``shcsnake simulate --environment`` (:meth:`Experiment.parse`);
* how a run is finished (:meth:`Experiment.finish`) and which series are kept
  (:meth:`Experiment.keep_series`);
* how the workflow runs it: one job per controller, or per controller and shard
  (``sharded``), and the job's run time.

Everything else (``shcsnake.experiments``, the ``shcsnake experiment`` command, the
workflow's generic ``simulate`` rule, the run tables' categories) iterates
:data:`EXPERIMENTS`.
"""

from __future__ import annotations

from typing import Any

from shcsnake.environments import future, open_water, straight, uneven
from shcsnake.environments.base import Environment, Experiment, Line

__all__ = [
    "EXPERIMENTS",
    "Environment",
    "Experiment",
    "Line",
    "experiment",
    "names",
    "parse",
    "register",
]

#: Registered experiments by name, in registration order.
EXPERIMENTS: dict[str, Experiment] = {}


def register(exp: Experiment) -> Experiment:
    """Add ``exp`` to :data:`EXPERIMENTS` (the one registration an experiment needs)."""
    if not isinstance(exp, Experiment):
        raise TypeError(f"an experiment must be an Experiment, got {exp!r}")
    for attr in ("name", "token", "syntax"):
        if not isinstance(getattr(exp, attr, None), str) or not getattr(exp, attr):
            raise TypeError(f"experiment {exp!r} lacks a {attr!r} string")
    if exp.name in EXPERIMENTS:
        raise ValueError(f"experiment '{exp.name}' is already registered")
    taken = {e.token: e.name for e in EXPERIMENTS.values()}
    if exp.token in taken:
        raise ValueError(
            f"experiment '{exp.name}': token '{exp.token}' is already "
            f"experiment '{taken[exp.token]}''s"
        )
    EXPERIMENTS[exp.name] = exp
    return exp


def names() -> list[str]:
    """The registered experiments' names, in registration order."""
    return list(EXPERIMENTS)


def experiment(name: str) -> Experiment:
    """The registered experiment ``name`` (ValueError naming the choices otherwise)."""
    try:
        return EXPERIMENTS[name]
    except KeyError:
        raise ValueError(
            f"unknown experiment '{name}' (choose from {', '.join(EXPERIMENTS)})"
        ) from None


def parse(cfg: dict[str, Any], text: str) -> Environment:
    """``TOKEN[:ARG]`` (e.g. ``open``, ``straight:0.30``, ``uneven:FILE#3``), SPEC §9."""
    token, _, arg = text.partition(":")
    for exp in EXPERIMENTS.values():
        if exp.token == token:
            return exp.parse(cfg, arg)
    syntaxes = " | ".join(e.syntax for e in EXPERIMENTS.values())
    raise ValueError(f"unknown environment '{text}' ({syntaxes})")


for _exp in (open_water.OPEN_WATER, straight.STRAIGHT, uneven.UNEVEN, future.FUTURE):
    register(_exp)
