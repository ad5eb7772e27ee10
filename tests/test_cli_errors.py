"""Bad input to any command: exit code 2, one line naming the problem, no output left.

The cases of issue 12 §2-§6, command by command. Most are refused before anything is
computed, so they run in milliseconds; the few that need a simulation are short.
"""

from __future__ import annotations

import errno
import json
import os
import shutil
import subprocess
import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from shcsnake.cli import main
from shcsnake.weights import read_weights, write_weights

LU = [[3.0, 3.0, 7.0, 7.0]] * 5


def fails(capsys, argv: list[str], needle: str, *absent: Path) -> str:
    """Run ``shcsnake argv``: exit 2, one stderr line containing ``needle``, and none
    of the ``absent`` files exists afterwards (nor a temporary beside them)."""
    rc = main(argv)
    err = capsys.readouterr().err.strip()
    assert rc == 2, err
    assert len(err.splitlines()) == 1, err
    assert needle in err, err
    for path in absent:
        assert not path.exists(), f"{path} was left behind"
        leftovers = list(path.parent.glob(".tmp-*")) if path.parent.exists() else []
        assert not leftovers, leftovers
    return err


@pytest.fixture(scope="module")
def runs_file(tmp_path_factory) -> Path:
    """A small aggregated run table (two open-water runs, fake values)."""
    path = tmp_path_factory.mktemp("runs") / "runs.parquet"
    pd.DataFrame(
        {
            "experiment": ["open_water", "open_water"],
            "controller": ["serpenoid", "shc_lu"],
            "status": ["ok", "ok"],
            "v_avg": [0.3, 0.25],
            "cot": [0.3, 0.12],
            "cot_after_1s": [0.13, 0.11],
            "progress": [None, None],
        }
    ).to_parquet(path)
    return path


@pytest.fixture(scope="module")
def channels_file(tmp_path_factory) -> Path:
    from shcsnake.cli import main as cli

    path = tmp_path_factory.mktemp("channels") / "uneven.parquet"
    assert cli(["channels", "--n", "2", "--seed", "3", "--out", str(path)]) == 0
    return path


def _bad_parquet(tmp_path: Path, kind: str, source: Path | None = None) -> Path:
    path = tmp_path / f"{kind}.parquet"
    if kind == "truncated":
        path.write_bytes(source.read_bytes()[:100])
    elif kind == "empty":
        path.write_bytes(b"")
    elif kind == "wrong_columns":
        pd.DataFrame({"a": [1.0]}).to_parquet(path)
    return path


# ------------------------------------------------------------ outputs (§2, §4)

SIMULATE = ["simulate", "--controller", "shc_lu", "--duration", "1"]


