"""What each stage's outputs depend on: the config fields its code reads, and one key.

:func:`declared` gives, for every stage, the config fields its code reads (a section
name stands for every field under it; ``{controller}`` is the stage's controller and
``{family}`` that controller's family section). :func:`stage_key` hashes their values,
with the keys of the stages it reads the outputs of (:func:`upstream`): the uneven
runs read the channels, a learned controller reads the learning. Two configs with the
same key for a stage give it byte-identical outputs. The same key decides

- when Snakemake reruns a stage's jobs (each rule's ``stage=`` param, common.smk),
- which results tree makes a stage's outputs for a reading of the sensitivity study
  (:func:`shcsnake.readings.tree_configs`).

The declarations are derived from the code: tests/test_stages.py runs each stage's
code on a config that records every field read and checks that a change of any field
of config/config.yaml changes exactly the keys of the stages that read it.

Fields the code reads but the outputs cannot depend on are left out, each checked by a
test of tests/test_stages.py:

- the metric readings of Eqs. (19)-(20) (:data:`METRIC_READING_KEYS`): the simulations'
  v_avg and COTs are evaluated again from the integrals the run rows keep (``shcsnake
  aggregate``); the learning's runs are in open water from t = 0, where t_start = 0 and
  every reading gives the same numbers (t_max - t_start = t_max, X_CM(t_start) =
  X_CM(0));
- the contact model's fields other than ``contact.substeps`` in open water (and so in
  the learning): every run packs them, no wall uses them (``contact.stiction`` too:
  without a wall point the implicit step adds nothing to the mass matrix);
- a controller's tactile gain ``k_T`` without tactile sensing, and its own λ when its
  weights are learned (they are the learning's output);
- ``learning.weights_file``, the learned weights' path for a standalone command: the
  workflow passes the learned weights as a rule input.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

from shcsnake import environments
from shcsnake.channels import CHANNEL_PARAM_KEYS
from shcsnake.config import config_hash

__all__ = [
    "METRIC_READING_KEYS",
    "READS",
    "REPLICATED",
    "declared",
    "fields_key",
    "reads",
    "simulated",
    "stage_key",
    "stage_names",
    "upstream",
]

#: ``metrics`` keys applied to finished runs (``metrics.apply_readings``).
METRIC_READING_KEYS = ("v_avg_divisor", "cot_distance", "window")

#: What every simulation reads: the seed, the plant (robot, fluid, motor), the
#: integrator (``sim``, ``contact.substeps`` of every step, walls or not) and the
#: summary of a run (Eqs. 19-20 before the readings, amplitudes and phases).
_SIMULATION = (
    "seed",
    "robot",
    "fluid",
    "motor",
    "sim",
    "contact.substeps",
    "metrics.cot_late_start",
    "metrics.steady_fraction",
    "controllers.{controller}",
    "{family}",
)
#: The config fields of the stages that are not experiments; an experiment's are
#: every simulation's (``_SIMULATION``) and its own (``Experiment.reads``,
#: shcsnake.environments), so a new environment needs no entry here.
#: The S and T channels' generator (shcsnake.channels_future), issue 22.
_FUTURE_CHANNELS = tuple(
    f"future.{k}"
    for k in ("dx", "sigma", "width_min", "width_max", "lead_in_length",
              "lead_in_width", "max_drift", "n_bends", "bend_angle", "bend_radius",
              "straight_length", "exit_length", "stem_length", "junction_margin")
)  # fmt: skip
READS: dict[str, tuple[str, ...]] = {
    "channels": (
        "seed",
        "uneven.n_channels",
        *(f"uneven.{k}" for k in CHANNEL_PARAM_KEYS),
    ),
    "learning": (
        *_SIMULATION,
        "learning.duration",
        "learning.learning_rate",
        "learning.fd_step",
        "learning.tolerance",
        "learning.max_iterations",
        "learning.cost_cot_weight",
        "learning.cost_velocity_weight",
        "learning.cot_norm",
        "learning.controller",
    ),
    # issue 22: the S and T channels (the future experiment reads them)
    "future_channels": ("seed", "future.n_s", "future.n_t", *_FUTURE_CHANNELS),
}
#: The experiment whose runs a channel draw repeats (the ``replicate`` stage: one job
#: per controller and draw, so without the experiment's ``shards``).
REPLICATED = "uneven"


def declared(stage: str) -> tuple[str, ...]:
    """The config fields ``stage``'s code reads (``{controller}``, ``{family}`` not yet
    filled in): :data:`READS`, or a registered experiment's."""
    if stage in READS:
        return READS[stage]
    if stage == "replicate":
        shards = f"{REPLICATED}.shards"
        return tuple(f for f in declared(REPLICATED) if f != shards)
    exp = environments.EXPERIMENTS.get(stage)
    if exp is None:
        raise ValueError(f"unknown stage {stage!r} (one of {', '.join(stage_names())})")
    own = exp.reads if exp.reads is not None else (exp.config_section, "contact")
    return (*_SIMULATION, *own)


