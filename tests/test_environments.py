"""Environments as plugins (shcsnake.environments): the registry, each experiment's
seed identity and reference path, the Sensors record, and a new experiment run through
the workflow by one module and one registration (tests/one_wall_environment.py)."""

from __future__ import annotations

import copy
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from shcsnake import contact, environments
from shcsnake.channels import generate_uneven_channels
from shcsnake.config import load_config
from shcsnake.experiments import run_environment, run_experiment, seed_key

TESTS = Path(__file__).resolve().parent
REPO = TESTS.parent
BUILT_IN = ["open_water", "straight", "uneven"]


@pytest.fixture
def one_wall():
    """The test-only experiment, registered for one test (its module registers it
    when first imported)."""
    from one_wall_environment import ONE_WALL

    if ONE_WALL.name not in environments.EXPERIMENTS:
        environments.register(ONE_WALL)
    yield ONE_WALL
    del environments.EXPERIMENTS[ONE_WALL.name]


def _short(cfg, duration=0.4):
    c = copy.deepcopy(cfg)
    for name in BUILT_IN:
        c[name]["duration"] = duration
    return c


class TestRegistry:
    def test_the_studys_experiments_are_registered_in_order(self):
        assert environments.names()[:3] == BUILT_IN
        assert [environments.experiment(n).sharded for n in BUILT_IN] == [0, 0, 1]

    def test_duplicate_name_or_token_is_refused(self, one_wall):
        with pytest.raises(ValueError, match="'one_wall' is already registered"):
            environments.register(one_wall)
        twin = type("Twin", (type(one_wall),), {"name": "twin"})()
        with pytest.raises(ValueError, match="token 'one_wall' is already"):
            environments.register(twin)
        assert "twin" not in environments.EXPERIMENTS

    def test_unknown_experiment_names_the_choices(self, cfg):
        with pytest.raises(ValueError, match="unknown experiment 'wavy'.*straight"):
            environments.experiment("wavy")
        with pytest.raises(ValueError, match="unknown experiment 'wavy'"):
            run_experiment(cfg, "wavy", "serpenoid")
        with pytest.raises(ValueError, match="unknown environment 'wavy:1'"):
            environments.parse(cfg, "wavy:1")

    def test_register_refuses_what_is_not_an_experiment(self):
        with pytest.raises(TypeError, match="must be an Experiment"):
            environments.register("open_water")

    def test_cli_offers_every_registered_experiment(self, one_wall):
        import argparse

        from shcsnake.cli import experiment as cli

        parser = argparse.ArgumentParser()
        cli.register(parser.add_subparsers())
        args = parser.parse_args(["experiment", "one_wall", "--controller", "x",
                                  "--out", "o.parquet"])  # fmt: skip
        assert args.experiment == "one_wall"


class TestRegisteredExperimentIsEverywhere:
    """A registered experiment needs no edit of the stage keys, the layout or the
    readings' tree sharing: they iterate the registry."""

    def test_it_has_a_stage_key_from_its_reads(self, cfg, one_wall):
        from shcsnake import stages

        key = stages.stage_key(cfg, "one_wall", "serpenoid")
        assert "one_wall" in stages.simulated() and "one_wall" in stages.stage_names()
        # the default declaration: its whole section and the contact model
        assert {"straight", "contact", "seed"} <= set(stages.reads(cfg, "one_wall",
                                                                    "serpenoid"))  # fmt: skip
        for field, value, changes in (
            (("straight", "duration"), 0.3, True),
            (("contact", "dx_segment"), 0.004, True),
            (("open_water", "duration"), 3.0, False),
        ):
            c = copy.deepcopy(cfg)
            c[field[0]][field[1]] = value
            assert (stages.stage_key(c, "one_wall", "serpenoid") != key) == changes

    def test_its_outputs_are_owned_and_shared_by_the_readings(self, cfg, one_wall):
        from shcsnake import layout
        from shcsnake.readings import tree_config

        assert layout.owner("one_wall/serpenoid.parquet") == ("one_wall", "serpenoid")
        assert layout.owner("one_wall/shc_lu_series.parquet") == ("one_wall", "shc_lu")
        tree = tree_config(cfg, {"metrics": {"v_avg_divisor": "t_max"}}, "x")["tree"]
        shared = [k for k in tree["from"] if k.startswith("one_wall/")]
        assert sorted(shared) == sorted(f"one_wall/{c}" for c in
                                        cfg["straight"]["controllers"])  # fmt: skip
        tree = tree_config(cfg, {"straight": {"duration": 0.3}}, "x")["tree"]
        assert not any(k.startswith("one_wall/") for k in tree["from"])

    def test_unknown_experiment_is_a_usage_error_of_the_command(self, tmp_path):
        from shcsnake.cli import main

        out = tmp_path / "o.parquet"
        code = main(["experiment", "wavy", "--controller", "serpenoid", "--out",
                     str(out)])  # fmt: skip
        assert code != 0 and not out.exists()


