"""The field-level stage key (shcsnake.stages): each stage's declared reads are what
its code reads, and a change of any config field changes exactly the keys of the
stages that read it (issue 21).

What a stage reads is measured, not restated: each stage's code runs (at a tiny scale)
on a config that records every field it is asked for.
"""

from __future__ import annotations

import copy
import re
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
import yaml

from shcsnake import environments, stages
from shcsnake.bend_channels import generate_table
from shcsnake.channels import generate_uneven_channels
from shcsnake.config import load_config, validate_config
from shcsnake.figures.registry import FIGURES

REPO = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())

#: Fields a stage's rule passes on its command line rather than through --config.
RULE_ARGUMENTS = {"uneven": ("uneven.shards",), "bends": ("bends.shards",)}
#: The contact fields a run without walls packs (``sim._pack_many`` validates every
#: run's contact record) but never uses: no wall, no contact force.
#: TestWithoutWalls checks that open-water outputs do not change with them.
WALL_ONLY = tuple(
    f"contact.{k}"
    for k in ("k_wall", "c_wall", "mu_s", "mu_k", "v0", "v1", "dx_segment",
              "force_factor", "stiction")
)  # fmt: skip

_READ: set[str] = set()


class _Recording(dict):
    """A config section that records the path of every field read from it."""

    def __init__(self, path: str, items: dict[str, Any]):
        super().__init__(items)
        self.path = path

    def _note(self, key: Any) -> None:
        _READ.add(f"{self.path}{key}")

    def __getitem__(self, key: Any) -> Any:
        self._note(key)
        return super().__getitem__(key)

    def get(self, key: Any, default: Any = None) -> Any:
        if key in self:
            self._note(key)
        return super().get(key, default)


def _recording(node: Any, path: str = "") -> Any:
    if isinstance(node, dict):
        return _Recording(
            path, {k: _recording(v, f"{path}{k}.") for k, v in node.items()}
        )
    return node


def _leaves(node: Any, prefix: str = "") -> list[str]:
    if isinstance(node, dict):
        return [p for k, v in node.items() for p in _leaves(v, f"{prefix}{k}.")]
    return [prefix[:-1]]


LEAVES = _leaves(CONFIG)


def _tiny() -> dict[str, Any]:
    """The paper's config at a scale where every stage runs in a fraction of a second
    and takes its every branch (the robot starts inside the uneven section)."""
    cfg = load_config()
    for exp in ("open_water", "straight", "uneven", "bends"):
        cfg[exp]["duration"] = 0.05
    cfg["straight"].update(width_min=0.30, width_max=0.30)
    cfg["uneven"].update(n_channels=1, lead_in_length=0.05, length=2.0)
    cfg["learning"].update(duration=0.02, max_iterations=1)
    cfg["bends"].update(n_s=1, n_t=1, lead_in_length=0.05)
    return cfg


def _run(stage: str, controller: str | None, tmp: Path) -> set[str]:
    """The config fields the code of ``stage`` (for ``controller``) reads."""
    from shcsnake.control.shc import lu_lambda
    from shcsnake.experiments import run_experiment
    from shcsnake.learn import learn

    cfg = _tiny()
    weights = None
    if controller and cfg["controllers"][controller].get("weights") == "learned":
        weights = lu_lambda(cfg)  # the learned weights come in as a rule input
    table = generate_uneven_channels(1, cfg["seed"], cfg["uneven"])
    rec = _recording(cfg)
    _READ.clear()
    if stage == "channels":
        generate_uneven_channels(
            rec["uneven"]["n_channels"], rec["seed"], rec["uneven"]
        )
    elif stage == "bends_channels":
        generate_table(rec["seed"], rec["bends"])
    elif stage == "bends":
        table = generate_table(cfg["seed"], cfg["bends"])
        run_experiment(rec, "bends", controller, channels=table, weights=weights,
                       progress=False)  # fmt: skip
    elif stage == "learning":
        # SimulatorCost keeps a deep copy of dict(cfg): record the copy's reads too
        import shcsnake.learn as L

        def deepcopy(x: Any) -> Any:
            return _recording(copy.deepcopy(x)) if type(x) is dict else copy.deepcopy(x)

        with pytest.MonkeyPatch.context() as m:
            m.setattr(L, "copy", SimpleNamespace(deepcopy=deepcopy))
            learn(rec, out_dir=tmp / "learning", progress=False)
    else:
        experiment = "uneven" if stage == "replicate" else stage
        channels = table if experiment == "uneven" else None
        run_experiment(rec, experiment, controller, channels=channels,
                       weights=weights, progress=False)  # fmt: skip
    read = set(_READ) | set(RULE_ARGUMENTS.get(stage, ()))
    if stage in ("open_water", "learning"):
        read -= set(WALL_ONLY)
    # each run row's v_avg and COTs are evaluated again under the config's metric
    # readings from the integrals the row keeps (shcsnake aggregate); the learning's
    # costs do not change with them (TestMetricReadings)
    read -= {f"metrics.{k}" for k in stages.METRIC_READING_KEYS}
    return read & set(LEAVES)