class TestOutputs:
    def test_simulate_out_is_a_directory(self, capsys, tmp_path):
        fails(capsys, [*SIMULATE, "--out", str(tmp_path)], "is a directory")

    def test_experiment_out_is_a_directory(self, capsys, tmp_path):
        argv = ["experiment", "open_water", "--controller", "serpenoid", "--out"]
        fails(capsys, [*argv, str(tmp_path)], "is a directory")

    def test_channels_out_is_a_directory(self, capsys, tmp_path):
        argv = ["channels", "--n", "1", "--out", str(tmp_path)]
        fails(capsys, argv, "is a directory")

    def test_tables_out_is_a_file(self, capsys, tmp_path, runs_file):
        out = tmp_path / "tables"
        out.write_text("x")
        argv = ["tables", "--runs", str(runs_file), "--only", "4", "--out", str(out)]
        fails(capsys, argv, "is not a directory")

    def test_table4_out_holds_a_directory_named_like_a_table(
        self, capsys, tmp_path, runs_file
    ):
        (tmp_path / "table4.csv").mkdir()
        argv = ["table4", "--runs", str(runs_file), "--out", str(tmp_path)]
        fails(capsys, argv, "table4.csv exists and is a directory")
        assert not (tmp_path / "table4.md").exists()

    def test_learn_out_is_a_file(self, capsys, tmp_path):
        (tmp_path / "f").write_text("x")
        argv = ["learn", "--iterations", "0", "--out", str(tmp_path / "f")]
        fails(capsys, argv, "not a directory")

    def test_scorecard_out_is_a_directory(self, capsys, tmp_path):
        (tmp_path / "card.md").mkdir()
        argv = ["scorecard", "--results", str(tmp_path), "--out"]
        fails(capsys, [*argv, str(tmp_path / "card.md")], "is a directory")

    def test_animate_out_is_a_directory(self, capsys, tmp_path):
        (tmp_path / "v.gif").mkdir()
        argv = ["animate", "open_water", "--out", str(tmp_path / "v.gif")]
        fails(capsys, argv, "is a directory")

    def test_special_file_is_refused_and_left_alone(self, capsys, tmp_path):
        fifo = tmp_path / "fifo"
        os.mkfifo(fifo)
        fails(capsys, [*SIMULATE, "--out", str(fifo)], "not a regular file")
        assert fifo.is_fifo()

    def test_read_only_directory(self, capsys, tmp_path):
        locked = tmp_path / "ro"
        locked.mkdir()
        if shutil.which("chattr") is None:
            pytest.skip("chattr not available")
        res = subprocess.run(["chattr", "+i", str(locked)], capture_output=True)
        if res.returncode:
            pytest.skip(f"chattr +i not permitted: {res.stderr.decode().strip()}")
        try:
            out = locked / "run.parquet"
            fails(capsys, [*SIMULATE, "--out", str(out)], "cannot write", out)
        finally:
            subprocess.run(["chattr", "-i", str(locked)], check=True)

    def test_full_disk_leaves_neither_row_nor_series(
        self, capsys, tmp_path, monkeypatch
    ):
        import pyarrow.parquet as pq

        real = pq.write_table

        def full_on_series(table, where, **kw):
            if "series" in str(where):
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            return real(table, where, **kw)

        monkeypatch.setattr(pq, "write_table", full_on_series)
        run, series = tmp_path / "run.parquet", tmp_path / "series.parquet"
        argv = [*SIMULATE, "--out", str(run), "--series", str(series)]
        fails(capsys, argv, "No space left on device", run, series)

    def test_full_disk_leaves_no_stats_file(
        self, capsys, tmp_path, monkeypatch, runs_file
    ):
        import shcsnake.io as io

        real = Path.write_text

        def full_on_dunn(self, text, *a, **kw):
            if self.name == "dunn.csv":
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            return real(self, text, *a, **kw)

        monkeypatch.setattr(io.Path, "write_text", full_on_dunn)
        out = tmp_path / "stats"
        argv = ["stats", str(runs_file), "--value", "v_avg", "--group", "controller"]
        fails(capsys, [*argv, "--out", str(out)], "No space", out / "kruskal.csv")

    def test_tables_without_stats_writes_no_table(self, capsys, tmp_path, runs_file):
        argv = ["tables", "--runs", str(runs_file), "--out", str(tmp_path)]
        fails(capsys, argv, "--stats", tmp_path / "table4.csv")

    def test_out_and_series_must_differ(self, capsys, tmp_path):
        same = str(tmp_path / "x.parquet")
        fails(capsys, [*SIMULATE, "--out", same, "--series", same], "differ")


class TestOutputSet:
    def test_renames_hold_a_lock_on_the_directory(self, tmp_path, monkeypatch):
        import fcntl

        import shcsnake.io as io

        seen = []
        real = os.replace

        def replace(src, dst):
            fd = os.open(tmp_path, os.O_RDONLY)  # a second open file description
            try:
                with pytest.raises(BlockingIOError):
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            finally:
                os.close(fd)
            seen.append(Path(dst).name)
            real(src, dst)

        monkeypatch.setattr(io.os, "replace", replace)
        with io.output_set(tmp_path / "a", tmp_path / "b") as (a, b):
            a.write_text("a")
            b.write_text("b")
        assert seen == ["a", "b"]
        assert (tmp_path / "a").read_text() == "a"

    def test_a_failing_block_touches_no_target(self, tmp_path):
        from shcsnake.io import output_set

        (tmp_path / "a").write_text("old")
        with (
            pytest.raises(RuntimeError),
            output_set(tmp_path / "a", tmp_path / "b") as (
                a,
                _,
            ),
        ):
            a.write_text("new")
            raise RuntimeError("boom")
        assert (tmp_path / "a").read_text() == "old"
        assert sorted(p.name for p in tmp_path.iterdir()) == ["a"]


