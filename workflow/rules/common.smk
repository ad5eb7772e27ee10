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
from shcsnake.stages import METRIC_READING_KEYS, fields_key, stage_key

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
RESULTS = TREE.get("results", "results")
LOGS = os.path.normpath(os.path.join("logs", os.path.relpath(RESULTS, "results")))


def source(stage, controller=None):
    """The results tree that makes ``stage``'s outputs (of ``controller``) for this one."""
    return tree_source(config, stage, controller)


def result(rel):
    """Path of the results file ``rel`` (relative to a tree) in the tree that makes it."""
    return tree_path(config, rel)


def effective_config_path(cfg):
    """Where ``cfg``'s effective config is written: named by its hash, never changed."""
    return f"results/config/{config_hash(cfg)}.yaml"


CONFIG_HASH = config_hash(config)

# The config the shcsnake commands get as --config: config/config.yaml merged with any
# --configfile or --config, in a file named by its hash (rule effective_config,
# config.smk). Each config has its own file, which never changes. The commands also
# get CONFIG_OVERLAY (--config-overlay), the config's differences from the packaged
# one, and write the file from it when it is missing (get_effective_config).
EFFECTIVE_CONFIG = effective_config_path(config)
CONFIG_OVERLAY = config_overlay(config)
ENV = "../envs/shcsnake.yaml"

# Output paths (shcsnake.layout): what this tree's rules write, and what its jobs read
# from the tree that makes it (result()).
RUNS = f"{RESULTS}/{layout.RUNS}"
REPLICATE_CLAIMS = f"{RESULTS}/{layout.REPLICATE_CLAIMS}"
CHANNELS = f"{RESULTS}/{layout.CHANNELS}"  # what generate_channels writes
CHANNELS_IN = result(layout.CHANNELS)  # what the simulations read
ITERATIONS = f"{RESULTS}/{layout.ITERATIONS}"
WEIGHTS = f"{RESULTS}/{layout.WEIGHTS}"  # what learn_weights writes
WEIGHTS_IN = result(layout.WEIGHTS)  # what the learned controllers read

# The config fields the claims read beyond their files (shcsnake.claim_metrics): the
# rerun param of the scorecard and of a draw's claims, as a figure's reads are its own.
# The simulations and the learning rerun by their stage key (stage_param).
CLAIM_READS = fields_key(config, CLAIM_CONFIG_READS)

STATS_METRICS = ("v_avg", "cot")
STATS_FILES = ("kruskal", "dunn", "bca")
STATS_QUERY = shcsnake.VALID_UNEVEN_QUERY
TABLES = ("table4", "table5", "energy")
TABLE_FORMATS = ("csv", "md", "tex")

UNEVEN_CONTROLLERS = config["uneven"]["controllers"]
UNEVEN_SHARDS = list(range(config["uneven"]["shards"]))
# Channel draws (SPEC §11): 0 is the study's own, 1 ... replicates - 1 redraw them.
DRAWS = list(range(config["replicates"]))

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


def metric_readings():
    """params: the readings of Eqs. (19)-(20) (metrics.v_avg_divisor, cot_distance)."""
    m = config["metrics"]
    return json.dumps({k: m.get(k) for k in METRIC_READING_KEYS}, sort_keys=True)


def section_json(name, drop=("controllers",)):
    """A config section as canonical JSON, without the keys in ``drop``."""
    items = {k: v for k, v in config[name].items() if k not in drop}
    return json.dumps(items, sort_keys=True)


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


def is_learned(controller):
    """True for the controllers that use the learned SHC weights."""
    return config["controllers"][controller].get("weights") == "learned"


def get_weights(wildcards):
    """The learned-weights file (of the tree that makes the learning), for learned
    controllers only."""
    return [WEIGHTS_IN] if is_learned(wildcards.controller) else []


def get_weights_arg(wildcards, input):
    """``--weights FILE`` for learned controllers, nothing for the others."""
    return f"--weights {input.weights}" if input.weights else ""


def get_uneven_shards(wildcards):
    """The shard tables of one controller in the uneven channels."""
    c = wildcards.controller
    return [f"{RESULTS}/{layout.shard(c, s)}" for s in UNEVEN_SHARDS]


def get_run_tables():
    """Every per-controller run table that goes into results/runs.parquet: each
    registered experiment's (shcsnake.environments), in registration order."""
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
    """The channels and the uneven run tables of channel draw ``wildcards.draw``.

    Draw 0 is the study's own (the uneven stage's merged tables); the others are
    made by the replicate rules.
    """
    d = int(wildcards.draw)
    uneven = [layout.draw(d, layout.runs("uneven", c)) for c in UNEVEN_CONTROLLERS]
    return {
        "channels": result(layout.draw(d, layout.CHANNELS)),
        "uneven": [result(p) for p in uneven],
    }


def stats_files(metrics=STATS_METRICS, names=STATS_FILES):
    return [f"{RESULTS}/{layout.stats_file(m, n)}" for m in metrics for n in names]


