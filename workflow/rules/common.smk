# Shared logic of the workflow: wildcard constraints, the values that reach the rules
# through params:, the get_* input functions and the list of final targets. Rule files
# contain rules only.
#
# Parsing has no side effects: it writes nothing (the config the jobs read is written
# when the jobs start, see config.smk), changes no environment variable and the DAG
# depends on the config alone, not on the host. So a second snakemake, even a dry run
# with another config, cannot change a run in progress.

import json
import os
import shlex
import sys

import yaml
from snakemake.exceptions import WorkflowError

import shcsnake
import shcsnake.environments
from shcsnake import layout
from shcsnake.animate import VIDEOS
from shcsnake.claim_metrics import CONFIG_READS as CLAIM_CONFIG_READS
from shcsnake.cli.figures import FIGURE_READS, figure_inputs
from shcsnake.config import (
    ConfigError,
    config_hash,
    default_config_path,
    merge_config,
    validate_config,
)
from shcsnake.io import write_text_atomic
from shcsnake.replicates import draw_seed
from shcsnake.readings import (
    DEFAULT_TREE,
    load_readings,
    tree_configs,
    tree_path,
    tree_source,
)
from shcsnake.stages import METRIC_READING_KEYS, fields_key, stage_key

# The schema was checked by validate() in the Snakefile; this adds the cross-field
# checks of shcsnake.config (equal list lengths, v1 > v0, ...), still before any job.
try:
    validate_config(config)
except ConfigError as exc:
    raise WorkflowError(str(exc)) from None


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
# --configfile or --config, in a file named by its hash (written at the start of a run,
# config.smk). Each config has its own file, which never changes. The readings of the
# sensitivity study add theirs to EFFECTIVE_CONFIGS.
EFFECTIVE_CONFIG = effective_config_path(config)
EFFECTIVE_CONFIGS = {EFFECTIVE_CONFIG: config}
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
# rerun param of the scorecard and of a draw's claims, as FIGURE_READS is a figure's.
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


##### the effective config #####


def write_effective_config(path, cfg):
    """Write the merged, validated config ``cfg`` to ``path``.

    Keys in the order of config/config.yaml (Snakemake puts an overlay's keys first).
    """
    default = yaml.safe_load(default_config_path().read_text())
    plain = merge_config(default, json.loads(json.dumps(cfg)))
    text = (
        "# Effective configuration of this run (config/config.yaml merged with any\n"
        "# --configfile/--config), written when a run starts. Do not edit.\n"
        + yaml.safe_dump(plain, sort_keys=False)
    )
    write_text_atomic(path, text)


##### values for params: #####


def get_effective_config(wildcards, input):
    """params: the effective config file, EFFECTIVE_CONFIG.

    A function of the job's input, so Snakemake does not compare it between runs (it
    takes such params as derived from the input): its name is the config's hash, and a
    job reruns for a change of the config values it depends on (its other params), not
    for a change elsewhere in the config.
    """
    return EFFECTIVE_CONFIG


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


def figure(subcategory, label):
    """One figure: its report grouping.

    The files it reads come from shcsnake.cli.figures.FIGURE_INPUTS (figure_files), the
    config fields it reads from FIGURE_READS (its rerun param, figure_reads).
    """
    return {"subcategory": subcategory, "label": label}


def figure_reads(fig):
    """params: the key of the config fields figure ``fig`` reads (FIGURE_READS)."""
    return fields_key(config, FIGURE_READS[fig])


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


FIGURES = {
    "fig04": figure("Uneven channels", "Figure 4"),
    "fig05": figure("Open water", "Figure 5"),
    "fig06": figure("Open water", "Figure 6"),
    "fig07": figure("Open water", "Figure 7"),
    "fig08": figure("Straight channels", "Figure 8"),
    "fig09": figure("Straight channels", "Figure 9"),
    "fig10": figure("Uneven channels", "Figure 10"),
    "figS1": figure("Supplementary", "Figure S1"),
    "figS2": figure("Supplementary", "Figure S2"),
    "figS3": figure("Supplementary", "Figure S3"),
    "figR1": figure("Uneven channels", "Figure R1"),
    "figE1": figure("Energy accounts", "Figure E1"),
}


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
        [CHANNELS, ITERATIONS, WEIGHTS]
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
