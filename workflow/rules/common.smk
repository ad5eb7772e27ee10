# Shared logic of the workflow: wildcard constraints, the values that reach the rules
# through params:, the get_* input functions and the list of final targets. Rule files
# contain rules only.
#
# Parsing has no side effects: it writes nothing (the config the jobs read is the
# output of a rule, see config.smk), changes no environment variable and the DAG
# depends on the config alone, not on the host. So a second snakemake, even a dry run
# with another config, cannot change a run in progress.

import functools
import json
import os
import shlex
import sys

import shcsnake
import shcsnake.environments
from shcsnake import layout
from shcsnake.animate import VIDEOS
from shcsnake.claim_metrics import CONFIG_READS as CLAIM_CONFIG_READS
from shcsnake.config import (
    ConfigError,
    config_hash,
    config_overlay,
    effective_config_text,
    normalize_config,
)
from shcsnake.figures.registry import FIGURES, figure_inputs
from shcsnake.io import write_text_atomic
from shcsnake.replicates import draw_seed
from shcsnake.screening import config_reads as screening_reads
from shcsnake.readings import (
    DEFAULT_TREE,
    load_readings,
    tree_configs,
    tree_path,
    tree_source,
)
from shcsnake.stages import consumer_reads, fields_key, stage_key
from shcsnake.study import Study

# The config contract of the shcsnake commands (shcsnake.config.normalize_config: the
# schema's types, bounds and the cross-field rules), for this tree's config (the
# Snakefile's, or a reading's of the sensitivity study), before any job. A bad config
# stops here with one line naming the key.
try:
    config.update(normalize_config(config))
except ConfigError as exc:
    sys.exit(f"config error: {exc}")


# Rules call the shcsnake CLI through shell:. When it is not on PATH (snakemake started
# as .venv/bin/snakemake without activating the environment) a job looks for it beside
# the interpreter running Snakemake; a shcsnake on PATH (an activated environment, a
# conda environment of --software-deployment-method conda) is used as it is.
shell.prefix(
    "set -euo pipefail; command -v shcsnake >/dev/null || "
    f'PATH={shlex.quote(os.path.dirname(sys.executable))}:"$PATH"; '
)


##### constants #####

VERSION = shcsnake.__version__

# The results tree. The default tree is results/; each reading of the sensitivity study
# (sensitivity.smk) runs these same rules as a module whose config's `tree` section
# names its own tree and, stage by stage, the tree whose outputs it shares.
TREE = config.get("tree") or {}
RESULTS = TREE.get("results", layout.ROOT)
LOGS = os.path.normpath(os.path.join("logs", os.path.relpath(RESULTS, layout.ROOT)))
# The study of this config (its controllers by id, the experiments and what each runs).
STUDY = Study.from_config(config)


def source(stage, controller=None):
    """The results tree that makes ``stage``'s outputs (of ``controller``) for this one."""
    return tree_source(config, stage, controller)


def result(rel):
    """Path of the results file ``rel`` (relative to a tree) in the tree that makes it."""
    return tree_path(config, rel)


def effective_config_path(cfg):
    """Where ``cfg``'s effective config is written: named by its hash, never changed."""
    return layout.effective_config(config_hash(cfg))


CONFIG_HASH = config_hash(config)

# The config the shcsnake commands get as --config: config/config.yaml merged with any
# --configfile or --config, in a file named by its hash (rule effective_config,
# config.smk). Each config has its own file, which never changes. The commands also
# get CONFIG_OVERLAY (--config-overlay), the config's differences from the packaged
# one, and write the file from it when it is missing (get_effective_config).
EFFECTIVE_CONFIG = effective_config_path(config)
CONFIG_OVERLAY = config_overlay(config)
ENV = "../envs/shcsnake.yaml"

# The registered experiments (shcsnake.environments, a plugin's too): the generic rule
# `simulate` runs the unsharded ones as one job per controller, each channel
# experiment has its channels rule and its sharded rule (experiments.smk).
EXPERIMENTS = shcsnake.environments.EXPERIMENTS
UNSHARDED_EXPERIMENTS = [name for name, e in EXPERIMENTS.items() if not e.sharded]
# The experiment repeated over the channel draws (SPEC §11: the uneven channels).
REPLICATED = STUDY.replicated
REPLICATED_CONTROLLERS = list(STUDY.experiments[REPLICATED])
# Channel draws (SPEC §11): 0 is the study's own, 1 ... replicates - 1 redraw them.
DRAWS = list(range(config["replicates"]))