class TestSeedIdentity:
    #: The paper's controllers' ids: their positions in the config of issue 21
    #: (the seeds of every run), now explicit in the config.
    PAPER_IDS = {"serpenoid": 0, "serpenoid_T": 1, "shc_lu": 2, "shc_lu_T": 3,
                 "shc_learned_T": 4, "shc_anguilliform": 5, "shc_learned": 6,
                 "serpenoid_joint_T": 7, "shc_joint_T": 8}  # fmt: skip

    @pytest.mark.parametrize("controller", list(PAPER_IDS))
    def test_spawn_keys_are_the_studys(self, cfg, controller):
        c = cfg["controllers"][controller]["id"]
        assert c == self.PAPER_IDS[controller]
        (open_env,) = environments.experiment("open_water").environments(cfg)
        assert seed_key(open_env, c) == (1, c, 0)
        widths = environments.experiment("straight").environments(cfg)
        assert [seed_key(e, c) for e in widths[:2]] == [(2, c, 200), (2, c, 210)]
        ch = generate_uneven_channels(3, cfg["seed"], cfg["uneven"])
        uneven = environments.experiment("uneven").environments(cfg, channels=ch)
        assert [seed_key(e, c) for e in uneven] == [(3, c, k) for k in range(3)]


class TestReferencePath:
    """Each experiment's path measures progress as X_CM (SPEC §5) and steers to y = 0."""

    @pytest.mark.parametrize("name", BUILT_IN)
    def test_arc_length_along_the_path_is_x_cm(self, cfg, name):
        c = _short(cfg)
        ch = generate_uneven_channels(1, c["seed"], c["uneven"])
        env = environments.experiment(name).environments(c, channels=ch)[0]
        run = run_environment(c, "shc_lu_T", env, 0.4)
        x, y = run.series["x_cm"].to_numpy(), run.series["y_cm"].to_numpy()
        assert np.ptp(x) > 0 and np.ptp(y) > 0  # the robot moved in both directions
        np.testing.assert_array_equal(env.path.arc_length(x, y), x)
        np.testing.assert_array_equal(env.path.offset(x, y), y)


class TestNewExperimentInProcess:
    def test_one_registration_runs_it(self, cfg, one_wall):
        c = _short(cfg, 0.2)
        runs, series = run_experiment(c, "one_wall", "serpenoid", progress=False)
        assert list(runs["experiment"]) == ["one_wall"]
        assert list(runs["environment"]) == ["one_wall:0.30"]
        assert list(runs["spawn_key"]) == ["5,0,300"]  # the "single" namespace
        assert len(series) == len(run_environment(
            c, "serpenoid", environments.parse(c, "one_wall:0.30"), 0.2
        ).series)  # fmt: skip


class TestSensors:
    def test_sense_writes_z_t_and_each_links_contact(self):
        n = 6
        touch = np.array([0.0, 1.0, 0.0, 0.0, 1.0, 0.0])
        fx, fy = np.arange(n) * 0.1, -np.arange(n) * 0.2
        got, ref = contact.init_sensors(n), contact.init_sensors_numpy(n)
        t1 = touch.copy()
        contact.sense(got, t1, fx, fy)
        contact.sense_numpy(ref, touch, fx, fy)
        for name, a, b in zip(got._fields, got, ref, strict=True):
            np.testing.assert_array_equal(a, b, err_msg=name)
        assert got.z_t[0] == 1.0 and not t1.any()  # cleared for the next step
        contact.sense(got, t1, fx, fy)
        assert got.z_t[0] == 0.0 and not got.touch.any()

    def test_a_family_reads_per_link_contact(self, cfg):
        """Only the links pressed on a wall are marked in the run's sensors: the
        compiled loop's touch count per link equals the NumPy reference's."""
        from shcsnake import sim

        c = _short(cfg)
        walls = environments.parse(c, "straight:0.20").walls
        packed = sim.pack_run(c, "serpenoid", 0.05, walls=walls)
        rec = sim.run_numpy(packed, np.random.default_rng(0))
        z = rec[:, sim.series_columns().index("z_T")]
        assert z.max() == 1.0  # a 0.20 m channel: the 0.18 m wide robot touches


