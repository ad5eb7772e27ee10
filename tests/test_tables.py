"""Tables 4 and 5 (shcsnake.tables): ours beside the paper's, with supported digits."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest

from shcsnake import STUDY_CONTROLLERS
from shcsnake.progress import progress_percentages
from shcsnake.tables import PAPER_TABLE5, table5, table5_display, write_table


def _runs() -> pd.DataFrame:
    rows = []
    for k, c in enumerate(STUDY_CONTROLLERS):
        for ch in range(8):
            prog = ("continual", "intermittent", "ceased")[(ch + k) % 3]
            status = "excluded" if ch == k else "ok"
            rows.append({"experiment": "uneven", "controller": c, "channel": ch,
                         "status": status, "progress": prog})  # fmt: skip
    return pd.DataFrame(rows)


def _bca(lower: float, upper: float, errors: bool) -> pd.DataFrame:
    df = pd.DataFrame(
        {"group": list(STUDY_CONTROLLERS), "mean": 1.0, "lower": lower, "upper": upper}
    )
    if errors:
        df = df.assign(lower_mcse=0.072, upper_mcse=23.0, mc_replicates=20)
    return df


def test_table5_counts_and_percentages():
    runs = _runs()
    t5 = table5(runs, _bca(1.0, 2.0, False), _bca(0.1, 0.2, False)).set_index(
        "controller"
    )
    pct = progress_percentages(runs, STUDY_CONTROLLERS)
    assert (t5["n_channels"] == 8).all() and (t5["n_valid"] == 7).all()
    for cat in ("continual", "intermittent", "ceased"):
        np.testing.assert_allclose(t5[f"{cat}_pct"], pct[cat])
    # serpenoid (k = 0) loses channel 0, a continual run: 2 of 7 left continual
    assert t5.loc["serpenoid", "continual_pct"] == pytest.approx(200 / 7)
    assert t5.loc["shc_lu", "ceased_pct_paper"] == PAPER_TABLE5["shc_lu"][2]


def test_table5_bounds_carry_their_monte_carlo_error():
    t5 = table5(_runs(), _bca(15.334940, 369.212, True), _bca(0.1, 0.2, False))
    r = t5.iloc[0]
    assert r["cot_lower"] == 15.33 and r["cot_upper"] == 370.0  # rounded to the error
    assert r["cot_lower_mcse"] == 0.072 and r["cot_upper_mcse"] == 23.0
    assert r["v_lower"] == 0.1 and np.isnan(r["v_lower_mcse"])  # no error: as is
    shown = table5_display(t5).iloc[0]
    assert shown["cot_lower"] == "15.33 ± 0.07" and shown["cot_upper"] == "370 ± 20"
    assert shown["v_lower"] == "0.1"
    assert not any(c.endswith("_mcse") for c in table5_display(t5).columns)


def test_write_table_markdown_shows_the_display(tmp_path):
    t5 = table5(_runs(), _bca(15.334940, 369.212, True), _bca(0.1, 0.2, False))
    write_table(t5, tmp_path, "table5", "Table 5", display=table5_display(t5))
    md = (tmp_path / "table5.md").read_text()
    assert "| 15.33 ± 0.07 | 370 ± 20 |" in md and "_mcse" not in md
    csv = pd.read_csv(tmp_path / "table5.csv")
    assert csv.loc[0, "cot_upper"] == 370 and csv.loc[0, "cot_upper_mcse"] == 23
    assert "370 ± 20" in (tmp_path / "table5.tex").read_text()


def test_a_controller_without_paper_values_is_left_out_of_the_tables():
    from shcsnake.tables import PAPER_TABLE4, table4

    rows = [
        {"experiment": "open_water", "controller": c, "v_avg": 0.2, "cot": 0.1,
         "cot_after_1s": 0.1, "status": "ok"}
        for c in ["sinusoid", *PAPER_TABLE4]
    ]  # fmt: skip
    tab = table4(pd.DataFrame(rows))
    assert list(tab["controller"]) == list(PAPER_TABLE4)


# ---- the energy accounts -------------------------------------------------------------


def _energy_runs() -> pd.DataFrame:
    """Two ok runs (and one diverged) per experiment and controller with chosen
    accounts: run k of controller c has e_motor_pos = 10 (k + 1) + c's index, …"""
    from shcsnake.energy import COLUMNS

    rows = []
    for exp, dur in (("open_water", 10.0), ("uneven", 20.0)):
        for i, c in enumerate(("serpenoid_T", "shc_lu")):
            for k, status in enumerate(("ok", "ok", "diverged")):
                acc = dict.fromkeys(COLUMNS, float(k + 1))
                acc |= {
                    "e_motor_pos": 10.0 * (k + 1) + i,
                    "e_motor_neg": -2.0 * (k + 1),
                }
                rows.append({
                    "experiment": exp, "controller": c, "status": status,
                    "duration": dur, "v_avg": 0.05 * (k + 1), "cot": 2.0 * (k + 1),
                    "energy_first": 1.0, "energy_end": 1.0 + 6.0 * (k + 1),
                    "t_first": 5.0, "t_end": dur, **acc,
                })  # fmt: skip
    return pd.DataFrame(rows)