def get_video_stage(wildcards):
    """params: the stage keys of the runs a video simulates (its experiment, each of
    its controllers): a video reruns when its runs would."""
    spec = VIDEOS[wildcards.video]
    keys = [stage_key(config, spec.experiment, c) for c in spec.controllers]
    return json.dumps(keys)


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


##### the sensitivity study #####


def reading_trees(readings):
    """The results tree of the default config (``default``) and of every reading."""
    return {
        DEFAULT_TREE: RESULTS,
        **{n: c["tree"]["results"] for n, c in readings.items()},
    }


def reading_inputs(readings):
    """What the claims matrix reads from each tree: the scorecard and Tables 4-5."""
    files = ("fidelity.csv", "tables/table4.csv", "tables/table5.csv")
    return [f"{t}/{f}" for t in reading_trees(readings).values() for f in files]


##### the screening study (rules/screening.smk) #####

SCREENING = f"{RESULTS}/{layout.SCREENING}"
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

    return run_plan(screening_points(), UNEVEN_CONTROLLERS)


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
    return [WEIGHTS_IN] if any(is_learned(c) for c in mine) else []


def get_screening_runs(wildcards):
    """Every file holding a point's uneven runs (each from the tree that makes them)."""
    from shcsnake.screening import run_file

    points = screening_points()
    files = [run_file(points, p, c) for p in points for c in UNEVEN_CONTROLLERS]
    return list(dict.fromkeys(files))


##### the experiments (shcsnake.environments) #####

# The registered experiments: the generic rule `simulate` (simulate.smk) runs those run
# as one job per controller, the uneven channels have their own sharded rule.
EXPERIMENTS = shcsnake.environments.EXPERIMENTS
UNSHARDED_EXPERIMENTS = [name for name, e in EXPERIMENTS.items() if not e.sharded]


def get_experiment_stage(wildcards):
    """params: the stage key of the job's experiment and controller (stage_param)."""
    return stage_key(config, wildcards.experiment, wildcards.controller)


def get_experiment_runtime(wildcards):
    """resources: the run-time limit (minutes) of one job of ``wildcards.experiment``."""
    return EXPERIMENTS[wildcards.experiment].runtime


##### the S and T channels (issue 22, rules/future.smk) #####

FUTURE = f"{RESULTS}/future"
FUTURE_CONTROLLERS = list(config["future"]["controllers"])
FUTURE_SHARDS = range(config["future"]["shards"])


def get_future_shards(kind):
    """input: every shard's run table (kind "runs") or kept series ("series")."""
    suffix = "" if kind == "runs" else "_series"
    return expand(
        f"{FUTURE}/{{controller}}/shard{{shard}}{suffix}.parquet",
        controller=FUTURE_CONTROLLERS,
        shard=FUTURE_SHARDS,
    )


##### targets #####


def experiment_outputs():
    """What every registered experiment makes: per controller its run table and
    series, for a sharded one each shard's and the merged run table."""
    out = []
    study = {name: exp for name, exp in EXPERIMENTS.items() if exp.in_study}
    for name, exp in study.items():
        for c in exp.controllers(config):
            if exp.sharded:
                shards = range(config[exp.config_section]["shards"])
                out += [
                    f"{RESULTS}/{layout.shard(c, k, s, name)}"
                    for k in shards
                    for s in (False, True)
                ]
            else:
                out += [
                    f"{RESULTS}/{layout.runs(name, c)}",
                    f"{RESULTS}/{layout.series(name, c)}",
                ]
    for name, exp in study.items():
        if exp.sharded:
            out += [
                f"{RESULTS}/{layout.runs(name, c)}" for c in exp.controllers(config)
            ]
    return out


def get_final_output():
    """Every table and figure of the paper, and every result they are made from.

    Intermediate results are targets too, so that deleting any of them makes the next
    run rebuild it and what depends on it (Snakemake otherwise leaves a missing
    intermediate alone while its dependants are up to date).
    """
    return (
        [EFFECTIVE_CONFIG, CHANNELS, ITERATIONS, WEIGHTS]
        + experiment_outputs()
        + [RUNS]
        + stats_files()
        + [f"{RESULTS}/stats/power.csv"]
        + expand(f"{RESULTS}/tables/{{t}}.{{ext}}", t=TABLES, ext=TABLE_FORMATS)
        + expand(f"{RESULTS}/figures/{{fig}}.{{ext}}", fig=FIGURES, ext=("png", "pdf"))
        + expand(
            f"{RESULTS}/replicates/{{draw}}/uneven/{{c}}.parquet",
            draw=DRAWS[1:],
            c=UNEVEN_CONTROLLERS,
        )
        + expand(f"{RESULTS}/replicates/{{draw}}/claims.csv", draw=DRAWS)
        + [REPLICATE_CLAIMS]
        + [f"{RESULTS}/fidelity.md", f"{RESULTS}/fidelity.csv"]
    )