@pytest.mark.slow
def test_concurrent_simulates_never_leave_a_mismatched_pair(tmp_path):
    """Issue 12 §4: two simulate writing the same --out/--series, ten times."""
    run, series = tmp_path / "run.parquet", tmp_path / "series.parquet"
    exe = [sys.executable, "-m", "shcsnake", *SIMULATE[:-1], "2"]
    for _ in range(10):
        procs = [
            subprocess.Popen(
                [*exe, "--seed", str(seed), "--out", str(run), "--series", str(series)],
                stdout=subprocess.DEVNULL,
            )
            for seed in (1, 2)
        ]
        assert [p.wait() for p in procs] == [0, 0]
        from shcsnake.io import read_parquet_metadata

        row = pd.read_parquet(run)
        assert read_parquet_metadata(series)["config_hash"] == row["config_hash"][0]


# ------------------------------------------------------------ inputs (§2, §5)


@pytest.fixture
def bad_weights(tmp_path):
    def make(kind: str) -> Path:
        path = tmp_path / f"{kind}.json"
        good = json.dumps({"lambda": LU, "iterations": 1}, indent=2)
        text = {
            "truncated": good[: len(good) // 2],
            "empty": "",
            "wrong_shape": json.dumps({"lambda": [[1.0, 2.0]]}),
            "nan": json.dumps({"lambda": [[float("nan")] * 4] * 5}),
            "no_lambda": json.dumps({"iterations": 3}),
        }[kind]
        path.write_text(text)
        return path

    return make


class TestInputs:
    @pytest.mark.parametrize(
        ("kind", "needle"),
        [
            ("truncated", "not valid JSON"),
            ("empty", "is empty"),
            ("wrong_shape", "shape (5, 4)"),
            ("nan", "non-finite"),
            ("no_lambda", "no 'lambda'"),
        ],
    )
    def test_bad_weights_file(self, capsys, tmp_path, bad_weights, kind, needle):
        out = tmp_path / "run.parquet"
        argv = ["simulate", "--controller", "shc_learned", "--duration", "1"]
        argv += ["--weights", str(bad_weights(kind)), "--out", str(out)]
        err = fails(capsys, argv, needle, out)
        assert f"{kind}.json" in err

    @pytest.mark.parametrize("kind", ["truncated", "empty", "wrong_columns"])
    def test_bad_channels_file(self, capsys, tmp_path, channels_file, kind):
        bad = _bad_parquet(tmp_path, kind, channels_file)
        out = tmp_path / "runs.parquet"
        argv = ["experiment", "uneven", "--controller", "shc_lu", "--channels"]
        argv += [str(bad), "--out", str(out)]
        fails(capsys, argv, str(bad), out)

    def test_swapped_walls_are_bad_input(self, capsys, tmp_path, channels_file):
        df = pd.read_parquet(channels_file)
        df["y_lower"], df["y_upper"] = df["y_upper"].copy(), df["y_lower"].copy()
        swapped = tmp_path / "swapped.parquet"
        df.to_parquet(swapped)
        argv = ["simulate", "--controller", "shc_lu", "--duration", "1"]
        fails(capsys, [*argv, "--environment", f"uneven:{swapped}#0"], "swapped")

    def test_missing_channels_file_names_the_option(self, capsys):
        argv = [*SIMULATE, "--environment", "uneven:nope.parquet#0"]
        err = fails(capsys, argv, "nope.parquet")
        assert "--environment" in err and "not found" in err

    @pytest.mark.parametrize("kind", ["truncated", "no_v_avg"])
    @pytest.mark.parametrize("command", ["tables", "table4"])
    def test_bad_runs_file(self, capsys, tmp_path, runs_file, kind, command):
        if kind == "no_v_avg":
            bad = tmp_path / "no_v.parquet"
            pd.read_parquet(runs_file).drop(columns="v_avg").to_parquet(bad)
            needle = "'v_avg'"
        else:
            bad, needle = _bad_parquet(tmp_path, kind, runs_file), "cannot read"
        argv = [command, "--runs", str(bad), "--out", str(tmp_path / "t")]
        if command == "tables":
            argv += ["--only", "4"]
        fails(capsys, argv, needle, tmp_path / "t" / "table4.csv")

    def test_scorecard_with_unreadable_runs(self, capsys, tmp_path, runs_file):
        bad = _bad_parquet(tmp_path, "truncated", runs_file)
        out = tmp_path / "card.md"
        argv = ["scorecard", "--results", str(tmp_path), "--runs", str(bad)]
        fails(capsys, [*argv, "--out", str(out)], "cannot read", out)

    def test_aggregate_reports_a_write_error_as_one(self, capsys, tmp_path, runs_file):
        err = fails(
            capsys,
            ["aggregate", str(runs_file), "--out", str(tmp_path)],
            "is a directory",
        )
        assert "cannot read" not in err


class TestAggregate:
    def test_accepts_rows_of_simulate_out(self, capsys, tmp_path):
        one = tmp_path / "one.parquet"
        assert main([*SIMULATE, "--out", str(one)]) == 0
        out = tmp_path / "all.parquet"
        assert main(["aggregate", str(one), "--out", str(out)]) == 0
        df = pd.read_parquet(out)
        assert list(df["experiment"].astype(str)) == ["single"]
        assert "single" in df["experiment"].cat.categories


# ------------------------------------------------------------ values (§2, §5)


class TestValues:
    @pytest.mark.parametrize(
        ("duration", "needle"),
        [
            ("1e300", "memory"),
            ("1e6", "GiB"),
            ("1e-9", "too short"),
            ("nan", "positive"),
        ],
    )
    def test_duration(self, capsys, tmp_path, duration, needle):
        out = tmp_path / "run.parquet"
        argv = ["simulate", "--controller", "serpenoid", "--duration", duration]
        fails(capsys, [*argv, "--out", str(out)], needle, out)

    @pytest.mark.parametrize(
        ("setting", "needle"),
        [
            ("sim.dt=nan", "'sim.dt'"),
            ("motor.k_p=nan", "'motor.k_p'"),
            ("fluid.density=.nan", "'fluid.density'"),
            ("shc.x_min=nan", "'shc.x_min'"),
        ],
    )
    def test_non_finite_setting_is_named(self, capsys, setting, needle):
        err = fails(capsys, [*SIMULATE, "--set", setting], needle)
        assert "finite" in err and "below" not in err

    def test_seed_beyond_int64(self, capsys):
        fails(capsys, [*SIMULATE, "--seed", str(2**63)], "--seed")

    def test_config_is_a_directory(self, capsys, tmp_path):
        fails(capsys, [*SIMULATE, "--config", str(tmp_path)], "is a directory")

    def test_channels_count_is_bounded(self, capsys, tmp_path):
        out = tmp_path / "c.parquet"
        fails(
            capsys, ["channels", "--n", "100000000000", "--out", str(out)], "--n", out
        )

    def test_learning_a_serpenoid_is_refused(self, capsys, tmp_path):
        argv = ["learn", "--iterations", "1", "--out", str(tmp_path)]
        argv += ["--set", "learning.controller=serpenoid"]
        fails(capsys, argv, "learning.controller", tmp_path / "weights.json")

    def test_learning_that_cannot_start_is_refused(self, capsys, tmp_path):
        argv = ["learn", "--iterations", "1", "--out", str(tmp_path)]
        argv += ["--set", "sim.max_speed=0.001"]  # every run diverges at once
        fails(capsys, argv, "diverges", tmp_path / "weights.json")


# ------------------------------------------------------------ helpers


class TestWeightsFile:
    def test_roundtrip_and_format(self, tmp_path):
        path = write_weights(tmp_path / "w.json", LU, {"iterations": 2})
        np.testing.assert_array_equal(read_weights(path), LU)
        assert json.loads(path.read_text()) == {"lambda": LU, "iterations": 2}

    def test_a_directory_is_not_a_weights_file(self, tmp_path):
        from shcsnake.weights import WeightsError

        with pytest.raises(WeightsError, match="is a directory"):
            read_weights(tmp_path)


def test_memory_estimate_bounds_what_a_run_allocates(cfg):
    """check_duration's estimate covers the peak of a real run, within a factor 4."""
    from shcsnake.cli._common import run_memory_bytes
    from shcsnake.sim import simulate

    simulate(cfg, "shc_lu", 0.5)  # compile first: the JIT allocates too
    tracemalloc.start()
    simulate(cfg, "shc_lu", 20.0)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    estimate = run_memory_bytes(cfg, 20.0)
    assert peak <= estimate <= 4 * peak


# ------------------------------------------------------------ special input files


FIFO_INPUTS = {
    "simulate --config": lambda f: [*SIMULATE, "--config", f],
    "simulate --weights": lambda f: (
        ["simulate", "--controller", "shc_learned"]
        + ["--duration", "1", "--weights", f]
    ),
    "learn --config": lambda f: ["learn", "--config", f, "--out", "unused"],
    "table4 --weights": lambda f: ["table4", "--weights", f, "--out", "unused"],
    "scorecard --weights": lambda f: ["scorecard", "--weights", f, "--out", "x.md"],
    "experiment --channels": lambda f: (
        ["experiment", "uneven", "--controller"]
        + ["serpenoid", "--channels", f, "--out", "x.parquet"]
    ),
}


@pytest.mark.parametrize("case", FIFO_INPUTS)
def test_fifo_input_is_refused_without_blocking(capsys, tmp_path, monkeypatch, case):
    """A FIFO as an input file is refused (issue 23): opening one with no writer
    would block forever. A 20 s alarm interrupts a reader that blocks (generous:
    reaching the read takes a config validation, slow on a loaded machine)."""
    import signal

    monkeypatch.chdir(tmp_path)
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)

    class Blocked(BaseException):  # not an OSError, which main() would report
        pass

    def blocked(signum, frame):
        raise Blocked(f"{case} blocked on a FIFO")

    previous = signal.signal(signal.SIGALRM, blocked)
    signal.setitimer(signal.ITIMER_REAL, 20.0)
    try:
        fails(capsys, FIFO_INPUTS[case](str(fifo)), "is not a regular file")
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    assert fifo.is_fifo() and not list(tmp_path.glob("unused*"))