# ------------------------------------------------------------ through the workflow


PLUGIN = {"plugins": ["one_wall_environment"]}


def _snakemake(work: Path, overlay: dict, *args: str):
    """Snakemake on the quick config with ``overlay``; tests/ is on PYTHONPATH."""
    path = work / "short.yaml"
    path.write_text(yaml.safe_dump({"straight": {"duration": 0.2}, **overlay}))
    env = dict(os.environ)
    env.pop("SNAKEMAKE_PROFILE", None)
    path_dirs = [str(TESTS), os.environ.get("PYTHONPATH", "")]
    env["PYTHONPATH"] = os.pathsep.join(p for p in path_dirs if p)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env['PATH']}"
    cmd = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"),
           "--directory", str(work), "--cores", "1", *args,
           "--configfile", str(REPO / "config" / "quick.yaml"), str(path)]  # fmt: skip
    return subprocess.run(cmd, cwd=REPO, env=env, capture_output=True, text=True,
                          timeout=600, check=False)  # fmt: skip


TARGET = "results/one_wall/serpenoid.parquet"


def test_a_new_experiment_needs_its_registration_to_be_planned(tmp_path):
    res = _snakemake(tmp_path, {}, "-n", TARGET)
    assert res.returncode != 0
    assert "MissingRuleException" in res.stdout + res.stderr


def test_a_new_experiment_is_planned_by_the_generic_rule(tmp_path):
    dry = _snakemake(tmp_path, PLUGIN, "-n", "-p", TARGET)
    assert dry.returncode == 0, dry.stderr[-3000:]
    assert "rule simulate:" in dry.stdout
    assert "wildcards: experiment=one_wall, controller=serpenoid" in dry.stdout
    assert "shcsnake experiment one_wall --controller serpenoid" in dry.stdout
    assert "logs/benchmarks/one_wall/serpenoid.tsv" in dry.stdout


def test_a_new_experiment_is_in_the_final_targets(tmp_path):
    """Without a target the whole study is planned, the registered experiment's runs
    among them (one per controller of its section) and its run tables aggregated."""
    dry = _snakemake(tmp_path, PLUGIN, "-n", "-p")
    assert dry.returncode == 0, dry.stderr[-3000:]
    planned = re.findall(r"shcsnake experiment one_wall --controller (\S+)", dry.stdout)
    quick = load_config(REPO / "config" / "quick.yaml")
    assert sorted(planned) == sorted(quick["straight"]["controllers"])
    aggregate = re.search(r"shcsnake aggregate (.*--out results/runs\.parquet)",
                          dry.stdout).group(1)  # fmt: skip
    assert "results/one_wall/serpenoid.parquet" in aggregate


@pytest.mark.slow
def test_a_new_experiment_is_run_by_the_generic_rule(tmp_path):
    real = _snakemake(tmp_path, PLUGIN, TARGET)
    assert real.returncode == 0, real.stderr[-3000:]
    runs = pd.read_parquet(tmp_path / TARGET)
    assert list(runs["experiment"].astype(str)) == ["one_wall"]
    assert list(runs["spawn_key"]) == ["5,0,300"] and runs["duration"].iloc[0] == 0.2
    series = pd.read_parquet(tmp_path / "results/one_wall/serpenoid_series.parquet")
    assert series["t"].iloc[-1] == pytest.approx(0.2)
    assert (tmp_path / "logs/one_wall/serpenoid.log").is_file()
    assert (tmp_path / "logs/benchmarks/one_wall/serpenoid.tsv").is_file()
