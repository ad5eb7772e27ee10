"""``shcsnake simulate``: JSON contract and exit code 2 on bad input (SPEC §9)."""

from __future__ import annotations

import json
import subprocess
import sys

import pandas as pd
import pytest

from shcsnake.cli import main

KEYS = {
    "controller", "environment", "duration", "status", "v_avg", "cot", "cot_after_1s",
    "joint_amplitude_deg", "joint_phase_offset_deg", "contact_fraction",
}  # fmt: skip


def _json(capsys):
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 1
    return json.loads(out[0])


def test_simulate_prints_one_json_line(capsys, tmp_path):
    rc = main(["simulate", "--controller", "shc_lu", "--duration", "2",
               "--out", str(tmp_path / "run.parquet")])  # fmt: skip
    assert rc == 0
    d = _json(capsys)
    assert KEYS <= set(d)
    assert d["status"] == "ok" and len(d["joint_amplitude_deg"]) == 5
    assert len(d["joint_phase_offset_deg"]) == 4
    row = pd.read_parquet(tmp_path / "run.parquet")
    assert row["v_avg"].iloc[0] == pytest.approx(d["v_avg"])


def test_simulate_straight_channel_reports_contact(capsys):
    assert main(["simulate", "--controller", "serpenoid_T", "--duration", "5",
                 "--environment", "straight:0.25"]) == 0  # fmt: skip
    assert _json(capsys)["contact_fraction"] > 0


def test_simulate_set_override_changes_result(capsys):
    main(["simulate", "--controller", "shc_lu", "--duration", "3"])
    a = _json(capsys)
    main(["simulate", "--controller", "shc_lu", "--duration", "3",
          "--set", "fluid.added_mass=false"])  # fmt: skip
    b = _json(capsys)
    assert a["v_avg"] != b["v_avg"]


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--controller", "nope", "--duration", "1"], "nope"),
        (["--controller", "shc_lu", "--duration", "-1"], "--duration"),
        (
            ["--controller", "shc_lu", "--duration", "1", "--set", "shc.nope=1"],
            "shc.nope",
        ),
        (
            ["--controller", "shc_lu", "--duration", "1", "--set", "sim.dt=abc"],
            "sim.dt",
        ),
        (["--controller", "shc_lu", "--duration", "1", "--set", "sim.dt"], "sim.dt"),
        (
            ["--controller", "shc_lu", "--duration", "1", "--environment", "moon"],
            "moon",
        ),
        (
            [
                "--controller",
                "shc_lu",
                "--duration",
                "1",
                "--environment",
                "straight:x",
            ],
            "width",
        ),
    ],
)
def test_simulate_bad_input_exits_2_naming_it(capsys, args, needle):
    assert main(["simulate", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and len(err.splitlines()) == 1


def test_console_entry_point_help():
    out = subprocess.run(
        [sys.executable, "-m", "shcsnake.cli", "--help"], capture_output=True, text=True
    )
    assert out.returncode == 0 and "simulate" in out.stdout


def test_one_open_water_simulation_loads_neither_pandas_nor_matplotlib():
    # start-up (issue 14): a run that writes no table needs no table library
    code = (
        "import sys; from shcsnake.cli import main; "
        "main(['simulate', '--controller', 'shc_lu', '--duration', '0.05']); "
        "print(sorted(m for m in ('pandas', 'matplotlib', 'tqdm') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == "[]"


def test_simulate_uneven_channel_from_file(capsys, tmp_path):
    path = tmp_path / "channels.parquet"
    assert main(["channels", "--n", "3", "--seed", "11", "--out", str(path)]) == 0
    capsys.readouterr()
    rc = main(["simulate", "--controller", "shc_lu_T", "--duration", "20",
               "--environment", f"uneven:{path}#2"])  # fmt: skip
    assert rc == 0
    d = _json(capsys)
    assert d["environment"] == f"uneven:{path}#2"
    assert d["status"] in ("ok", "excluded")
    assert d["progress"] in ("continual", "intermittent", "ceased")


def test_simulate_uneven_missing_channel_exits_2(capsys, tmp_path):
    path = tmp_path / "channels.parquet"
    main(["channels", "--n", "1", "--seed", "11", "--out", str(path)])
    capsys.readouterr()
    assert main(["simulate", "--controller", "shc_lu", "--duration", "1",
                 "--environment", f"uneven:{path}#7"]) == 2  # fmt: skip
    assert "7" in capsys.readouterr().err
    assert main(["simulate", "--controller", "shc_lu", "--duration", "1",
                 "--environment", f"uneven:{tmp_path}/nope.parquet#0"]) == 2  # fmt: skip