def _units(cfg: dict[str, Any]) -> list[tuple[str, str | None]]:
    sim = [(s, c) for s in stages.simulated() for c in cfg["controllers"]]
    return [("channels", None), ("learning", None), ("bends_channels", None), *sim]


@pytest.fixture(scope="module")
def measured(tmp_path_factory) -> dict[tuple[str, str | None], set[str]]:
    """What each (stage, controller) reads, measured by running its code."""
    tmp = tmp_path_factory.mktemp("stages")
    return {u: _run(*u, tmp) for u in _units(CONFIG)}


def _declared(stage: str, controller: str | None) -> set[str]:
    """The leaves of config/config.yaml under the fields ``stage`` declares."""
    fields = stages.reads(CONFIG, stage, controller)
    return {leaf for f, v in fields.items() for leaf in _leaves(v, f"{f}.")}


def _depends(measured, unit) -> set[str]:
    """What a unit's outputs depend on: its reads and those of the units it reads."""
    out = set(measured[unit])
    for s in stages.upstream(CONFIG, *unit):
        out |= _depends(measured, (s, None))
    return out


def _other(leaf: str, value: Any) -> Any:
    """Another valid value of ``leaf`` (``value`` in config/config.yaml)."""
    choices = {
        "contact.force_factor": 0.01,
        "contact.stiction": "explicit",
        "fluid.added_mass_form": "kelasidi",
        "metrics.v_avg_divisor": "t_max",
        "metrics.cot_distance": "displacement",
        "metrics.window": "whole_run",
        "learning.cot_norm": "scalar",
        "uneven.width_min_rule": "euclidean",
        "learning.controller": "shc_lu",
        "straight.width_step": 0.05,  # series_width stays on the grid of widths
        "stats.confidence": 0.9,
        "stats.power_target": 0.9,
        "screening.levels": 6,  # even, as Morris' grid needs
        "screening.conf_level": 0.9,
    }
    if leaf in choices:
        return choices[leaf]
    if leaf == "screening.parameters":
        return value[1:]  # one screened key fewer
    if leaf.startswith("controllers.") and leaf.endswith(".id"):
        return value + 100  # another id no other controller has
    if leaf.endswith(".family"):
        return "shc" if value == "serpenoid" else "serpenoid"
    if leaf.endswith(".weights"):
        return "anguilliform" if value != "anguilliform" else "lateral_undulation"
    if leaf.endswith(".tactile") and value == "joint":
        return True  # per joint -> the paper's global z_T
    if isinstance(value, bool):
        return not value
    if isinstance(value, int | float):
        return value + 1 if isinstance(value, int) else (value * 1.1 or 0.1)
    if isinstance(value, list) and leaf.endswith(".controllers"):
        return value[1:]  # one controller fewer
    if isinstance(value, list):
        return [_other(leaf, value[0]), *value[1:]]
    return f"{value}_other"


def _perturbed(leaf: str) -> dict[str, Any]:
    cfg = copy.deepcopy(CONFIG)
    *parents, last = leaf.split(".")
    node = cfg
    for p in parents:
        node = node[p]
    node[last] = _other(leaf, node[last])
    return cfg


