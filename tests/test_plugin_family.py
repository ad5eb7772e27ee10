"""A new controller family through the workflow: one module plus one registration.

The family (``tests/plugins/sinusoid_family.py``) is test-only and reaches the workflow
the way any outside family does: the config's ``plugins`` key names its module, a
``controllers`` entry uses it and an experiment lists that controller. Nothing in the
schema, the package or the rule files names it.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml
from numba_cache import seeded_numba_cache

from shcsnake.config import ConfigError, load_config

REPO = Path(__file__).resolve().parents[1]
PLUGINS = Path(__file__).parent / "plugins"
QUICK = REPO / "config" / "quick.yaml"

OVERLAY = {
    "plugins": ["sinusoid_family"],
    "controllers": {"sinusoid": {"id": 9, "family": "sinusoid", "tactile": False}},
    "open_water": {"duration": 0.5, "controllers": ["serpenoid", "sinusoid"]},
}


def _env(tmp_path: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(PLUGINS), env.get("PYTHONPATH", "")])
    # the loop specialised for the test family stays out of the project's numba cache
    env["NUMBA_CACHE_DIR"] = str(seeded_numba_cache(tmp_path / "numba"))
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env.pop("SNAKEMAKE_PROFILE", None)
    return env


def _snakemake(tmp_path: Path, overlay: dict, *args: str, cores: int = 1):
    """snakemake ``args`` of the quick config with ``overlay`` (in ``tmp_path/work``),
    the test plugins importable (tests/plugins) and compiled in their own cache."""
    path = tmp_path / "overlay.yaml"
    path.write_text(yaml.safe_dump(overlay))
    cmd = [sys.executable, "-m", "snakemake", *args, "--cores", str(cores)]
    cmd += ["-s", str(REPO / "Snakefile"), "--directory", str(tmp_path / "work")]
    cmd += ["--configfile", str(QUICK), str(path)]
    return subprocess.run(
        cmd, cwd=REPO, env=_env(tmp_path), capture_output=True, text=True, timeout=1200
    )


class TestPluginFamilyInTheWorkflow:
    def test_dry_run_plans_the_new_controller_in_the_whole_dag(self, tmp_path):
        res = _snakemake(tmp_path, OVERLAY, "-n", "-p")
        assert res.returncode == 0, res.stderr
        planned = re.findall(r"experiment open_water --controller (\S+)", res.stdout)
        assert sorted(planned) == ["serpenoid", "sinusoid"]
        # and everything downstream of open water is planned with it
        for rule in ("aggregate_runs", "plot_fig05", "plot_fig06", "make_tables"):
            assert re.search(rf"^{rule}\s+\d+$", res.stdout, re.M), rule

    def test_an_unregistered_family_stops_before_any_job(self, tmp_path):
        bad = {**OVERLAY, "plugins": []}  # the module that registers it is not loaded
        res = _snakemake(tmp_path, bad, "-n")
        assert res.returncode != 0
        out = res.stdout + res.stderr
        assert "controllers.sinusoid.family: unknown family 'sinusoid'" in out

    @pytest.mark.slow
    def test_real_run_of_the_new_controller(self, tmp_path):
        target = "results/open_water/sinusoid.parquet"
        res = _snakemake(tmp_path, OVERLAY, target)
        assert res.returncode == 0, res.stderr + (
            (tmp_path / "work/logs/open_water/sinusoid.log").read_text()
        )
        row = pd.read_parquet(tmp_path / "work" / target).iloc[0]
        assert (row["controller"], row["status"]) == ("sinusoid", "ok")
        assert row["v_avg"] > 0  # a travelling wave swims forward
        # the controller's seed id is its id in the config
        assert row["spawn_key"].split(",")[1] == "9"


class TestPluginsKey:
    def test_plugin_registers_its_family_when_the_config_is_loaded(self, tmp_path):
        path = tmp_path / "overlay.yaml"
        path.write_text(yaml.safe_dump(OVERLAY))
        code = (
            "from shcsnake.config import load_config; from shcsnake import control; "
            f"cfg = load_config({str(path)!r}); print(sorted(control.FAMILIES))"
        )
        out = subprocess.run(
            [sys.executable, "-c", code], env=_env(tmp_path), capture_output=True,
            text=True, check=True,
        )  # fmt: skip
        assert out.stdout.split() == ["['serpenoid',", "'shc',", "'sinusoid']"]

    def test_a_missing_plugin_is_a_one_line_error(self, tmp_path):
        path = tmp_path / "overlay.yaml"
        path.write_text(yaml.safe_dump({"plugins": ["no_such_family_module"]}))
        with pytest.raises(ConfigError, match="plugins: cannot import"):
            load_config(path)