STATS_METRICS = ("v_avg", "cot")
STATS_QUERY = shcsnake.VALID_UNEVEN_QUERY


##### figures #####


# The figures (shcsnake.figures.registry.FIGURES): the files each reads (figure_files),
# the config fields (its rerun param, figure_reads), its report grouping.


def figure_reads(fig):
    """params: the key of the config fields figure ``fig`` reads (its spec's reads)."""
    return fields_key(config, FIGURES[fig].reads)


def figure_files(fig):
    """The input files of figure ``fig`` by role, the table shcsnake figures reads."""
    return {
        role: [result(p) for p in paths]
        for role, paths in figure_inputs(fig, config).items()
    }


def figure_results(fig):
    """params: the results directory of figure ``fig``, from its first input file."""
    role, paths = next(iter(figure_inputs(fig, config).items()))

    def get(wildcards, input):
        return input[role][0][: -len(paths[0])].rstrip("/")

    return get


FIGURE_NAMES = tuple(FIGURES)


##### the output contract (shcsnake.layout) #####

# Every rule's outputs, log and benchmark, by the rule's name (the rules take them from
# here with outputs(), logfile(), benchfile()), so no rule spells a results path.
STAGES = layout.stage_table(EXPERIMENTS.values(), FIGURE_NAMES)

# The rule outputs shown in the HTML report, (rule name, role) -> report() arguments.
REPORTED = {
    ("make_tables", "table4"): ("table4", "Tables", "Open water", {"table": "Table 4"}),
    ("make_tables", "table5"): (
        "table5", "Tables", "Uneven channels", {"table": "Table 5"},
    ),
    ("power_analysis", "power"): (
        "power", "Tables", "Uneven channels", {"table": "Power analysis"},
    ),
    ("make_energy_table", "csv"): (
        "energy", "Tables", "Energy accounts", {"table": "Energy accounts"},
    ),
    ("make_scorecard", "md"): ("fidelity", "Fidelity", None, {"table": "Scorecard"}),
    ("collect_replicates", "table5"): (
        "replicates", "Tables", "Uneven channels",
        {"table": "Table 5 over channel draws"},
    ),
    ("sensitivity", "heatmap"): (
        "sensitivity", "Sensitivity", None, {"figure": "Claims x readings"},
    ),
    ("screening_report", "figure"): (
        "screening", "Screening", None,
        {"figure": "mu* per parameter and quantity"},
    ),
}  # fmt: skip
# An experiment's report (report_<name>): its table and figures, captioned by
# workflow/report/<name>_<role>.rst where that exists.
REPORT_ITEMS = {"table": "table", "trajectories": "trajectories",
                "metrics": "velocity and COT"}  # fmt: skip
for _name, _exp in EXPERIMENTS.items():
    if _exp.reported:
        for _role, _item in REPORT_ITEMS.items():
            REPORTED[(f"report_{_name}", _role)] = (
                f"{_name}_{_role}",
                _exp.report_category or f"Experiment {_name}",
                None,
                {"item": _item},
            )
for _fig, _spec in FIGURES.items():
    REPORTED[(f"plot_{_fig}", "png")] = (
        _fig, "Figures", _spec.subcategory, {"figure": _spec.label},
    )  # fmt: skip


def _fill(template, fixed):
    for key, value in fixed.items():
        template = template.replace(f"{{{key}}}", str(value))
    return template


# The captions of the report items (workflow/report/), found from this file.
REPORT_CAPTIONS = os.path.normpath(
    os.path.join(str(workflow.current_basedir), "..", "report")
)


def _report(rule_name, role, path):
    """``path`` wrapped for the HTML report when (rule_name, role) is shown there,
    with its caption (workflow/report/<name>.rst, where it exists)."""
    item = REPORTED.get((rule_name, role))
    if item is None:
        return path
    name, category, subcategory, labels = item
    kw = {"subcategory": subcategory} if subcategory else {}
    caption = os.path.join(REPORT_CAPTIONS, f"{name}.rst")
    if os.path.exists(caption):
        kw["caption"] = caption
    return report(path, category=category, labels=labels, **kw)


