"""The study's environments as plugins: one module per experiment, registered once.

An *experiment* (§2.3: open water, straight channels, uneven channels; and, beyond the
paper, issue 22's bend and junction channels, ``bends``) is an object of a subclass of
:class:`Experiment` (a channel experiment: of :class:`ChannelExperiment`), defined in
one module of this package (or of any installed package) and registered once, with
:func:`register` at the end of its module. A plugin's module is named by the config's
``plugins`` key, the one plugin mechanism of the package (controller families use it
too): :func:`shcsnake.config.load_plugins` imports it when the config is loaded, in
every process the workflow starts::

    plugins: [my_experiment]       # my_experiment.py ends with register(MINE)

It owns everything that differs between experiments (:class:`Experiment`): its name,
its config section and that section's schema, its seed namespace and id, what its runs
read, its environments and their one-line syntax, how a run is finished and which
series are kept, whether it is in the paper's study, replicated over the channel
draws, judged by the claims or reported on its own, and how the workflow runs it (one
job per controller, or per controller and shard, and the job's run time).

Everything else (``shcsnake.experiments``, the ``shcsnake experiment`` command, the
validated schema, the seed namespaces, the workflow's rules, the run tables'
categories, the output layout) iterates :data:`EXPERIMENTS` when it needs it, never at
import.
"""

from __future__ import annotations

from typing import Any

from shcsnake import config
from shcsnake.environments.base import Environment, Experiment, Line
from shcsnake.environments.channel import ChannelExperiment

__all__ = [
    "EXPERIMENTS",
    "ChannelExperiment",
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
    if exp.schema is not None and not isinstance(exp.schema, dict):
        raise TypeError(f"experiment '{exp.name}': its schema must be a mapping")
    taken = {e.token: e.name for e in EXPERIMENTS.values()}
    if exp.token in taken:
        raise ValueError(
            f"experiment '{exp.name}': token '{exp.token}' is already "
            f"experiment '{taken[exp.token]}''s"
        )
    if exp.seed_namespace is not None:
        from shcsnake.seeds import register_namespace

        register_namespace(exp.seed_stage, exp.seed_namespace)
    EXPERIMENTS[exp.name] = exp
    config.extend(
        config.Extension(
            f"experiment {exp.name}", type(exp).__module__, exp.config_section,
            exp.schema, controllers=True, check=exp.check_config,
        )
    )  # fmt: skip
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


def _register_the_papers() -> None:
    from shcsnake.environments import bends, open_water, straight, uneven

    for exp in (open_water.OPEN_WATER, straight.STRAIGHT, uneven.UNEVEN, bends.BENDS):
        register(exp)


_register_the_papers()