# ------------------------------------------------------------ workflow outputs


@pytest.fixture(scope="module")
def workflow_dir(tmp_path_factory) -> Path:
    """A directory where Snakemake made (and tracks) results/tables/table4.{csv,md,tex},
    results/fidelity.{md,csv} and results/learning/weights.json, each holding 'made'."""
    work = tmp_path_factory.mktemp("workflow")
    made = [f"results/tables/table4.{ext}" for ext in ("csv", "md", "tex")]
    made += ["results/fidelity.md", "results/fidelity.csv"]
    made += ["results/learning/weights.json"]
    (work / "Snakefile").write_text(
        f"rule all:\n    output: {made!r}\n"
        "    run:\n"
        "        for f in output:\n"
        "            open(f, 'w').write('made')\n"
    )
    res = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "1", "--quiet"],
        cwd=work,
        capture_output=True,
        text=True,
    )
    assert res.returncode == 0, res.stderr
    return work


GUARDED = {
    "table4": lambda runs: ["table4", "--runs", runs],  # its default --out
    "tables": lambda runs: (
        ["tables", "--runs", runs, "--only", "4"] + ["--out", "results/tables"]
    ),
    "scorecard": lambda runs: ["scorecard", "--runs", runs],  # its default --out
    "learn": lambda runs: ["learn", "--iterations", "0", "--out", "results/learning"],
}


