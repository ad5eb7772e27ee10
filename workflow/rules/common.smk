# Shared logic of the workflow: wildcard constraints, the effective config, the values
# that reach the rules through params:, the get_* input functions and the list of final
# targets. Rule files contain rules only.

import json
import os
import shutil
import sys
from pathlib import Path

import yaml
from snakemake.exceptions import WorkflowError

import shcsnake
from shcsnake.config import ConfigError, config_hash, validate_config

# The schema was checked by validate() in the Snakefile; this adds the cross-field
# checks of shcsnake.config (equal list lengths, v1 > v0, ...), still before any job.
try:
    validate_config(config)
except ConfigError as exc:
    raise WorkflowError(str(exc)) from None


# Rules call the shcsnake CLI through shell:. Put the interpreter's bin directory first
# on PATH so `.venv/bin/snakemake ...` works without activating the environment.
envvars:
    "PATH",


_PATH = os.environ["PATH"]
os.environ["PATH"] = os.pathsep.join([os.path.dirname(sys.executable), _PATH])


##### constants #####

VERSION = shcsnake.__version__
CONFIG_HASH = config_hash(config)

# Every rule that calls the shcsnake CLI gets this file as --config, so that a
# --configfile or --config given to snakemake reaches the commands too.
EFFECTIVE_CONFIG = "results/config.effective.yaml"
ENV = "../envs/shcsnake.yaml"

RUNS = "results/runs.parquet"
CHANNELS = "results/channels/uneven.parquet"
ITERATIONS = "results/learning/iterations.parquet"
WEIGHTS_FILE = config["learning"]["weights_file"]

# Sections of the config that change any simulation (the model and its controllers).
PHYSICS_SECTIONS = (
    "robot",
    "fluid",
    "motor",
    "sim",
    "serpenoid",
    "shc",
    "contact",
    "controllers",
    "metrics",
)
PHYSICS_HASH = config_hash({name: config[name] for name in PHYSICS_SECTIONS})
CHANNEL_KEYS = (
    "lead_in_length",
    "lead_in_width",
    "dx",
    "sigma",
    "width_min",
    "width_max",
    "length",
)

STATS_METRICS = ("v_avg", "cot")
STATS_FILES = ("kruskal", "dunn", "bca")
STATS_QUERY = "experiment == 'uneven' and status == 'ok'"
TABLES = ("table4", "table5")
TABLE_FORMATS = ("csv", "md", "tex")

OPEN_WATER_CONTROLLERS = config["open_water"]["controllers"]
STRAIGHT_CONTROLLERS = config["straight"]["controllers"]
UNEVEN_CONTROLLERS = config["uneven"]["controllers"]
UNEVEN_SHARDS = list(range(config["uneven"]["shards"]))


# Supplementary videos: MP4 through ffmpeg when it is installed, GIF otherwise.
VIDEOS = ("open_water", "channel", "uneven")
VIDEO_EXT = "mp4" if shutil.which("ffmpeg") else "gif"


wildcard_constraints:
    video="|".join(VIDEOS),
    controller="|".join(shcsnake.ALL_CONTROLLERS),
    shard=r"\d+",
    metric="|".join(STATS_METRICS),


##### the effective config #####


def write_effective_config(path=EFFECTIVE_CONFIG):
    """Write the merged, validated config to ``path``, unless it already holds it.

    Rewriting only on change keeps the file's timestamp stable; the rules take it as an
    ancient() input, so what decides a rerun is the params: of each rule (the config
    sections that rule depends on), not the file's mtime.
    """
    plain = json.loads(json.dumps(config))
    text = (
        "# Effective configuration of this run (config/config.yaml merged with any\n"
        "# --configfile/--config), written by the Snakefile. Do not edit.\n"
        + yaml.safe_dump(plain, sort_keys=False)
    )
    target = Path(path)
    if target.exists() and target.read_text() == text:
        return
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, target)


write_effective_config()


##### values for params: #####


def section_json(name, drop=("controllers",)):
    """A config section as canonical JSON, without the keys in ``drop``."""
    items = {k: v for k, v in config[name].items() if k not in drop}
    return json.dumps(items, sort_keys=True)


def channel_geometry():
    """The uneven-channel generator's parameters as canonical JSON."""
    return json.dumps({k: config["uneven"][k] for k in CHANNEL_KEYS}, sort_keys=True)


##### input functions #####


def is_learned(controller):
    """True for the controllers that use the learned SHC weights."""
    return config["controllers"][controller].get("weights") == "learned"


def get_weights(wildcards):
    """The learned-weights file, for learned controllers only."""
    return [WEIGHTS_FILE] if is_learned(wildcards.controller) else []


def get_weights_arg(wildcards, input):
    """``--weights FILE`` for learned controllers, nothing for the others."""
    return f"--weights {input.weights}" if input.weights else ""


