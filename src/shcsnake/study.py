"""The study a config describes, as one typed record: :class:`Study`.

Built once from the run's effective config (:meth:`Study.from_config`) and passed down,
so no module reads the packaged config's lists at run time. It holds

* the controllers (:class:`Controller`), in the order of their ids: each with its
  stable ``id`` (the config's, validated unique: the seed id of its runs, so
  reordering the config's ``controllers`` changes no output), its ``label`` (the
  config's, else the paper's wording of :data:`shcsnake.LOOKS`), its ``family`` and
  its hooks: whether it needs the learned weights (:attr:`Controller.learned`, the one
  "is learned" predicate) and the config fields it reads (:attr:`Controller.reads`);
* the registered experiments of the config and the controllers each runs;
* the experiment whose runs the claims judge (``judged``: the uneven channels) and the
  one repeated over the channel draws (``replicated``).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

__all__ = ["Controller", "Study", "is_learned", "study"]


def is_learned(spec: Mapping[str, Any]) -> bool:
    """Whether the controller of config entry ``spec`` uses the learned SHC weights
    (``weights: learned``, paper §2.2.6): the one spelling of the predicate."""
    return spec.get("weights") == "learned"


@dataclass(frozen=True)
class Controller:
    """One controller of the config: name, stable id, label, family and hooks."""

    name: str
    id: int
    family: str
    label: str
    weights: str | None
    tactile: bool | str

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any], name: str) -> Controller:
        """Controller ``name`` of ``cfg`` (reading its entry only); ValueError naming
        the choices when the config has none of that name."""
        from shcsnake import LOOKS

        if name not in cfg["controllers"]:
            raise ValueError(
                f"unknown controller '{name}' (choose from "
                f"{', '.join(cfg['controllers'])})"
            )
        spec = cfg["controllers"][name]
        look = LOOKS.get(name)
        label = spec.get("label") or (look.label if look else name)
        return cls(
            name, int(spec["id"]), str(spec["family"]), str(label),
            spec.get("weights"), spec.get("tactile", False),
        )  # fmt: skip

    @property
    def learned(self) -> bool:
        """It reads the learned weights (the learning's output)."""
        return self.weights == "learned"

    @property
    def section(self) -> str:
        """The config section of its family's parameters (``serpenoid``, ``shc``)."""
        from shcsnake.control import section

        return section(self.family)

    @property
    def reads(self) -> tuple[str, ...]:
        """The config fields its runs read beyond the plant's: its entry and its
        family's section (:mod:`shcsnake.stages`)."""
        return (f"controllers.{self.name}", self.section)


@dataclass(frozen=True)
class Study:
    """The controllers and experiments of one config (module docstring).

    Built once from the config (:meth:`from_config`) and passed down; each part is
    read from the config when first asked for, so a job that needs only the order of
    the controllers, or the judged experiment's, reads only those fields (its declared
    reads, :mod:`shcsnake.stages`).
    """

    config: Mapping[str, Any] = field(repr=False)

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any]) -> Study:
        """The study of ``cfg`` (a validated config)."""
        return cls(cfg)

    @functools.cached_property
    def order(self) -> tuple[str, ...]:
        """Every controller's name, in the order of the ids (tables, plots,
        categories)."""
        from shcsnake import controllers

        return controllers(dict(self.config))

    @functools.cached_property
    def controllers(self) -> dict[str, Controller]:
        """Every controller, in the order of the ids."""
        return {n: Controller.from_config(self.config, n) for n in self.order}

    @functools.cached_property
    def _experiments(self) -> dict[str, Any]:
        """The registered experiments the config has a section for."""
        from shcsnake import environments

        return {
            e.name: e
            for e in environments.EXPERIMENTS.values()
            if e.config_section in self.config
        }

    @property
    def experiments(self) -> dict[str, tuple[str, ...]]:
        """Each experiment of the config and the controllers it runs."""
        return {
            n: tuple(e.controllers(dict(self.config)))
            for n, e in self._experiments.items()
        }

    @property
    def judged(self) -> str | None:
        """The experiment whose runs the claims judge (``Experiment.judged``)."""
        return next((n for n, e in self._experiments.items() if e.judged), None)

    @property
    def replicated(self) -> str | None:
        """The experiment repeated over the channel draws (``Experiment.replicated``)."""
        return next((n for n, e in self._experiments.items() if e.replicated), None)

    def controller(self, name: str) -> Controller:
        """Controller ``name`` (ValueError naming the choices otherwise)."""
        return Controller.from_config(self.config, name)

    def learned(self, name: str) -> bool:
        """Whether controller ``name`` reads the learned weights."""
        return self.controller(name).learned

    @property
    def judged_controllers(self) -> tuple[str, ...]:
        """The controllers the claims compare: the judged experiment's (the paper's
        five in the uneven channels)."""
        if self.judged is None:
            return ()
        return tuple(self._experiments[self.judged].controllers(dict(self.config)))


def study(cfg: Mapping[str, Any]) -> Study:
    """:meth:`Study.from_config` of ``cfg``."""
    return Study.from_config(cfg)