@pytest.mark.parametrize("command", GUARDED)
def test_workflow_outputs_are_not_replaced_without_force(
    capsys, monkeypatch, workflow_dir, runs_file, command
):
    """Issue 23: a hand-run command does not overwrite what Snakemake made and tracks
    (in a workflow directory, below it or from elsewhere); --force does."""
    for cwd in (workflow_dir, workflow_dir / "results"):
        monkeypatch.chdir(cwd)
        argv = GUARDED[command](str(runs_file))
        if cwd != workflow_dir:  # the same outputs, named from another directory
            argv = [a.replace("results/", "") for a in argv]
            if "--out" not in argv:
                argv += ["--out", "tables" if command == "table4" else "fidelity.md"]
        err = fails(capsys, argv, "is an output of the Snakemake workflow in")
        assert "--force" in err
    made = workflow_dir / "results"
    assert {p.read_text() for p in made.rglob("*.*")} == {"made"}


def test_force_replaces_a_workflow_output(capsys, monkeypatch, workflow_dir, runs_file):
    monkeypatch.chdir(workflow_dir)
    table = workflow_dir / "results/tables/table4.csv"
    before = table.read_text()
    try:
        assert main(["table4", "--runs", str(runs_file), "--force"]) == 0
        assert table.read_text().startswith("controller")
    finally:
        for ext in ("csv", "md", "tex"):
            (table.with_suffix(f".{ext}")).write_text(before)


def test_files_snakemake_did_not_make_are_replaced(capsys, tmp_path, runs_file):
    (tmp_path / "table4.csv").write_text("old")
    assert main(["table4", "--runs", str(runs_file), "--out", str(tmp_path)]) == 0
    assert (tmp_path / "table4.csv").read_text() != "old"


# ------------------------------------------------------------ help texts


def _options(parser):
    import argparse

    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for name, command in sub.choices.items():
        for action in command._actions:
            if action.option_strings and action.dest != "help":
                yield name, command, action