#: The one field with no other valid value: learning.controller must be an SHC one.
NO_OTHER_VALUE = {"controllers.shc_lu_T.family"}


def test_every_perturbation_is_a_valid_config():
    for leaf in set(LEAVES) - NO_OTHER_VALUE:
        validate_config(_perturbed(leaf))


def _key_mismatches(measured) -> list[str]:
    """Every (field, stage, controller) whose key change disagrees with the reads."""
    base = {u: stages.stage_key(CONFIG, *u) for u in measured}
    out = []
    for leaf in LEAVES:
        cfg = _perturbed(leaf)
        for unit in measured:
            changed = stages.stage_key(cfg, *unit) != base[unit]
            if changed != (leaf in _depends(measured, unit)):
                out.append(f"{leaf} {'changes' if changed else 'keeps'} {unit}")
    return out


class TestDeclaredReads:
    def test_every_stage_declares_exactly_what_its_code_reads(self, measured):
        for unit, read in measured.items():
            declared = _declared(*unit)
            assert declared == read, (
                unit,
                f"read, not declared: {sorted(read - declared)}",
                f"declared, not read: {sorted(declared - read)}",
            )

    def test_the_measurement_sees_the_reads(self, measured):
        # the recording config does see the fields of each part of the model
        ow = measured[("open_water", "shc_lu")]
        assert {"robot.e1", "fluid.C_f", "shc.x0", "contact.substeps"} <= ow
        assert not any(leaf.startswith("serpenoid.") for leaf in ow)
        assert "contact.k_wall" in measured[("straight", "serpenoid")]


class TestStageKey:
    def test_every_field_changes_exactly_the_stages_that_read_it(self, measured):
        assert _key_mismatches(measured) == []

    def test_substeps_reruns_open_water_and_learning(self):
        cfg = _perturbed("contact.substeps")
        for unit in (("open_water", "serpenoid"), ("learning", None)):
            assert stages.stage_key(cfg, *unit) != stages.stage_key(CONFIG, *unit)

    def test_dx_segment_reruns_neither_open_water_nor_learning(self):
        cfg = _perturbed("contact.dx_segment")
        for c in CONFIG["open_water"]["controllers"]:
            key = stages.stage_key(cfg, "open_water", c)
            assert key == stages.stage_key(CONFIG, "open_water", c)
        assert stages.stage_key(cfg, "learning") == stages.stage_key(CONFIG, "learning")
        assert stages.stage_key(cfg, "straight", "serpenoid") != stages.stage_key(
            CONFIG, "straight", "serpenoid"
        )

    def test_too_narrow_reads_are_caught(self, measured, monkeypatch):
        # mutation: open water forgets contact.substeps (the sensitivity study's bug)
        narrow = tuple(f for f in stages._SIMULATION if f != "contact.substeps")
        monkeypatch.setattr(stages, "_SIMULATION", narrow)
        assert "contact.substeps keeps ('open_water', 'serpenoid')" in _key_mismatches(
            measured
        )

    def test_too_wide_reads_are_caught(self, measured, monkeypatch):
        # mutation: the old PHYSICS_HASH, every contact field for open water
        open_water = environments.experiment("open_water")
        monkeypatch.setattr(open_water, "reads", (*open_water.reads, "contact"))
        assert "contact.dx_segment changes ('open_water', 'serpenoid')" in (
            _key_mismatches(measured)
        )

    def test_learned_controllers_follow_the_learning(self):
        cfg = _perturbed("learning.fd_step")
        for c, spec in CONFIG["controllers"].items():
            changed = stages.stage_key(cfg, "uneven", c) != stages.stage_key(
                CONFIG, "uneven", c
            )
            assert changed == (spec.get("weights") == "learned"), c

    def test_unknown_stage_and_missing_controller_are_errors(self):
        with pytest.raises(ValueError, match="unknown stage"):
            stages.stage_key(CONFIG, "tables")
        with pytest.raises(ValueError, match="needs a controller"):
            stages.stage_key(CONFIG, "straight")

    def test_keys_differ_between_controllers(self):
        keys = {stages.stage_key(CONFIG, "straight", c) for c in CONFIG["controllers"]}
        assert len(keys) == len(CONFIG["controllers"])
        assert np.unique(list(keys)).size == len(keys)


