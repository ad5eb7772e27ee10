"""`snakemake sensitivity`: every reading runs the same rules into its own tree and
shares the work it cannot change (a dry run of the quick configuration)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from test_workflow import job_counts

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def jobs(tmp_path_factory) -> dict[str, int]:
    work = tmp_path_factory.mktemp("sensitivity-dry")
    res = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--forceall", "--cores", "2",
         "-s", str(ROOT / "Snakefile"), "--directory", str(work),
         "--configfile", str(ROOT / "config" / "quick.yaml"), "--", "sensitivity"],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr[-3000:]
    return {name: n for name, n in job_counts(res.stdout).items() if name != "total"}


def _rules(jobs, reading):
    return {
        r.split("__", 1)[1]: n for r, n in jobs.items() if r.startswith(reading + "__")
    }


def test_every_reading_gets_its_own_scorecard_and_tables(jobs):
    readings = {r.split("__")[0] for r in jobs if "__" in r}
    assert len(readings) >= 10
    for reading in readings:
        rules = _rules(jobs, reading)
        assert rules["make_scorecard"] == 1 and rules["make_tables"] == 1
        assert rules["aggregate_runs"] == 1
    assert jobs["sensitivity"] == 1


def test_metric_readings_rerun_no_simulation(jobs):
    for reading in ("eq19_printed", "eq20_displacement"):
        rules = _rules(jobs, reading)
        assert not any(r.startswith(("simulate", "learn", "generate")) for r in rules)


def test_contact_reading_reuses_channels_learning_and_open_water(jobs):
    rules = _rules(jobs, "contact_literal")
    assert "generate_channels" not in rules and "learn_weights" not in rules
    assert "simulate:open_water" not in rules
    # as_printed (earlier by name: literal contact, the default learning) made the
    # straight runs; its Euclidean channels differ, so the uneven runs are new
    assert "simulate:straight" not in rules
    assert _rules(jobs, "as_printed")["simulate:straight"] == 5
    assert rules["simulate_uneven_shard"] == 10


def test_learning_runs_once_per_distinct_learning(jobs):
    learns = {r: n for r, n in jobs.items() if r.endswith("learn_weights")}
    # the default, the scalar ||COT|| (cot_scalar), Table 2's lambda, the 60 s window,
    # no added mass, Kelasidi's added mass (added_mass_kelasidi, shared by
    # kelasidi_explicit: the stiction step does not touch open water), both (spec) and
    # the text's x_min
    assert sum(learns.values()) == 8
    assert "kelasidi_explicit__learn_weights" not in learns
    assert "stiction_explicit__learn_weights" not in learns  # the default's
    assert "as_printed__learn_weights" not in learns  # the default's
    rules = _rules(jobs, "cot_scalar")
    assert rules["simulate:straight"] == 1  # shc_learned_T, default contact
    assert rules["simulate:open_water"] == 1  # shc_learned


def test_channel_reading_regenerates_channels_and_reruns_uneven_only(jobs):
    # as_printed (earlier by name) generated the Euclidean channels
    assert _rules(jobs, "as_printed")["generate_channels"] == 1
    rules = _rules(jobs, "wmin_euclidean")
    assert "generate_channels" not in rules
    assert "simulate:straight" not in rules and "learn_weights" not in rules
    # spec's Euclidean channels are run under Kelasidi's added mass and the explicit
    # stiction step, so none of its uneven runs is shared: all shards are new here
    assert rules["simulate_uneven_shard"] == 10
    assert _rules(jobs, "spec")["simulate_uneven_shard"] == 10