def outputs(rule_name, **fixed):
    """output: rule ``rule_name``'s files by role (shcsnake.layout.stage_table), in
    this tree (the effective config: in the default one), ``fixed`` fields filled in."""
    stage = STAGES[rule_name]
    root = RESULTS if stage.in_tree else "."
    return {
        role: _report(rule_name, role, os.path.normpath(f"{root}/{_fill(t, fixed)}"))
        for role, t in stage.outputs.items()
    }


def output_path(rule_name, role, **fixed):
    """One output file of rule ``rule_name`` (plain, for another rule's input)."""
    path = STAGES[rule_name].outputs[role]
    return os.path.normpath(f"{RESULTS}/{_fill(path, fixed)}")


def logfile(rule_name, **fixed):
    """log: rule ``rule_name``'s log in this tree's logs."""
    return f"{LOGS}/{_fill(STAGES[rule_name].log, fixed)}"


def benchfile(rule_name, **fixed):
    """benchmark: rule ``rule_name``'s benchmark record in this tree's logs."""
    return f"{LOGS}/{_fill(STAGES[rule_name].benchmark_path, fixed)}"


# What the jobs read from the tree that makes it (result(), the sensitivity study's
# sharing): the uneven channels, the learned weights.
CHANNELS_IN = result(layout.CHANNELS)
WEIGHTS_IN = result(layout.WEIGHTS)
RUNS = output_path("aggregate_runs", "runs")
REPLICATE_CLAIMS = output_path("collect_replicates", "claims")

# Supplementary videos: the format is a config choice (videos.format, default gif; mp4
# needs ffmpeg), so the DAG does not depend on what the host has installed.
VIDEO_FORMAT = lookup(dpath="videos/format", within=config, default="gif")


wildcard_constraints:
    video="|".join(VIDEOS),
    controller="|".join(shcsnake.controllers(config)),
    shard=r"\d+",
    draw=r"\d+",
    metric="|".join(STATS_METRICS),
    point=r"base|p\d+",


##### values for params: #####


def get_effective_config(wildcards, input):
    """params: the effective config file, EFFECTIVE_CONFIG, and CONFIG_OVERLAY to write
    it from (``--config HASH.yaml --config-overlay JSON``).

    A job finds its config whatever ran before it: rule effective_config is no job's
    input (see config.smk), so a job run on its own (a single target after a config
    change, a workflow used as a module) writes the file itself, atomically, and only
    a config whose hash is its name (shcsnake.config.ensure_effective_config).

    A function of the job's input, so Snakemake does not compare it between runs (it
    takes such params as derived from the input): its name is the config's hash, and a
    job reruns for a change of the config values it depends on (its other params), not
    for a change elsewhere in the config.
    """
    return f"{EFFECTIVE_CONFIG} --config-overlay {shlex.quote(CONFIG_OVERLAY)}"


def reads(consumer, *more, **fields):
    """params: the key of the config fields ``consumer`` reads beyond its input files
    (shcsnake.stages.CONSUMERS, and ``more``): its one rerun param, as a stage's is
    its stage key (stage_param) and a figure's its spec's reads."""
    return fields_key(config, (*consumer_reads(consumer, **fields), *more))


def stage_param(stage):
    """params: the stage key of ``stage`` (of the job's controller), shcsnake.stages.

    The one config-dependent param of a stage's jobs: a job reruns when a config
    field its stage reads (or a stage it reads from) changes, and for no other.
    """

    def get(wildcards):
        return stage_key(config, stage, wildcards.get("controller"))

    return get


def directory_of(name, kind="output", up=1):
    """params: the directory ``up`` levels above the job's input or output ``name``.

    For a list of files, the directory they share (e.g. results/stats above the
    stats/{metric}/*.csv files with ``up=2``).
    """

    def get(wildcards, input, output):
        files = (input if kind == "input" else output)[name]
        dirs = set()
        for path in [files] if isinstance(files, str) else files:
            for _ in range(up):
                path = os.path.dirname(path)
            dirs.add(path)
        (directory,) = dirs
        return directory

    return get


##### input functions #####


def get_weights(wildcards):
    """The learned-weights file (of the tree that makes the learning), for learned
    controllers only (shcsnake.study.Controller.learned)."""
    return [WEIGHTS_IN] if STUDY.learned(wildcards.controller) else []


