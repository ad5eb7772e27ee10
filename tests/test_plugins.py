"""A new experiment and a new controller family, each its own module plus a config
section (issue 30 §2): the test-only circular tank (tests/plugins/circular_tank.py)
and wave family (tests/plugins/wave_family.py), exactly the walkthroughs of
docs/interfaces.md ("Add an experiment", "Add a family").

They reach the package the way any outside plugin does, through the config's
``plugins`` key; nothing in the package, its schema, its config or the rule files
names them (checked below). Their sections validate against the fragments they
declare, their runs draw from their own seed namespace, and the workflow runs them,
aggregates them into results/runs.parquet and makes the tank's report (statistics,
table, figure).
"""

from __future__ import annotations

import copy
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import test_plugin_family
import yaml

from shcsnake.config import ConfigError, load_config

REPO = Path(__file__).resolve().parents[1]
PLUGINS = Path(__file__).parent / "plugins"

#: The plugins and their sections: what a user adds.
OVERLAY = {
    "plugins": ["circular_tank", "wave_family"],
    "wave": {"amplitude": 0.5, "omega": 1.75, "delta": 0.7},
    "controllers": {
        "wave": {
            "id": 100,
            "family": "wave",
            "tactile": False,
            "scale": 1.0,
            "label": "Wave",
        },  # fmt: skip
    },
    "tank": {
        "duration": 2.0,
        "radii": [0.7, 0.8, 1.0],
        "controllers": ["serpenoid", "wave"],
    },  # fmt: skip
}
#: The rest of the study at its smallest, so a real run takes a minute: one
#: controller that needs no learning, a few short runs, one channel draw.
SMALL = {
    "replicates": 1,
    "open_water": {"duration": 0.5, "controllers": ["serpenoid"]},
    "straight": {
        "duration": 0.5,
        "width_step": 0.25,
        "series_width": 0.45,
        "controllers": ["serpenoid"],
    },  # fmt: skip
    "uneven": {
        "duration": 0.5,
        "n_channels": 2,
        "shards": 1,
        "controllers": ["serpenoid"],
    },  # fmt: skip
}


@pytest.fixture(autouse=True)
def _plugins_on_path(monkeypatch):
    monkeypatch.syspath_prepend(str(PLUGINS))


@pytest.fixture(autouse=True, scope="module")
def _unregistered_after():
    """The registries as they were before this module: the plugins it loads leave no
    trace in the other tests of the process."""
    from shcsnake import control, environments, seeds

    before = (dict(environments.EXPERIMENTS), dict(control.FAMILIES),
              dict(seeds.NAMESPACES))  # fmt: skip
    yield
    for registry, saved in zip(
        (environments.EXPERIMENTS, control.FAMILIES, seeds.NAMESPACES), before,
        strict=True,
    ):  # fmt: skip
        registry.clear()
        registry.update(saved)
    for name in ("circular_tank", "wave_family"):
        sys.modules.pop(name, None)


def _config(overlay: dict, tmp_path: Path) -> dict:
    path = tmp_path / "overlay.yaml"
    path.write_text(yaml.safe_dump(overlay))
    return load_config(path)


class TestThePluginsOwnTheirConfig:
    def test_their_sections_validate_and_the_study_has_them(self, tmp_path):
        from shcsnake.study import Study

        study = Study.from_config(_config(OVERLAY, tmp_path))
        assert study.experiments["tank"] == ("serpenoid", "wave")
        wave = study.controller("wave")
        assert (wave.id, wave.family, wave.label, wave.learned) == (
            100,
            "wave",
            "Wave",
            False,
        )
        assert wave.reads == ("controllers.wave", "wave")
        assert study.order[-1] == "wave"  # the largest id

    @pytest.mark.parametrize(
        ("edit", "message"),
        [
            (lambda o: o["tank"].pop("radii"), "'radii' is a required property"),
            (lambda o: o["wave"].update(amplitude=9.0), "at 'wave.amplitude'"),
            (lambda o: o["controllers"]["wave"].update(scale=-1),
             "at 'controllers.wave.scale'"),
            (lambda o: o["controllers"]["wave"].update(id=3),
             "controllers.wave.id: 3 is already controller 'shc_lu_T''s"),
        ],
    )  # fmt: skip
    def test_a_bad_section_is_refused_naming_the_key(self, tmp_path, edit, message):
        overlay = copy.deepcopy(OVERLAY)
        edit(overlay)
        with pytest.raises(ConfigError, match=re.escape(message)):
            _config(overlay, tmp_path)

    def test_without_its_plugin_a_section_is_unknown(self, tmp_path):
        # a fresh process: this one has the plugins registered already
        overlay = tmp_path / "overlay.yaml"
        overlay.write_text(yaml.safe_dump({**OVERLAY, "plugins": ["wave_family"]}))
        code = "from shcsnake.config import load_config; load_config({!r})"
        res = subprocess.run(
            [sys.executable, "-c", code.format(str(overlay))], env=test_plugin_family._env(tmp_path),
            capture_output=True, text=True, timeout=120,
        )  # fmt: skip
        assert res.returncode != 0
        assert "Additional properties are not allowed ('tank' was unexpected)" in (
            res.stderr
        )

    def test_the_runs_draw_from_the_experiments_own_namespace(self, tmp_path):
        from shcsnake import seeds
        from shcsnake.experiments import run_experiment

        cfg = _config(OVERLAY, tmp_path)
        assert seeds.NAMESPACES["tank"] == 1000
        # a paper family here (the loop specialised for the test family is compiled
        # in the workflow's processes only, with a numba cache of their own)
        runs, _ = run_experiment(cfg, "tank", "serpenoid", progress=False)
        assert list(runs["spawn_key"]) == ["1000,0,700", "1000,0,800", "1000,0,1000"]
        assert (runs["experiment"] == "tank").all() and (runs["status"] == "ok").all()
        # the narrower tank is touched: its walls act on the gait
        assert runs["contact_fraction"].iloc[0] > runs["contact_fraction"].iloc[-1]

    def test_a_namespace_taken_is_refused(self):
        from shcsnake import seeds

        with pytest.raises(ValueError, match="already 'uneven''s"):
            seeds.register_namespace("another", 3)

    def test_nothing_outside_the_plugins_names_them(self):
        names = ("circular_tank", "wave_family", "CircularTank")
        roots = [REPO / "src", REPO / "workflow", REPO / "config", REPO / "Snakefile"]
        files = [p for r in roots for p in ([r] if r.is_file() else r.rglob("*"))]
        hits = [
            str(p.relative_to(REPO))
            for p in files
            if p.is_file() and p.suffix in ("", ".py", ".smk", ".yaml", ".rst")
            and any(n in p.read_text(errors="ignore") for n in names)
        ]  # fmt: skip
        assert hits == []