def test_every_option_has_help_and_says_its_default_one_way():
    """Issue 23: no option without a help text, and a default always reads
    '(default: X)' (cli.HelpFormatter adds it where the text does not say it)."""
    import re

    from shcsnake.cli import build_parser

    for name, command, action in _options(build_parser()):
        assert action.help, f"{name} {action.option_strings[0]} has no help text"
        text = command.formatter_class("x")._get_help_string(action)
        assert not re.search(r"\(default [^:]|\bdefault \d", text), (name, text)
        shown = action.default not in (None, False, []) and action.default is not ...
        if shown and "%(default)s" in text:
            assert text.endswith("(default: %(default)s)"), (name, text)
        if action.nargs == 0:  # a flag never shows its stored value (--no-progress)
            assert "(default: True)" not in text % {"default": action.default}, name


@pytest.mark.parametrize("command", ["simulate", "experiment", "channels", "table4"])
def test_commands_reading_the_config_take_set(command):
    from shcsnake.cli import build_parser

    options = {
        a.option_strings[0] for n, _, a in _options(build_parser()) if n == command
    }
    assert {"--config", "--set"} <= options


# ------------------------------------------------------------ issue 29: the table


@pytest.fixture(scope="module")
def bad(tmp_path_factory, runs_file, channels_file):
    """The bad input files of the table, made once (none costs a simulation)."""
    from types import SimpleNamespace

    d = tmp_path_factory.mktemp("bad")
    rows = ['a0: &a0 ["x", "x", "x", "x", "x", "x", "x", "x", "x"]']
    rows += [f"a{k}: &a{k} [{', '.join([f'*a{k - 1}'] * 9)}]" for k in range(1, 10)]
    (d / "bomb.yaml").write_text("\n".join(rows) + "\n")  # 1 kB, 9**10 values
    (d / "dup.yaml").write_text("uneven:\n  shards: 2\n  shards: 3\n")
    (d / "unique.yaml").write_text(
        "uneven:\n  controllers: [serpenoid_T, serpenoid_T]\n"
    )
    with (d / "big.yaml").open("wb") as f:
        f.truncate(3 * 10**9)  # 3 GB, sparse
    (d / "deep.json").write_text('{"lambda": ' + "[" * 1000 + "]" * 1000 + "}")
    (d / "garbage.parquet").write_bytes(b"PAR1 this is not a parquet file PAR1")
    runs = pd.read_parquet(runs_file)
    (d / "no_width").mkdir()
    runs.to_parquet(d / "no_width" / "runs.parquet")  # fig09 needs a width column
    bends = runs.assign(channel_type="S", progress="continual", exit="none", t_exit=0.0)
    bends.drop(columns="status").to_parquet(d / "no_status.parquet")
    channels = pd.DataFrame(
        {"kind": ["s"], "channel": [0], "part": ["wall"], "index": [0]}
        | {"x": [0.0], "y": [0.0]}
    )
    channels.to_parquet(d / "bends_channels.parquet")
    os.mkfifo(d / "fifo")
    return SimpleNamespace(
        dir=d, runs=runs_file, channels=channels_file, **{
            p.stem: p for p in d.iterdir() if p.suffix in (".yaml", ".json", ".parquet")
        }, fifo=d / "fifo", no_width=d / "no_width",
    )  # fmt: skip