def get_weights_arg(wildcards, input):
    """``--weights FILE`` for learned controllers, nothing for the others."""
    return f"--weights {input.weights}" if input.weights else ""


def shards(exp):
    """The shards of sharded experiment ``exp``: 0 ... <section>.shards - 1."""
    return list(range(config[exp.config_section]["shards"]))


def get_shards(exp, role="runs"):
    """input: the shard tables (``role`` runs or series) of one controller of
    sharded experiment ``exp``."""
    name = f"simulate_{exp.name}_shard"

    def get(wildcards):
        c = wildcards.controller
        return [output_path(name, role, controller=c, shard=k) for k in shards(exp)]

    return get


def experiment_runs(exp, role="runs"):
    """Every run table (``role`` runs or series) of experiment ``exp``: its shards' or
    its per-controller tables, in this tree."""
    if exp.sharded:
        name = f"simulate_{exp.name}_shard"
        return [
            output_path(name, role, controller=c, shard=k)
            for c in exp.controllers(config)
            for k in shards(exp)
        ]
    return [
        output_path("simulate", role, experiment=exp.name, controller=c)
        for c in exp.controllers(config)
    ]


def get_run_tables():
    """Every per-controller run table that goes into results/runs.parquet: each
    registered experiment's of the study (shcsnake.environments), in registration
    order, from the tree that makes it."""
    return [
        result(layout.runs(name, c))
        for name, exp in EXPERIMENTS.items()
        if exp.in_study
        for c in exp.controllers(config)
    ]


def get_draw_seed(wildcards):
    """params: the root seed of channel draw ``wildcards.draw``."""
    return draw_seed(config["seed"], int(wildcards.draw))


def get_draw_inputs(wildcards):
    """The channels and the run tables of the replicated experiment (the uneven
    channels) of channel draw ``wildcards.draw``.

    Draw 0 is the study's own (the experiment's merged tables); the others are made
    by the replicate rules.
    """
    d = int(wildcards.draw)
    runs = [layout.draw(d, layout.runs(REPLICATED, c)) for c in REPLICATED_CONTROLLERS]
    return {
        "channels": result(layout.draw(d, layout.channels(REPLICATED))),
        "uneven": [result(p) for p in runs],
    }


def stats_files(metrics=STATS_METRICS, names=layout.STATS_FILES):
    return [output_path("compute_stats", n, metric=m) for m in metrics for n in names]


def get_video_stage(wildcards):
    """params: the stage keys of the runs a video simulates (its experiment, each of
    its controllers): a video reruns when its runs would."""
    spec = VIDEOS[wildcards.video]
    keys = [stage_key(config, spec.experiment, c) for c in spec.controllers]
    return json.dumps(keys)


##### the sensitivity study #####


def reading_trees(readings):
    """The results tree of the default config (``default``) and of every reading."""
    return {
        DEFAULT_TREE: RESULTS,
        **{n: c["tree"]["results"] for n, c in readings.items()},
    }


def reading_inputs(readings):
    """What the claims matrix reads from each tree: the scorecard and Tables 4-5."""
    files = (
        layout.FIDELITY_CSV,
        layout.table("table4", "csv"),
        layout.table("table5", "csv"),
    )
    return [f"{t}/{f}" for t in reading_trees(readings).values() for f in files]


##### the screening study (rules/screening.smk) #####

# the config fields the design and the report read (their rerun param)
SCREENING_READS = fields_key(config, screening_reads(config))


@functools.cache
def screening_points():
    """Every point of the screening's design: its config, with its results tree.

    Computed on first use only (the screening target or one of its jobs), so a run of
    other targets pays nothing for the design. A point's job gets its effective config
    as every job does (get_effective_config): the hash-named file and the overlay to
    write it from when it is missing.
    """
    from shcsnake.screening import ScreeningError, point_configs

    try:
        return point_configs(config, RESULTS)
    except ScreeningError as exc:
        raise WorkflowError(str(exc)) from None


def screening_config(wildcards, input):
    """params: the effective config of screening point ``wildcards.point`` and its
    overlay (``--config HASH.yaml --config-overlay JSON``, as get_effective_config;
    derived from the input, so not compared between runs)."""
    cfg = screening_points()[wildcards.point]
    overlay = shlex.quote(config_overlay(cfg))
    return f"{effective_config_path(cfg)} --config-overlay {overlay}"