def _snakemake(tmp_path: Path, overlay: dict, *args: str):
    return test_plugin_family._snakemake(tmp_path, overlay, *args, cores=2)


#: What the tank's jobs make: its runs, aggregated with the study's, and its report.
TARGETS = ["results/runs.parquet", "results/tank/table.csv",
           "results/tank/figures/metrics.png"]  # fmt: skip


class TestThePluginsInTheWorkflow:
    def test_dry_run_plans_the_tank_its_report_and_the_family(self, tmp_path):
        res = _snakemake(tmp_path, {**OVERLAY, **SMALL}, "-n", "-p", *TARGETS)
        assert res.returncode == 0, res.stderr
        planned = re.findall(r"experiment tank --controller (\S+)", res.stdout)
        assert sorted(planned) == ["serpenoid", "wave"]
        assert "shcsnake experiment tank report" in res.stdout
        aggregate = re.search(r"shcsnake aggregate (.*?) --config", res.stdout)
        assert "results/tank/wave.parquet" in aggregate.group(1)
        # in the default target too: the tank is in the study
        res = _snakemake(tmp_path, {**OVERLAY, **SMALL}, "-n")
        assert res.returncode == 0, res.stderr
        assert re.search(r"^report_tank\s+1$", res.stdout, re.M)

    @pytest.mark.slow
    def test_real_run_through_aggregate_the_statistics_and_a_figure(self, tmp_path):
        res = _snakemake(tmp_path, {**OVERLAY, **SMALL}, *TARGETS)
        work = tmp_path / "work"
        assert res.returncode == 0, res.stderr[-3000:]
        runs = pd.read_parquet(work / "results/runs.parquet")
        tank = runs[runs["experiment"] == "tank"]
        assert list(runs["experiment"].cat.categories)[-1] == "tank"
        assert sorted(tank["controller"].astype(str).unique()) == ["serpenoid", "wave"]
        assert len(tank) == 6 and (tank["status"] == "ok").all()
        table = pd.read_csv(work / "results/tank/table.csv")
        assert list(table["controller"]) == ["serpenoid", "wave"]
        assert (table["n_valid"] == 3).all() and table["v_avg"].notna().all()
        kruskal = pd.read_csv(work / "results/tank/stats/all/v_avg/kruskal.csv")
        assert int(kruskal["n_total"].iloc[0]) == 6
        png = work / "results/tank/figures/metrics.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _blocks(section: str, lang: str) -> list[str]:
    """The ``lang`` code blocks of section ``### section`` of docs/interfaces.md."""
    text = (REPO / "docs" / "interfaces.md").read_text()
    body = text.split(f"### {section}\n", 1)[1].split("\n### ", 1)[0]
    return re.findall(rf"```{lang}\n(.*?)```", body, re.S)


@pytest.mark.parametrize(
    ("section", "module"),
    [("Add an experiment", "circular_tank"), ("Add a family", "wave_family")],
)
def test_the_walkthroughs_are_the_test_plugins(section, module):
    """docs/interfaces.md shows the plugins' own code (every line of its Python
    blocks is a line of the module) and their config (its YAML blocks hold the
    overlay's sections for them)."""
    source = (PLUGINS / f"{module}.py").read_text().splitlines()
    blocks = _blocks(section, "python")
    assert blocks
    for block in blocks:
        for line in block.rstrip("\n").splitlines():
            assert line in source, (module, line)
    (config,) = (yaml.safe_load(b) for b in _blocks(section, "yaml"))
    assert module in config["plugins"]
    for key, value in config.items():
        if key == "plugins":
            continue
        mine = OVERLAY[key]
        for k, v in value.items():
            assert mine[k] == v, (key, k)