class TestWithoutWalls:
    def test_open_water_outputs_do_not_depend_on_the_wall_only_fields(self):
        from shcsnake.experiments import run_experiment

        def outputs(cfg):
            runs, series = run_experiment(
                cfg, "open_water", "serpenoid_T", progress=False
            )
            return runs.drop(columns="config_hash"), series

        base = _tiny()
        runs0, series0 = outputs(base)
        for leaf in WALL_ONLY:
            cfg = copy.deepcopy(base)
            key = leaf.split(".")[1]
            cfg["contact"][key] = _other(leaf, cfg["contact"][key])
            runs, series = outputs(cfg)
            assert runs.equals(runs0) and series.equals(series0), leaf

    def test_but_substeps_changes_them(self):
        from shcsnake.experiments import run_experiment

        base = _tiny()
        cfg = copy.deepcopy(base)
        cfg["contact"]["substeps"] = 2
        a = run_experiment(base, "open_water", "serpenoid", progress=False)[1]
        b = run_experiment(cfg, "open_water", "serpenoid", progress=False)[1]
        assert not a.equals(b)


class TestMetricReadings:
    def test_the_learnings_costs_do_not_depend_on_the_metric_readings(self):
        from shcsnake.control.shc import lu_lambda
        from shcsnake.learn import SimulatorCost

        base = _tiny()
        base["learning"]["duration"] = 4.0  # long enough for a defined COT
        lam = lu_lambda(base)
        for norm in ("joint_l2", "scalar"):
            base["learning"]["cot_norm"] = norm
            costs = set()
            for divisor in ("elapsed", "t_max"):
                for distance in ("position", "displacement"):
                    cfg = copy.deepcopy(base)
                    cfg["metrics"].update(v_avg_divisor=divisor, cot_distance=distance)
                    costs.add(SimulatorCost(cfg)(lam))
            assert len(costs) == 1, (norm, costs)
            assert all(np.isfinite(c) for c in costs.pop())

    def test_but_they_do_depend_on_the_run_start(self):
        # the same readings do differ where t_start > 0 (the uneven channels)
        from shcsnake.metrics import Integrals, eq19

        ig = Integrals(*[1.0] * 7)._replace(t_first=1.0, t_end=3.0, x_end=2.0)
        assert eq19(ig, "elapsed") != eq19(ig, "t_max")


def test_the_resume_check_covers_every_field_the_learning_reads():
    from shcsnake.learn import learning_hash

    lam = np.ones((5, 4))
    stop = {"learning.max_iterations", "learning.tolerance"}
    base = learning_hash(CONFIG, lam)
    for leaf in _declared("learning", None) - stop:
        assert learning_hash(_perturbed(leaf), lam) != base, leaf
    for leaf in stop:
        assert learning_hash(_perturbed(leaf), lam) == base, leaf


# ------------------------------------------- figures and claims: their own reads


def _covers(declared: tuple[str, ...], leaf: str) -> bool:
    return any(leaf == f or leaf.startswith(f"{f}.") for f in declared)


def _mismatch(declared: tuple[str, ...], read: set[str]) -> list[str]:
    """Reads no declared field covers, and declared fields nothing read is under."""
    missing = sorted(r for r in read if not _covers(declared, r))
    unused = [f for f in declared if not any(_covers((f,), r) for r in read)]
    return [f"reads {r}, undeclared" for r in missing] + [
        f"declares {f}, never read" for f in unused
    ]


def _figure_reads(fig: str, monkeypatch) -> set[str]:
    """The config fields figure FIG's ``draw`` (shcsnake.figures.registry) reads: its
    files and its plot function stubbed, what is left reading the config is the
    figure's own code."""
    import importlib

    import pandas as pd

    import shcsnake.figures.registry as F
    from shcsnake.control.shc import lu_lambda

    cfg = _tiny()
    frame = pd.DataFrame({"experiment": ["uneven"], "status": ["ok"]})
    for name in ("_parquet", "_concat", "_csv", "_optional_csv"):
        monkeypatch.setattr(F, name, lambda *a, **k: frame)
    monkeypatch.setattr(F, "_learned_lambda", lambda path: lu_lambda(cfg))
    for mod in FIGURES:  # each figure's module is named by it
        module = importlib.import_module(f"shcsnake.figures.{mod}")
        for attr in dir(module):
            if attr.startswith("plot_") or attr == "convergence_by_group":
                monkeypatch.setattr(module, attr, lambda *a, **k: None)
    rec = _recording(cfg)
    files = {role: [Path("x")] for role in F.FIGURES[fig].inputs}
    _READ.clear()
    F.FIGURES[fig].draw(rec, files)
    return set(_READ) & set(LEAVES)