def get_uneven_shards(wildcards):
    """The shard tables of one controller in the uneven channels."""
    return expand(
        "results/uneven/{controller}/shard{shard}.parquet",
        controller=wildcards.controller,
        shard=UNEVEN_SHARDS,
    )


def open_water_series():
    return expand(
        "results/open_water/{controller}_series.parquet",
        controller=OPEN_WATER_CONTROLLERS,
    )


def straight_series():
    return expand(
        "results/straight/{controller}_series.parquet",
        controller=STRAIGHT_CONTROLLERS,
    )


def uneven_series():
    return expand(
        "results/uneven/{controller}/shard{shard}_series.parquet",
        controller=UNEVEN_CONTROLLERS,
        shard=UNEVEN_SHARDS,
    )


def get_run_tables():
    """Every per-controller run table that goes into results/runs.parquet."""
    return (
        expand("results/open_water/{c}.parquet", c=OPEN_WATER_CONTROLLERS)
        + expand("results/straight/{c}.parquet", c=STRAIGHT_CONTROLLERS)
        + expand("results/uneven/{c}.parquet", c=UNEVEN_CONTROLLERS)
    )


def stats_files(metrics=STATS_METRICS, names=STATS_FILES):
    return expand("results/stats/{metric}/{name}.csv", metric=metrics, name=names)


##### figures #####


def figure(subcategory, label, params=None, **input):
    """One figure: its report grouping, extra params and its input files.

    Every figure also reads results/config.effective.yaml (shcsnake figures picks it
    up from --results); the config values a figure depends on go into ``params``.
    """
    return {
        "subcategory": subcategory,
        "label": label,
        "params": params or {},
        "input": {"config": ancient(EFFECTIVE_CONFIG), **input},
    }


STATS_PARAMS = {
    "seed": config["seed"],
    "n_resamples": config["stats"]["n_resamples"],
    "confidence": config["stats"]["confidence"],
}

# What each figure draws on (the inputs table of shcsnake.cli.figures).
FIGURES = {
    "fig04": figure("Uneven channels", "Figure 4", channels=CHANNELS),
    "fig05": figure("Open water", "Figure 5", series=open_water_series()),
    "fig06": figure(
        "Open water",
        "Figure 6",
        params={"shc": section_json("shc")},
        runs=RUNS,
        series=open_water_series(),
        weights=WEIGHTS_FILE,
    ),
    "fig07": figure(
        "Open water",
        "Figure 7",
        params={"shc": section_json("shc")},
        weights=WEIGHTS_FILE,
    ),
    "fig08": figure(
        "Straight channels",
        "Figure 8",
        params={"width": config["straight"].get("series_width")},
        series=straight_series(),
    ),
    "fig09": figure("Straight channels", "Figure 9", runs=RUNS),
    "fig10": figure(
        "Uneven channels",
        "Figure 10",
        runs=RUNS,
        channels=CHANNELS,
        series=uneven_series(),
        bca=stats_files(names=("bca",)),
    ),
    "figS1": figure("Supplementary", "Figure S1", iterations=ITERATIONS),
    "figS2": figure(
        "Supplementary",
        "Figure S2",
        params=STATS_PARAMS,
        runs=RUNS,
        bca=stats_files(metrics=("cot",), names=("bca",)),
    ),
    "figS3": figure(
        "Supplementary",
        "Figure S3",
        params=STATS_PARAMS,
        runs=RUNS,
        bca=stats_files(metrics=("v_avg",), names=("bca",)),
    ),
}


##### targets #####


def get_final_output():
    """Every table and figure of the paper, and every result they are made from.

    Intermediate results are targets too, so that deleting any of them makes the next
    run rebuild it and what depends on it (Snakemake otherwise leaves a missing
    intermediate alone while its dependants are up to date).
    """
    return (
        [CHANNELS, ITERATIONS, "results/learning/weights.json"]
        + expand(
            "results/{stage}/{controller}{suffix}.parquet",
            stage="open_water",
            controller=OPEN_WATER_CONTROLLERS,
            suffix=("", "_series"),
        )
        + expand(
            "results/{stage}/{controller}{suffix}.parquet",
            stage="straight",
            controller=STRAIGHT_CONTROLLERS,
            suffix=("", "_series"),
        )
        + expand(
            "results/uneven/{controller}/shard{shard}{suffix}.parquet",
            controller=UNEVEN_CONTROLLERS,
            shard=UNEVEN_SHARDS,
            suffix=("", "_series"),
        )
        + expand("results/uneven/{controller}.parquet", controller=UNEVEN_CONTROLLERS)
        + [RUNS]
        + stats_files()
        + ["results/stats/power.csv"]
        + expand("results/tables/{t}.{ext}", t=TABLES, ext=TABLE_FORMATS)
        + expand("results/figures/{fig}.{ext}", fig=FIGURES, ext=("png", "pdf"))
        + ["results/fidelity.md", "results/fidelity.csv"]
    )
