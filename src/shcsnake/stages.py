"""What each stage's outputs depend on: the config fields its code reads, and one key.

:func:`declared` gives, for every stage, the config fields its code reads (a section
name stands for every field under it; ``{controller}`` is the stage's controller and
``{family}`` that controller's family section): the learning's here, an experiment's
and its channels stage's in its class (``Experiment.reads``,
``ChannelExperiment.channel_reads``), a controller's from the
:class:`~shcsnake.study.Study`. :func:`stage_key` hashes their values, with the keys
of the stages it reads the outputs of (:func:`upstream`): the uneven runs read the
channels, a learned controller reads the learning. Two configs with the same key for a
stage give it byte-identical outputs. The same key decides

- when Snakemake reruns a stage's jobs (each rule's ``stage=`` param, common.smk),
- which results tree makes a stage's outputs for a reading of the sensitivity study
  (:func:`shcsnake.readings.tree_configs`),
- whether the learning resumes a checkpoint (:func:`shcsnake.learn.learning_hash`: the
  learning's key without its stop rule).

Every other job that reads the config beyond its input files (a *consumer*: the
aggregation, the power analysis, the scorecard, a draw's claims, a report, a figure)
declares the fields it reads too (:data:`CONSUMERS`, each figure's ``reads`` in
``figures.registry``, the screening's), and reruns by :func:`fields_key` of them: one
mechanism, declared reads and their hash, for every job.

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
- a controller's ``label`` (how it is shown), and its ``id`` in the learning (every
  evaluation draws the key (4,));
- a controller's tactile gain ``k_T`` without tactile sensing, and its own λ when its
  weights are learned (they are the learning's output);
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

from shcsnake import environments
from shcsnake.config import config_hash

__all__ = [
    "CONSUMERS",
    "METRIC_READING_KEYS",
    "READS",
    "consumer_reads",
    "declared",
    "fields_key",
    "reads",
    "replicated",
    "simulated",
    "stage_key",
    "stage_names",
    "upstream",
]

#: ``metrics`` keys applied to finished runs (``metrics.apply_readings``).
METRIC_READING_KEYS = ("v_avg_divisor", "cot_distance", "window")
_METRIC_READINGS = tuple(f"metrics.{k}" for k in METRIC_READING_KEYS)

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
#: The config fields of the stages that are neither an experiment nor its channels:
#: an experiment's are every simulation's (``_SIMULATION``) and its own
#: (``Experiment.reads``), its channels stage's ``ChannelExperiment.channel_reads``, so
#: a new experiment needs no entry here.
READS: dict[str, tuple[str, ...]] = {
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
}

#: The config fields each consumer job reads beyond its input files (its rerun param,
#: :func:`fields_key`); ``*`` stands for every key of a mapping. tests/test_stages.py
#: measures each one's reads. A figure's are its registry spec's ``reads``, the claims'
#: ``claim_metrics.CONFIG_READS`` (the scorecard and a draw's claims add them).
CONSUMERS: dict[str, tuple[str, ...]] = {
    # v_avg and the COTs again under the metric readings of Eqs. (19)-(20) (the
    # robot's mass and gravity in Eq. 20); the controllers' order (their ids)
    "aggregate": (*_METRIC_READINGS, "robot", "sim.gravity", "controllers.*.id"),
    # a sharded experiment's shards of one controller: the controllers' order
    "merge": ("controllers.*.id",),
    # one group per compared controller
    "power": (
        "stats.power_effect_size",
        "stats.power_alpha",
        "stats.power_target",
        "uneven.n_channels",
        "uneven.controllers",
    ),  # fmt: skip
    # a draw's claims (beyond the claims' own reads, claim_metrics.CONFIG_READS): its
    # runs aggregated as `aggregate` does, its statistics, its channels' width rule
    "replicate_summary": (
        *_METRIC_READINGS,
        "robot",
        "sim.gravity",
        "controllers.*.id",
        "seed",
        "stats.n_resamples",
        "stats.confidence",
        "stats.alpha",
        "uneven.width_min_rule",
    ),  # fmt: skip
    # the scorecard (beyond the claims' own reads): the verdicts over draws (one
    # group per judged controller), the channels' width rule
    "scorecard": ("uneven.controllers", "uneven.width_min_rule"),
    # an experiment's report: its controllers, the statistics, its groups
    "report": (
        "seed",
        "stats.n_resamples",
        "stats.confidence",
        "{section}.controllers",
    ),
}


def consumer_reads(consumer: str, **fields: str) -> tuple[str, ...]:
    """The declared reads of ``consumer`` (:data:`CONSUMERS`), ``{field}`` filled in."""
    return tuple(f.format(**fields) for f in CONSUMERS[consumer])


def replicated() -> str:
    """The experiment whose runs a channel draw repeats (``Experiment.replicated``:
    the uneven channels; the ``replicate`` stage is one job per controller and draw,
    so without the experiment's ``shards``)."""
    names = [e.name for e in environments.EXPERIMENTS.values() if e.replicated]
    if len(names) != 1:
        raise ValueError(f"one experiment must be replicated, got {names}")
    return names[0]


def _channel_stages() -> dict[str, Any]:
    """The registered channel experiments by the stage that makes their channels."""
    return {
        e.channels_stage: e
        for e in environments.EXPERIMENTS.values()
        if e.needs_channels and e.channels_stage
    }


def declared(stage: str) -> tuple[str, ...]:
    """The config fields ``stage``'s code reads (``{controller}``, ``{family}`` not yet
    filled in): :data:`READS`, a channel experiment's channels stage's, or a
    registered experiment's."""
    if stage in READS:
        return READS[stage]
    if stage == "replicate":
        name = replicated()
        shards = f"{name}.shards"
        return tuple(f for f in declared(name) if f != shards)
    maker = _channel_stages().get(stage)
    if maker is not None:
        return tuple(maker.channel_reads)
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
    return (*_channel_stages(), *READS, *simulated())


def upstream(cfg: Mapping[str, Any], stage: str, controller: str | None) -> list[str]:
    """The stages whose outputs ``stage``'s jobs (of ``controller``) read."""
    from shcsnake.study import is_learned

    exp = environments.EXPERIMENTS.get(replicated() if stage == "replicate" else stage)
    out = [exp.channels_stage] if exp is not None and exp.needs_channels else []
    if stage in simulated() and is_learned(cfg["controllers"][controller]):
        out.append("learning")
    return out


def _controller(cfg: Mapping[str, Any], stage: str, controller: str | None) -> str:
    if stage == "learning":
        return str(cfg["learning"]["controller"])
    if stage in simulated() and controller is None:
        raise ValueError(f"stage {stage!r} needs a controller")
    return str(controller)


def _value(cfg: Mapping[str, Any], path: str) -> Any:
    """The value at the dotted ``path``; ``*`` stands for every key of a mapping (a
    mapping of their values)."""
    head, _, rest = path.partition(".")
    if head == "*":
        if not isinstance(cfg, Mapping):
            return None
        return {k: _value(v, rest) if rest else v for k, v in cfg.items()}
    if not isinstance(cfg, Mapping) or head not in cfg:
        return None  # an optional field left out reads as its default
    return _value(cfg[head], rest) if rest else cfg[head]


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
        from shcsnake.study import is_learned

        spec = cfg["controllers"][fields["controller"]]
        key = f"controllers.{fields['controller']}"
        entry = out[key] = dict(out[key])
        entry.pop("label", None)  # how it is shown: no run reads it
        if stage == "learning":
            entry.pop("id", None)  # every evaluation draws (4,): no controller id
        family = out[fields["family"]] = copy.deepcopy(out[fields["family"]]) or {}
        if not spec.get("tactile"):
            family.get("tactile", {}).pop("k_T", None)  # no sensing: k_T = 0
        if is_learned(spec):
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