@functools.cache
def screening_plan():
    """The controllers each point runs itself (shcsnake.screening.run_plan): the
    others' runs come from the tree that makes them (equal stage keys)."""
    from shcsnake.screening import run_plan

    return run_plan(screening_points(), REPLICATED_CONTROLLERS)


def screening_stage(stage):
    """params: the stage key of point ``wildcards.point``'s channels, or of each of
    the uneven runs it makes."""

    def get(wildcards):
        cfg = screening_points()[wildcards.point]
        if stage == "channels":
            return stage_key(cfg, "channels")
        mine = screening_plan()[wildcards.point]
        return json.dumps([stage_key(cfg, stage, c) for c in mine])

    return get


def screening_tree(point):
    """The results tree of screening point ``point``."""
    return f"{RESULTS}/{layout.screening_point(point)}"


def screening_controllers(wildcards):
    """params: the controllers point ``wildcards.point`` runs itself."""
    return " ".join(screening_plan()[wildcards.point])


def get_screening_channels(wildcards):
    """The channels point ``wildcards.point`` reads, from the tree that makes them."""
    return tree_path(screening_points()[wildcards.point], layout.CHANNELS)


def get_screening_weights(wildcards):
    """The learned weights (the base tree's: every point reuses the base's learned
    gait), where the point runs a learned controller itself."""
    mine = screening_plan()[wildcards.point]
    return [WEIGHTS_IN] if any(STUDY.learned(c) for c in mine) else []


def get_screening_runs(wildcards):
    """Every file holding a point's uneven runs (each from the tree that makes them)."""
    from shcsnake.screening import run_file

    points = screening_points()
    files = [run_file(points, p, c) for p in points for c in REPLICATED_CONTROLLERS]
    return list(dict.fromkeys(files))


##### the experiments (shcsnake.environments) #####


def get_experiment_stage(wildcards):
    """params: the stage key of the job's experiment and controller (stage_param)."""
    return stage_key(config, wildcards.experiment, wildcards.controller)


def get_experiment_runtime(wildcards):
    """resources: the run-time limit (minutes) of one job of ``wildcards.experiment``."""
    return EXPERIMENTS[wildcards.experiment].runtime


def channels_in(exp):
    """The channels table experiment ``exp`` reads, from the tree that makes it."""
    return result(layout.channels(exp.name))


##### targets #####


def experiment_outputs(exps):
    """What the experiments ``exps`` make: per controller its run table and series,
    for a sharded one each shard's and (in the study) the merged run table, and the
    report of one that has its own."""
    out = []
    for exp in exps:
        out += experiment_runs(exp) + experiment_runs(exp, "series")
        if not exp.sharded:
            continue
        if exp.in_study:
            name = f"merge_{exp.name}_shards"
            out += [
                output_path(name, "runs", controller=c) for c in exp.controllers(config)
            ]
    for exp in exps:
        if exp.reported:
            out += [str(p) for p in outputs(f"report_{exp.name}").values()]
    return out


def get_final_output():
    """Every table and figure of the paper, and every result they are made from.

    Intermediate results are targets too, so that deleting any of them makes the next
    run rebuild it and what depends on it (Snakemake otherwise leaves a missing
    intermediate alone while its dependants are up to date).
    """
    study = [e for e in EXPERIMENTS.values() if e.in_study]
    unsharded = [e for e in study if not e.sharded]
    sharded = [e for e in study if e.sharded]
    channels = [
        output_path(f"generate_{e.channels_stage}", "channels")
        for e in study
        if e.needs_channels
    ]
    learning = list(outputs("learn_weights").values())
    figures = [p for f in FIGURES for p in outputs(f"plot_{f}").values()]
    return (
        [EFFECTIVE_CONFIG, *channels, *learning]
        + experiment_outputs(unsharded + sharded)
        + [RUNS]
        + stats_files()
        + list(outputs("power_analysis").values())
        + list(outputs("make_tables").values())
        + list(outputs("make_energy_table").values())
        + [str(p) for p in figures]
        + [
            output_path("simulate_replicate", "runs", draw=d, controller=c)
            for d in DRAWS[1:]
            for c in REPLICATED_CONTROLLERS
        ]
        + [output_path("summarise_replicate", "claims", draw=d) for d in DRAWS]
        + [REPLICATE_CLAIMS]
        + [str(p) for p in outputs("make_scorecard").values()]
    )