def simulated() -> tuple[str, ...]:
    """The stages that simulate each controller (one key per controller): every
    registered experiment and the channel draws."""
    return (*environments.names(), "replicate")


def stage_names() -> tuple[str, ...]:
    """Every stage, in the order of the workflow."""
    return (*READS, *simulated())


def upstream(cfg: Mapping[str, Any], stage: str, controller: str | None) -> list[str]:
    """The stages whose outputs ``stage``'s jobs (of ``controller``) read."""
    exp = environments.EXPERIMENTS.get(REPLICATED if stage == "replicate" else stage)
    out = [exp.channels_stage] if exp is not None and exp.needs_channels else []
    if stage in simulated() and cfg["controllers"][controller].get("weights") == (
        "learned"
    ):
        out.append("learning")
    return out


def _controller(cfg: Mapping[str, Any], stage: str, controller: str | None) -> str:
    if stage == "learning":
        return str(cfg["learning"]["controller"])
    if stage in simulated() and controller is None:
        raise ValueError(f"stage {stage!r} needs a controller")
    return str(controller)


def _value(cfg: Mapping[str, Any], path: str) -> Any:
    node: Any = cfg
    for part in path.split("."):
        if not isinstance(node, Mapping) or part not in node:
            return None  # an optional field left out reads as its default
        node = node[part]
    return node


def reads(
    cfg: Mapping[str, Any], stage: str, controller: str | None = None
) -> dict[str, Any]:
    """The fields ``stage`` (of ``controller``) reads and their values in ``cfg``."""
    declaration = declared(stage)
    fields = {}
    if "{controller}" in "".join(declaration):
        from shcsnake.control import section

        c = _controller(cfg, stage, controller)
        fields = {"controller": c, "family": section(cfg["controllers"][c]["family"])}
    paths = [p.format(**fields) for p in declaration]
    out = {p: _value(cfg, p) for p in paths}
    if fields:
        spec = cfg["controllers"][fields["controller"]]
        family = out[fields["family"]] = copy.deepcopy(out[fields["family"]]) or {}
        if not spec.get("tactile"):
            family.get("tactile", {}).pop("k_T", None)  # no sensing: k_T = 0
        if spec.get("weights") == "learned":
            family.pop("lambda", None)  # λ are the learning's (its key has them)
    return out


def stage_key(cfg: Mapping[str, Any], stage: str, controller: str | None = None) -> str:
    """Hash of every config field the outputs of ``stage`` (of ``controller``) depend
    on: those it reads and, through their keys, those of the stages it reads from.

    Two configs with the same key give byte-identical outputs for that stage.
    """
    deps: dict[str, Any] = {"reads": reads(cfg, stage, controller)}
    for s in upstream(cfg, stage, controller):
        deps[s] = stage_key(cfg, s)
    return config_hash(deps)


def fields_key(cfg: Mapping[str, Any], fields: tuple[str, ...]) -> str:
    """Hash of the values of ``fields`` (dotted paths; a section stands for every
    field under it) in ``cfg``: the rerun param of a job that reads the config beyond
    its input files (a figure, the scorecard, a draw's claims), so it reruns when
    those fields or its inputs change and for no other config edit."""
    return config_hash({p: _value(cfg, p) for p in fields})