#: Issue 29 §2: one row per bad input. ``argv(f, out)`` builds the command from the
#: files of :func:`bad` and the output path ``out`` (in a directory that does not
#: exist yet); the command must exit 2 with one line of stderr holding every keyword,
#: within 10 s (the hangs of the issue), and create neither ``out`` nor its directory.
BAD_INPUTS = [
    # tracebacks of the issue
    ("simulate --weights deep JSON", lambda f, o: [*SIMULATE[:2], "shc_learned", "--duration", "1", "--weights", str(f.deep), "--out", o], ("deep.json", "nested more than 8")),
    ("channels uneven.dx 1e-9", lambda f, o: ["channels", "--n", "1", "--set", "uneven.dx=1e-9", "--out", o], ("uneven.dx", "minimum of 0.001")),
    ("channels uneven.length 1e6", lambda f, o: ["channels", "--n", "1", "--set", "uneven.length=1e6", "--out", o], ("uneven.length", "maximum of 200")),
    ("channels wall vertices", lambda f, o: ["channels", "--n", "10000", "--set", "uneven.dx=0.001", "--out", o], ("--n 10000", "wall vertices")),
    ("stats --n-resamples 1e9", lambda f, o: ["stats", str(f.runs), "--value", "v_avg", "--group", "controller", "--n-resamples", "1000000000", "--out", o], ("--n-resamples", "100,000")),
    ("power effect size 1e-9", lambda f, o: ["power", "--set", "stats.power_effect_size=1e-9", "--out", o], ("stats.power_effect_size", "minimum")),
    ("power without a finite answer", lambda f, o: ["power", "--set", "stats.power_effect_size=1.0", "--set", "stats.power_target=0.5", "--set", "stats.power_alpha=0.5", "--out", o], ("no finite sample size",)),
    ("figures fig09 without width", lambda f, o: ["figures", "fig09", "--results", str(f.no_width), "--out", o + ".png"], ("fig09", "width")),
    ("replicates draw 2**32", lambda f, o: ["replicates", "draw", "--draw", "4294967296", "--runs", str(f.runs), "--uneven", str(f.runs), "--channels", str(f.channels), "--out", o], ("--draw", "[0, 999]")),
    ("3 GB config", lambda f, o: ["channels", "--n", "1", "--config", str(f.big), "--out", o], ("big.yaml", "3 GB")),
    ("bends report garbage parquet", lambda f, o: ["experiment", "bends", "report", "--channels", str(f.bends_channels), "--runs", str(f.garbage), "--out", o], ("--runs", "garbage.parquet", "cannot read")),
    ("bends report runs without status", lambda f, o: ["experiment", "bends", "report", "--channels", str(f.bends_channels), "--runs", str(f.no_status), "--out", o], ("--runs", "'status'")),
    # hangs of the issue
    ("YAML alias bomb", lambda f, o: ["channels", "--n", "1", "--config", str(f.bomb), "--out", o], ("bomb.yaml", "100,000 values")),
    ("animate --channel 99999", lambda f, o: ["animate", "uneven", "--channel", "99999", "--out", o + ".gif"], ("--channel 99999", "uneven.n_channels")),
    ("animate --fps 100000", lambda f, o: ["animate", "open_water", "--fps", "100000", "--out", o + ".gif"], ("--fps", "[1, 60]")),
    ("animate frames", lambda f, o: ["animate", "open_water", "--fps", "60", "--duration", "600", "--out", o + ".gif"], ("36,000 frames", "10,000")),
    ("stats --mc-replicates 100000", lambda f, o: ["stats", str(f.runs), "--value", "v_avg", "--group", "controller", "--mc-replicates", "100000", "--out", o], ("--mc-replicates", "[0, 100]")),
    ("a FIFO as --config", lambda f, o: ["channels", "--n", "1", "--config", str(f.fifo), "--out", o], ("fifo", "not a regular file")),
    # silently wrong in the issue
    ("a controller listed twice", lambda f, o: ["channels", "--n", "1", "--config", str(f.unique), "--out", o], ("uneven.controllers", "non-unique")),
    ("scorecard --strict, inputs missing", lambda f, o: ["scorecard", "--results", str(f.dir / "nonexistent"), "--strict", "--out", o + ".md"], ("--strict", "not found")),
    ("channels --out c.txt", lambda f, o: ["channels", "--n", "1", "--out", o + ".txt"], ("--out", ".parquet")),
    ("bends channels --out c.txt", lambda f, o: ["experiment", "bends", "channels", "--out", o + ".txt"], ("--out", ".parquet")),
    ("a duplicate key", lambda f, o: ["channels", "--n", "1", "--config", str(f.dup), "--out", o], ("duplicate key 'shards'", "line 3")),
    # every size the schema or a command admits, bounded
    ("sim.dt", lambda f, o: ["power", "--set", "sim.dt=1e-9", "--out", o], ("sim.dt", "minimum")),
    ("sim.decimation", lambda f, o: ["power", "--set", "sim.decimation=1000000000", "--out", o], ("sim.decimation", "maximum")),
    ("contact.dx_segment", lambda f, o: ["power", "--set", "contact.dx_segment=1e-9", "--out", o], ("contact.dx_segment", "minimum")),
    ("open_water.duration", lambda f, o: ["power", "--set", "open_water.duration=1e6", "--out", o], ("open_water.duration", "maximum")),
    ("straight.width_step", lambda f, o: ["power", "--set", "straight.width_step=1e-9", "--out", o], ("straight.width_step", "minimum")),
    ("learning.max_iterations", lambda f, o: ["power", "--set", "learning.max_iterations=1000000000", "--out", o], ("learning.max_iterations", "maximum")),
    ("stats.n_resamples", lambda f, o: ["power", "--set", "stats.n_resamples=1000000000", "--out", o], ("stats.n_resamples", "maximum")),
    ("bends.n_s", lambda f, o: ["power", "--set", "bends.n_s=1000000000", "--out", o], ("bends.n_s", "maximum")),
    ("bends.dx", lambda f, o: ["power", "--set", "bends.dx=1e-9", "--out", o], ("bends.dx", "minimum")),
    ("bends vertices", lambda f, o: ["power", "--set", "bends.n_s=10000", "--set", "bends.n_t=10000", "--out", o], ("bends.n_s", "centre-line vertices")),
    ("bends.n_bends", lambda f, o: ["power", "--set", "bends.n_bends=[2, 1000000]", "--out", o], ("bends.n_bends", "maximum")),
    ("learn --workers", lambda f, o: ["learn", "--workers", "100000", "--out", o], ("--workers", "[1, 256]")),
    ("experiment --threads", lambda f, o: ["experiment", "open_water", "--controller", "serpenoid", "--threads", "100000", "--out", o], ("--threads", "[1, 256]")),
    ("--set alias bomb", lambda f, o: ["power", "--set", "seed=[&a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1], " + ", ".join(["*a"] * 20000) + "]", "--out", o], ("--set seed", "100,000 values")),
]  # fmt: skip