class TestFigureAndClaimReads:
    """A figure, the scorecard and a draw's claims rerun for their inputs' bytes and
    the config fields they read (their declared reads, stages.fields_key), not for
    every model edit (the PHYSICS_HASH they had, issue 21)."""

    @pytest.mark.parametrize("fig", list(FIGURES))
    def test_each_figure_declares_exactly_what_it_reads(self, fig, monkeypatch):
        assert _mismatch(FIGURES[fig].reads, _figure_reads(fig, monkeypatch)) == []

    def test_a_figure_reading_less_is_caught(self, monkeypatch):
        narrow = tuple(f for f in FIGURES["fig08"].reads if f != "robot")
        assert "reads robot.e1, undeclared" in _mismatch(
            narrow, _figure_reads("fig08", monkeypatch)
        )

    def test_the_claims_declare_what_they_read(self, tmp_path):
        from test_scorecard import _write_all

        from shcsnake.claim_metrics import CONFIG_READS, Inputs
        from shcsnake.scorecard import scorecard

        _write_all(tmp_path)
        rec = _recording(load_config())
        _READ.clear()
        card = scorecard(Inputs(tmp_path, cfg=rec))
        assert not card["note"].str.startswith("error").any()
        read = set(_READ) & set(LEAVES)
        assert [m for m in _mismatch(CONFIG_READS, read) if "undeclared" in m] == []
        assert {"robot.half_length", "shc.lambda"} <= read

    def test_a_model_edit_no_figure_reads_keeps_their_keys(self):
        from shcsnake.claim_metrics import CONFIG_READS

        for leaf in ("contact.dx_segment", "fluid.c_t", "motor.kp", "learning.fd_step"):
            if leaf not in LEAVES:
                continue
            cfg = _perturbed(leaf)
            for fields in (*(f.reads for f in FIGURES.values()), CONFIG_READS):
                assert stages.fields_key(cfg, fields) == stages.fields_key(
                    CONFIG, fields
                ), (leaf, fields)
        cfg = _perturbed("straight.series_width")
        assert stages.fields_key(cfg, FIGURES["fig08"].reads) != stages.fields_key(
            CONFIG, FIGURES["fig08"].reads
        )


# ----------------------------------- the consumers: every job's reads, declared


def _consumer_runs() -> Any:
    """Run rows of every experiment, with the integrals apply_readings reads."""
    import pandas as pd
    from test_scorecard import _open_water_rows, _straight_rows, _uneven_rows

    from shcsnake.metrics import INTEGRAL_COLUMNS

    runs = pd.DataFrame(_open_water_rows() + _straight_rows() + _uneven_rows())
    integrals = {c: 1.0 + k for k, c in enumerate(INTEGRAL_COLUMNS)}
    return runs.assign(config_hash="x", version="0", **integrals)


def _measured_consumer(consumer: str, tmp: Path) -> set[str]:
    """The config fields the code of ``consumer`` reads (its files stubbed)."""
    import pandas as pd

    from shcsnake import controllers
    from shcsnake.aggregate import aggregate_frames
    from shcsnake.environments.bends import BENDS
    from shcsnake.experiment_report import write_report
    from shcsnake.stats import power_analysis

    cfg = load_config()
    cfg["stats"]["n_resamples"] = 50
    rec = _recording(cfg)
    runs = _consumer_runs()
    bends = pd.DataFrame({
        "controller": [c for c in cfg["bends"]["controllers"] for _ in range(4)],
        "status": "ok", "v_avg": np.linspace(0.01, 0.1, 20), "cot": 2.0,
        "progress": "continual", "channel_type": ["S", "T"] * 10, "exit": "none",
        "t_exit": np.nan,
    })  # fmt: skip
    _READ.clear()
    if consumer == "aggregate":
        aggregate_frames([runs], tmp / "runs.parquet", rec)
    elif consumer == "merge":  # shcsnake experiment NAME merge: the order
        controllers(rec)
    elif consumer == "power":
        power_analysis(rec)
    elif consumer == "report":
        write_report(BENDS, rec, bends, pd.DataFrame(), None, tmp / "bends")
    return set(_READ) & set(LEAVES)