class TestEnergyTable:
    def test_means_and_powers_of_the_ok_runs(self):
        from shcsnake.tables import PAPER_GRAVITY, PAPER_MASS, energy_table

        t = energy_table(_energy_runs()).set_index(["experiment", "controller"])
        r = t.loc[("uneven", "shc_lu")]
        assert r["n_runs"] == 2 and r["duration"] == 20.0
        assert r["e_motor_pos"] == (11.0 + 21.0) / 2  # the diverged run left out
        assert r["e_motor_pos_w"] == pytest.approx(16.0 / 20.0)
        assert r["e_drag"] == 1.5 and r["e_drag_w"] == pytest.approx(1.5 / 20)
        assert r["e_eq20"] == (13.0 + 25.0) / 2  # e_motor_pos − e_motor_neg
        assert r["e_eq20_window"] == 9.0  # energy_end − energy_first
        assert r["e_eq20_window_w"] == pytest.approx((6 / 15 + 12 / 15) / 2)
        g_m = PAPER_GRAVITY * PAPER_MASS
        assert r["eq20_implied_w"] == pytest.approx(3.0 * g_m * 0.075)
        # Table 5's LU: COT 4.86–7.17, v 0.040–0.050 (interval midpoints)
        assert r["paper_eq20_implied_w"] == pytest.approx(6.015 * g_m * 0.045)
        assert r["paper_eq20_implied"] == pytest.approx(r["paper_eq20_implied_w"] * 20)
        # Table 4's serpenoid in open water; none for a controller it lacks
        assert np.isnan(t.loc[("open_water", "serpenoid_T"), "paper_cot"])
        assert list(t.index.get_level_values(0)) == ["open_water"] * 2 + ["uneven"] * 2

    def test_runs_without_the_accounts_are_refused(self):
        from shcsnake.tables import energy_table

        with pytest.raises(ValueError, match="lack the energy accounts' columns"):
            energy_table(_energy_runs().drop(columns=["e_drag"]))

    def test_cli_writes_csv_md_tex_and_refuses_old_runs(self, tmp_path, capsys):
        from shcsnake import cli

        runs = tmp_path / "runs.parquet"
        _energy_runs().to_parquet(runs)
        out = tmp_path / "t"
        argv = ["tables", "--runs", str(runs), "--only", "energy", "--out", str(out)]
        assert cli.main(argv) == 0
        assert {p.name for p in out.iterdir()} == {
            "energy.csv",
            "energy.md",
            "energy.tex",
        }
        md = (out / "energy.md").read_text()
        assert "| experiment | controller | n | motor + |" in md
        # a | in a heading is escaped in the Markdown (else it ends the cell): every
        # line has as many cells as the table has columns; the CSV keeps its names
        head, _, *body = md.split("\n\n", 1)[1].splitlines()
        assert " | Eq. 20 Σ\\|uφ̇\\| | " in head
        cells = [len(re.split(r"(?<!\\)\|", line)) for line in (head, *body)]
        assert len(set(cells)) == 1
        assert "e_eq20_w" in (out / "energy.csv").read_text().splitlines()[0]
        assert "Σ|uφ̇|" in (out / "energy.tex").read_text()
        _energy_runs().drop(columns=["e_stiction"]).to_parquet(runs)
        assert cli.main([*argv[:-1], str(tmp_path / "u")]) == 2
        assert "e_stiction" in capsys.readouterr().err
        assert not (tmp_path / "u").exists()