@pytest.mark.parametrize(
    ("argv", "keywords"),
    [pytest.param(a, k, id=name) for name, a, k in BAD_INPUTS],
)
def test_bad_input_table(capsys, tmp_path, bad, argv, keywords):
    import signal

    out_dir = tmp_path / "out"
    out = out_dir / "o.parquet"

    class Hung(BaseException):  # not an OSError, which main() would report
        pass

    def hung(signum, frame):
        raise Hung("the command hung")

    previous = signal.signal(signal.SIGALRM, hung)
    signal.setitimer(signal.ITIMER_REAL, 10.0)
    try:
        err = fails(capsys, argv(bad, str(out)), keywords[0], out)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    for word in keywords[1:]:
        assert word in err, err
    assert not out_dir.exists(), f"{out_dir} was made"  # no folder left behind


def test_the_table_covers_every_bound_of_the_issue():
    names = {name for name, _, _ in BAD_INPUTS}
    assert len(BAD_INPUTS) == len(names) >= 35


# ------------------------------------------------------------ litter (issue 29)


def test_a_failed_set_leaves_no_directory_it_made(tmp_path):
    from shcsnake.io import output_set

    target = tmp_path / "a" / "b" / "c.csv"
    with pytest.raises(RuntimeError), output_set(target) as (tmp,):
        tmp.write_text("x")
        raise RuntimeError("boom")
    assert list(tmp_path.iterdir()) == []


def test_temporaries_of_killed_commands_are_removed_by_the_next(tmp_path):
    """A SIGKILLed command leaves its .tmp-HOST-PID-* (or, before issue 29,
    .tmp-PID-*) directory; the next writing there removes it, not a live one's
    nor another host's."""
    from shcsnake.io import _host, output_set

    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    dead = proc.pid  # no longer runs (not reused within this test)
    live = os.getppid()
    names = {
        "dead": f".tmp-{_host()}-{dead}-deadbeef",
        "old_dead": f".tmp-{dead}-0badcafe",
        "live": f".tmp-{_host()}-{live}-feedf00d",
        "other_host": f".tmp-elsewhere-{dead}-abad1dea",
    }
    for name in names.values():
        (tmp_path / name).mkdir()
        (tmp_path / name / "half.parquet").write_bytes(b"half")
    with output_set(tmp_path / "new.csv") as (tmp,):
        tmp.write_text("new")
    left = {p.name for p in tmp_path.iterdir()}
    assert left == {"new.csv", names["live"], names["other_host"]}


def test_learn_with_no_iterations_writes_the_evaluated_start(capsys, tmp_path):
    """--iterations 0: the starting weights and their run, not a failure."""
    argv = ["learn", "--iterations", "0", "--out", str(tmp_path), "--no-progress"]
    assert main([*argv, "--set", "learning.duration=2.0"]) == 0
    weights = json.loads((tmp_path / "weights.json").read_text())
    assert weights["iterations"] == 0 and weights["lambda"] == LU
    assert weights["v_avg"] > 0 and weights["cot"] > 0
    assert pd.read_parquet(tmp_path / "iterations.parquet").empty