class TestConsumerReads:
    """Every job that reads the config beyond its files declares its reads
    (stages.CONSUMERS): the one rerun mechanism, measured as the stages' are."""

    @pytest.mark.parametrize("consumer", ["aggregate", "merge", "power", "report"])
    def test_each_consumer_declares_exactly_what_it_reads(self, consumer, tmp_path):
        fields = {"section": "bends"} if consumer == "report" else {}
        declared = stages.consumer_reads(consumer, **fields)
        read = _measured_consumer(consumer, tmp_path)
        assert _mismatch(declared, _starred(read)) == []

    def test_the_claims_consumers_declare_what_they_read(self, tmp_path):
        """The scorecard and a draw's claims: their declared reads and the claims'
        (claim_metrics.CONFIG_READS) cover every field they read (the claims' data
        here does not take every branch: no unused-field check)."""
        import pandas as pd
        from test_scorecard import _write_all

        from shcsnake.channels import generate_uneven_channels
        from shcsnake.claim_metrics import CONFIG_READS, Inputs
        from shcsnake.replicates import CLAIM_COLUMNS, judge, summarise_draw
        from shcsnake.scorecard import scorecard
        from shcsnake.study import Study

        cfg = load_config()
        cfg["stats"]["n_resamples"] = 50
        _write_all(tmp_path)
        rec = _recording(cfg)
        _READ.clear()
        card = scorecard(Inputs(tmp_path, cfg=rec)).assign(reads_draw=False)
        judge(card, pd.DataFrame(columns=CLAIM_COLUMNS), study=Study.from_config(rec))
        read = set(_READ) & set(LEAVES)
        declared = (*stages.consumer_reads("scorecard"), *CONFIG_READS)
        assert [m for m in _mismatch(declared, read) if "undeclared" in m] == []
        runs = _consumer_runs()
        channels = generate_uneven_channels(2, cfg["seed"], cfg["uneven"])
        rec = _recording(cfg)
        _READ.clear()
        uneven = [runs[runs["experiment"] == "uneven"]]
        summarise_draw(rec, 1, runs, uneven, channels, np.ones((5, 4)))
        read = _starred(set(_READ) & set(LEAVES))
        declared = (*stages.consumer_reads("replicate_summary"), *CONFIG_READS)
        assert [m for m in _mismatch(declared, read) if "undeclared" in m] == []
        assert {"stats.n_resamples", "sim.gravity", "controllers.*.id"} <= read

    def test_a_consumer_reading_less_is_caught(self, tmp_path):
        narrow = tuple(f for f in stages.consumer_reads("power") if "target" not in f)
        read = _measured_consumer("power", tmp_path)
        assert "reads stats.power_target, undeclared" in _mismatch(narrow, read)

    def test_the_rules_rerun_params_are_the_declared_reads(self):
        cfg = _perturbed("controllers.shc_lu.id")
        key = stages.fields_key(cfg, stages.consumer_reads("aggregate"))
        assert key != stages.fields_key(CONFIG, stages.consumer_reads("aggregate"))
        cfg = _perturbed("controllers.shc_lu.tactile")  # no order moves
        assert stages.fields_key(cfg, stages.consumer_reads("merge")) == (
            stages.fields_key(CONFIG, stages.consumer_reads("merge"))
        )


def _starred(read: set[str]) -> set[str]:
    """``controllers.<name>.id`` reads as the declared ``controllers.*.id``."""
    return {re.sub(r"^controllers\.[^.]+\.id$", "controllers.*.id", r) for r in read}
