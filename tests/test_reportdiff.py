"""Tests of shcsnake.reportdiff and ``shcsnake report-diff``.

The tests after ``# --- tampering`` edit a copy of ``reports/reference`` the ways issue 28 found the
old report-diff blind to; each of those tests failed on the old code (checked when
they were written) and must fail no more.
"""

from __future__ import annotations

import csv
import math
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from shcsnake.cli import main
from shcsnake.reportdiff import (
    EXCLUDED,
    IMAGE_WINDOW,
    MAX_TEXT_LINES,
    ReportDiffError,
    Tolerances,
    compare_dirs,
    compare_images,
    compare_tables,
    compare_text,
    exact_diff,
    format_markdown,
    is_excluded,
    is_monte_carlo,
    is_p_column,
    mirrored_files,
    update_reference,
)

REFERENCE = Path(__file__).resolve().parents[1] / "reports" / "reference"
FIGURES = sorted(p.name for p in (REFERENCE / "figures").glob("*.png"))

# --- synthetic tables -------------------------------------------------------------

TABLE4 = pd.DataFrame(
    {
        "controller": ["shc_lu", "shc_anguilliform", "shc_learned", "serpenoid"],
        "v_avg": [0.2811111111, 0.166, 0.319, 0.284],
        "v_avg_paper": [0.281, 0.166, 0.319, 0.284],
        "cot": [0.088, 0.072, 0.102, 0.126],
    }
)
BCA = pd.DataFrame(
    {
        "group": ["serpenoid", "serpenoid_T"],
        "n": [59, 65],
        "mean": [0.0395, 0.077],
        "lower": [0.036, 0.072],
        "upper": [0.043, 0.082],
        "reason": ["", ""],
    }
)
KRUSKAL = pd.DataFrame({"H": [12.5], "p": [2.7e-30], "df": [4], "n_total": [312]})


def _write(root: Path, tables: dict[str, pd.DataFrame]) -> Path:
    for rel, df in tables.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        df.to_csv(path, index=False)
    return root


def _results(root: Path, changes=None) -> Path:
    """A results tree; ``changes`` maps a CSV to a function editing its frame."""
    tables = {
        "tables/table4.csv": TABLE4.copy(),
        "stats/v_avg/bca.csv": BCA.copy(),
        "stats/v_avg/kruskal.csv": KRUSKAL.copy(),
    }
    for rel, edit in (changes or {}).items():
        edited = edit(tables[rel])
        if edited is not None:
            tables[rel] = edited
    return _write(root, tables)


def _table(text: str) -> tuple[list[str], list[list[str]]]:
    rows = list(csv.reader(text.strip().splitlines()))
    return rows[0], rows[1:]


@pytest.fixture
def ref(tmp_path):
    return _results(tmp_path / "ref")


class TestCompareDirs:
    def test_compare_dirs_identical_has_no_changes(self, ref, tmp_path):
        result = compare_dirs(ref, _results(tmp_path / "new"))
        assert not result.changed
        assert result.files == [
            "stats/v_avg/bca.csv",
            "stats/v_avg/kruskal.csv",
            "tables/table4.csv",
        ]

    def test_compare_dirs_changed_value_is_reported(self, ref, tmp_path):
        def bump(df):
            df.loc[2, "v_avg"] = 0.3195

        new = _results(tmp_path / "new", {"tables/table4.csv": bump})
        (c,) = compare_dirs(ref, new).changes
        assert (c.file, c.row, c.column) == (
            "tables/table4.csv",
            "shc_learned",
            "v_avg",
        )
        assert c.diff == pytest.approx(0.0005)

    def test_compare_dirs_tiny_float_noise_is_not_a_change(self, ref, tmp_path):
        def noise(df):
            df.loc[0, "v_avg"] *= 1 + 1e-12

        new = _results(tmp_path / "new", {"tables/table4.csv": noise})
        assert not compare_dirs(ref, new).changed

    def test_compare_dirs_bootstrap_bound_tolerance_is_tight_and_loosens(
        self, ref, tmp_path
    ):
        def jitter(df):
            df.loc[0, "lower"] *= 1.02
            df.loc[1, "upper"] *= 0.99

        new = _results(tmp_path / "new", {"stats/v_avg/bca.csv": jitter})
        changed = compare_dirs(ref, new)
        assert {c.column for c in changed.changes} == {"lower", "upper"}
        assert not compare_dirs(ref, new, bootstrap_rtol=0.05).changed
        # the loosened tolerance is the Monte-Carlo columns' alone
        assert not compare_dirs(ref, new, bootstrap_rtol=0.05, rtol=0).changed

    def test_compare_dirs_mean_is_compared_exactly(self, ref, tmp_path):
        def shift(df):
            df.loc[0, "mean"] *= 1.001

        new = _results(tmp_path / "new", {"stats/v_avg/bca.csv": shift})
        changes = compare_dirs(ref, new, bootstrap_rtol=0.05).changes
        assert [c.column for c in changes] == ["mean"]

    def test_compare_dirs_nan_equals_nan(self, tmp_path):
        df = BCA.copy()
        df["mean"] = float("nan")
        ref = _write(tmp_path / "ref", {"bca.csv": df})
        new = _write(tmp_path / "new", {"bca.csv": df})
        assert not compare_dirs(ref, new).changed

    def test_compare_dirs_row_and_column_changes(self, ref, tmp_path):
        def alter(df):
            return df.drop(index=3).rename(columns={"cot": "cot_overall"})

        new = _results(tmp_path / "new", {"tables/table4.csv": alter})
        changes = compare_dirs(ref, new).changes
        described = {(c.row, c.column, c.reference, c.new) for c in changes}
        assert ("(all)", "cot", "column", "(missing)") in described
        assert ("(all)", "cot_overall", "(missing)", "column") in described
        assert ("serpenoid", "(row)", "row", "(missing)") in described

    def test_compare_dirs_table_without_text_key_uses_row_number(self, ref, tmp_path):
        def alter(df):
            df.loc[0, "df"] = 5

        new = _results(tmp_path / "new", {"stats/v_avg/kruskal.csv": alter})
        (c,) = compare_dirs(ref, new).changes
        assert (c.row, c.column, c.reference, c.new) == ("row 1", "df", "4", "5")

    def test_compare_dirs_text_cell_change(self, ref, tmp_path):
        def alter(df):
            df.loc[1, "reason"] = "constant data"

        new = _results(tmp_path / "new", {"stats/v_avg/bca.csv": alter})
        (c,) = compare_dirs(ref, new).changes
        assert (c.reference, c.new, c.diff) == ("", "constant data", None)

    def test_compare_dirs_missing_directory_raises(self, ref, tmp_path):
        with pytest.raises(ReportDiffError, match="not found"):
            compare_dirs(ref, tmp_path / "nope")
        with pytest.raises(ReportDiffError, match="not found"):
            compare_dirs(tmp_path / "nope", ref)

    def test_compare_dirs_file_missing_from_new_is_a_change(self, ref, tmp_path):
        new = _results(tmp_path / "new")
        (new / "tables" / "table4.csv").unlink()
        (c,) = compare_dirs(ref, new).changes
        assert (c.file, c.row, c.reference, c.new) == (
            "tables/table4.csv",
            "(file)",
            "file",
            "(missing)",
        )

    def test_compare_dirs_new_tree_without_any_reference_file_raises(
        self, ref, tmp_path
    ):
        _write(tmp_path / "other", {"x.csv": KRUSKAL})
        with pytest.raises(ReportDiffError, match="none of the 3 files"):
            compare_dirs(ref, tmp_path / "other")

    def test_compare_dirs_empty_reference_raises(self, tmp_path):
        (tmp_path / "ref").mkdir()
        with pytest.raises(ReportDiffError, match="no CSV"):
            compare_dirs(tmp_path / "ref", tmp_path)

    @pytest.mark.parametrize(
        ("text", "match"),
        [
            ("", "empty file"),
            ("a,b\n1,2,3\n", "line 2 has 3 fields, the header 2"),
            ("a,b\n\xff,1\n", "not UTF-8"),
        ],
    )
    def test_compare_dirs_unreadable_csv_raises(self, ref, tmp_path, text, match):
        new = _results(tmp_path / "new")
        (new / "tables" / "table4.csv").write_bytes(text.encode("latin-1"))
        with pytest.raises(ReportDiffError, match=match):
            compare_dirs(ref, new)

    @pytest.mark.parametrize(
        "tolerance", ["rtol", "bootstrap_rtol", "p_tol", "image_tol"]
    )
    @pytest.mark.parametrize("value", [math.inf, -math.inf, math.nan, -1e-9])
    def test_compare_dirs_bad_tolerance_raises(self, ref, tolerance, value):
        with pytest.raises(ReportDiffError, match=f"{tolerance} must be a finite"):
            compare_dirs(ref, ref, **{tolerance: value})


class TestCompareTables:
    def test_compare_tables_duplicate_keys_are_numbered(self):
        ref = _table("k,x\na,1\na,2")
        new = _table("k,x\na,1\na,3")
        (c,) = compare_tables("t.csv", ref, new)
        assert c.row == "a #2"

    def test_compare_tables_key_is_the_shortest_unique_text_prefix(self):
        ref = _table("g_a,g_b,label,z\na,b,x,1\na,c,x,2\nb,c,y,3")
        new = _table("g_a,g_b,label,z\na,b,x,1\na,c,w,2\nb,c,y,3")
        (c,) = compare_tables("t.csv", ref, new)
        assert (c.row, c.column, c.reference, c.new) == ("a / c", "label", "x", "w")

    def test_compare_tables_reordered_rows_is_one_change(self):
        ref = _table("k,x\na,1\nb,2\nc,3")
        new = _table("k,x\nb,2\na,1\nc,3")
        (c,) = compare_tables("t.csv", ref, new)
        assert (c.row, c.column) == ("(rows)", "(row order)")
        assert (c.reference, c.new) == ("from #1: a, b, c", "from #1: b, a, c")

    def test_compare_tables_reordered_keyless_rows(self):
        ref = _table("x,y\n1,2\n3,4\n5,6")
        new = _table("x,y\n3,4\n1,2\n5,6")
        (c,) = compare_tables("t.csv", ref, new)
        assert (c.column, c.new) == ("(row order)", "row 1, row 2 moved")

    def test_compare_tables_reordered_columns(self):
        ref = _table("k,x,y\na,1,2")
        new = _table("k,y,x\na,2,1")
        (c,) = compare_tables("t.csv", ref, new)
        assert (c.row, c.column, c.reference, c.new) == (
            "(header)",
            "(column order)",
            "from #2: x, y",
            "from #2: y, x",
        )

    @pytest.mark.parametrize(
        ("ref", "new"),
        [
            ("holds", "holds "),
            ("holds", " holds"),
            ("", "None"),
            ("", "nan"),
            ("nan", "NaN"),
            ("0.5", "0.5 "),
            ("1", "1_0"),
        ],
    )
    def test_compare_tables_text_is_exact(self, ref, new):
        a = ("k", "v"), [["a", ref]]
        b = ("k", "v"), [["a", new]]
        (c,) = compare_tables("t.csv", (list(a[0]), a[1]), (list(b[0]), b[1]))
        assert (c.reference, c.new, c.diff) == (ref, new, None)

    @pytest.mark.parametrize(
        ("ref", "new", "changed"),
        [
            ("1", "1.0", False),  # the same number
            ("0.0", "-0.0", False),
            ("1e-13", "0", True),  # no absolute tolerance
            ("0.1", "0.10000000001", False),  # 1e-10 relative
            ("0.1", "0.1000000002", True),  # 2e-9 relative
        ],
    )
    def test_compare_tables_numbers_relative(self, ref, new, changed):
        tables = [(["k", "v"], [["a", x]]) for x in (ref, new)]
        assert bool(compare_tables("t.csv", *tables)) is changed

    @pytest.mark.parametrize(
        ("ref", "new", "changed"),
        [
            ("2.7e-42", "5e-13", True),  # issue 28
            ("2.7e-42", "2.7000000001e-42", False),  # 1.6e-11 decades
            ("0.05", "0.0500000002", True),  # 1.7e-9 decades
            ("1e-310", "0", False),  # both below the floor
            ("0", "0.0", False),
            ("0", "1e-299", True),
            ("1e-310", "1e-299", True),
            ("-0.5", "-0.6", True),  # not a p-value: a number, no floor
            ("-0.5", "-0.5000000000001", False),
        ],
    )
    def test_compare_tables_p_values_on_a_log_scale(self, ref, new, changed):
        tables = [(["group", "p_adj"], [["a", x]]) for x in (ref, new)]
        assert bool(compare_tables("t.csv", *tables)) is changed

    def test_compare_tables_p_value_change_is_shown_in_decades(self):
        tables = [(["p"], [[x]]) for x in ("1e-40", "1e-12")]
        (c,) = compare_tables("kruskal.csv", *tables)
        assert (c.diff, c.unit) == (pytest.approx(28.0), "log10")
        text = format_markdown(
            type("R", (), {"files": ["k"], "changes": [c], "changed": True})()
        )
        assert "| 28 (log10) |" in text

    @pytest.mark.parametrize(
        ("column", "expected"),
        [
            ("p", True),
            ("p_adj", True),
            ("pvalue", True),
            ("p_value", True),
            ("pval", True),
            ("cot_kruskal_p", True),
            ("p_value_adjusted", True),
            ("alpha", False),
            ("power", False),
            ("n_per_group", False),
            ("sampling_p_note", False),
        ],
    )
    def test_is_p_column(self, column, expected):
        assert is_p_column(column) is expected


class TestFormat:
    def test_format_markdown_names_the_change(self, ref, tmp_path):
        def bump(df):
            df.loc[2, "v_avg"] = 0.4

        result = compare_dirs(
            ref, _results(tmp_path / "n", {"tables/table4.csv": bump})
        )
        text = format_markdown(result)
        assert "| file | row | column | reference | new |" in text
        assert (
            "| tables/table4.csv | shc_learned | v_avg | 0.319 | 0.4 | 0.081 |" in text
        )

    def test_format_markdown_quotes_whitespace_and_empty_text(self, ref, tmp_path):
        def alter(df):
            df.loc[0, "reason"] = "none "

        result = compare_dirs(
            ref, _results(tmp_path / "n", {"stats/v_avg/bca.csv": alter})
        )
        assert '| serpenoid | reason | "" | "none " |  |' in format_markdown(result)

    def test_format_markdown_no_change(self, ref):
        assert format_markdown(compare_dirs(ref, ref)).startswith("No changes in 3")

    @pytest.mark.parametrize(
        ("file", "column", "expected"),
        [
            ("stats/v_avg/bca.csv", "lower", True),
            ("stats/cot/bca.csv", "upper", True),
            ("tables/table5.csv", "cot_lower", True),
            ("tables/table5.csv", "v_upper", True),
            ("tables/table5.csv", "v_upper_mcse", True),
            ("replicates/table5.csv", "v_lower", True),
            ("replicates/1/table5.csv", "cot_upper", True),
            ("stats/v_avg/bca.csv", "lower_mcse", True),
            ("stats/cot/bca.csv", "mean", False),
            ("stats/cot/dunn.csv", "lower", False),
            ("stats/cot/dunn.csv", "upper", False),
            ("tables/table5.csv", "v_lower_paper", False),
            ("replicates/table5_spread.csv", "pi_lower", False),
            ("tables/table4.csv", "cot_after_1s", False),
        ],
    )
    def test_is_monte_carlo_follows_what_the_column_is(self, file, column, expected):
        assert is_monte_carlo(file, column) is expected


class TestText:
    def test_compare_text_shows_the_first_differing_lines(self):
        ref = "a\nb\nc\nd\n"
        new = "a\nB\nc\nd\ne\n"
        changes = compare_text("x.md", ref, new)
        assert [(c.row, c.reference, c.new) for c in changes] == [
            ("line 2", "b", "B"),
            ("line 5 (new)", "(missing)", "e"),
        ]

    def test_compare_text_counts_the_rest(self):
        ref = "\n".join(str(i) for i in range(20))
        new = "\n".join(f"{i}!" for i in range(20))
        changes = compare_text("x.md", ref, new)
        assert len(changes) == MAX_TEXT_LINES + 1
        assert changes[-1].new == f"{20 - MAX_TEXT_LINES} more differing lines"

    def test_compare_text_trailing_space_is_a_change(self):
        (c,) = compare_text("x.md", "| a | holds |\n", "| a | holds | \n")
        assert (c.row, c.new) == ("line 1", "| a | holds | ")


class TestExclusions:
    def test_every_exclusion_has_a_reason(self):
        assert all(len(reason) > 20 for _, reason in EXCLUDED)
        assert len({p for p, _ in EXCLUDED}) == len(EXCLUDED)

    @pytest.mark.parametrize(
        ("rel", "expected"),
        [
            ("runs.parquet", True),
            ("uneven/shc_lu/shard0_series.parquet", True),
            ("figures/fig09.pdf", True),
            ("tables/table4.tex", True),
            ("config/3dd17ff1da88.yaml", True),
            ("learning/weights.json", True),
            ("stats/.tmp-12-ab/bca.csv", True),
            (".snakemake_timestamp", True),
            ("bends/table.csv", True),
            ("sensitivity/summary.md", True),
            ("readings/low_drag/tables/table4.csv", True),
            ("videos/uneven.gif", True),
            ("FINGERPRINT", True),
            ("fidelity.md", False),
            ("tables/table4.md", False),
            ("replicates/0/claims.csv", False),
            ("replicates/table5.csv", False),
            ("figures/fig09.png", False),
            ("stats/config/x.csv", False),  # config/ is the root's folder only
            ("learning/iterations.csv", False),
        ],
    )
    def test_is_excluded(self, rel, expected):
        assert is_excluded(rel) is expected

    def test_mirrored_files_prunes_excluded_folders(self, tmp_path):
        for rel in (
            "a.csv",
            "b.md",
            "runs.parquet",
            "config/x.yaml",
            "bends/t.csv",
            "s/.tmp-1/c.csv",
            "s/d.png",
        ):
            (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
            (tmp_path / rel).write_text("x")
        assert mirrored_files(tmp_path) == ["a.csv", "b.md", "s/d.png"]


def _png(path: Path, pixels) -> Path:
    """Write ``pixels`` (H, W, 3 or 4 in [0, 1]) as a PNG."""
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray((np.asarray(pixels) * 255).round().astype(np.uint8)).save(path)
    return path


def _figure(shift: float = 0.0, width: int = 40):
    """A white 30 x ``width`` figure with a black bar, moved down by ``shift`` of its
    height (a changed curve)."""
    img = np.ones((30, width, 3))
    row = 10 + round(shift * 30)
    img[row : row + 6, 5:35] = 0.0
    return img


class TestFigures:
    def test_identical_figure_is_no_change(self, ref, tmp_path):
        _png(ref / "figures/fig09.png", _figure())
        new = _results(tmp_path / "new")
        _png(new / "figures/fig09.png", _figure())
        result = compare_dirs(ref, new)
        assert "figures/fig09.png" in result.files and not result.changed

    def test_changed_figure_is_reported_with_its_window_difference(self, ref, tmp_path):
        _png(ref / "figures/fig09.png", _figure())
        new = _results(tmp_path / "new")
        _png(new / "figures/fig09.png", _figure(shift=0.4))
        (c,) = compare_dirs(ref, new).changes
        assert (c.file, c.row) == ("figures/fig09.png", "(image)")
        # the bar left rows 10-15 for rows 22-27: the 16 x 16 window over rows 10-25
        # holds 6 + 4 rows of 16 changed pixels (R, G and B alike)
        assert c.diff == pytest.approx(10 * 16 / 256)
        assert c.column == "16x16 px window (R at x 5-20, y 10-25)"
        assert not compare_dirs(ref, new, image_tol=0.7).changed

    def test_window_is_the_figure_when_it_is_smaller(self, tmp_path):
        a, b = np.ones((8, 10, 3)), np.ones((8, 10, 3))
        b[0, 0] = 0.0
        (c,) = compare_images(
            "f.png", _png(tmp_path / "a.png", a), _png(tmp_path / "b.png", b)
        )
        assert c.diff == pytest.approx(1 / 80)

    def test_figure_of_another_size_is_a_change(self, ref, tmp_path):
        _png(ref / "figures/fig09.png", _figure())
        new = _results(tmp_path / "new")
        _png(new / "figures/fig09.png", _figure(width=41))
        (c,) = compare_dirs(ref, new).changes
        assert (c.column, c.reference, c.new) == ("size", "40x30 px", "41x30 px")

    def test_figure_of_another_mode_is_a_change(self, tmp_path):
        rgb = _figure()
        rgba = np.concatenate([rgb, np.ones((30, 40, 1))], axis=2)
        a, b = _png(tmp_path / "a.png", rgb), _png(tmp_path / "b.png", rgba)
        (c,) = compare_images("f.png", a, b)
        assert (c.column, c.reference, c.new) == ("mode", "RGB", "RGBA")

    def test_alpha_only_change_is_a_change(self, tmp_path):
        rgba = np.concatenate([_figure(), np.ones((30, 40, 1))], axis=2)
        holed = rgba.copy()
        holed[0:4, 0:4, 3] = 0.0
        a, b = _png(tmp_path / "a.png", rgba), _png(tmp_path / "b.png", holed)
        (c,) = compare_images("f.png", a, b)
        assert c.column.startswith(f"{IMAGE_WINDOW}x{IMAGE_WINDOW} px window (A at")
        assert c.diff == pytest.approx(16 / 256)

    def test_new_figure_and_missing_figure(self, ref, tmp_path):
        new = _results(tmp_path / "new")
        _png(new / "figures/fig04.png", _figure())
        (c,) = compare_dirs(ref, new).changes
        assert (c.file, c.row, c.new) == ("figures/fig04.png", "(file)", "file")
        _png(ref / "figures/fig05.png", _figure())
        changes = compare_dirs(ref, new).changes
        assert ("figures/fig05.png", "(missing)") in {(c.file, c.new) for c in changes}

    def test_unreadable_figure_is_unusable_input(self, ref, tmp_path):
        _png(ref / "figures/fig09.png", _figure())
        new = _results(tmp_path / "new")
        (new / "figures").mkdir()
        (new / "figures/fig09.png").write_bytes(b"not a png")
        with pytest.raises(ReportDiffError, match="as an image"):
            compare_dirs(ref, new)

    def test_cli_reports_a_changed_figure(self, ref, tmp_path, capsys):
        _png(ref / "figures/fig09.png", _figure())
        new = _results(tmp_path / "new")
        _png(new / "figures/fig09.png", _figure(shift=0.4))
        assert main(["report-diff", str(ref), str(new)]) == 1
        assert "figures/fig09.png | (image)" in capsys.readouterr().out
        assert main(["report-diff", str(ref), str(new), "--image-tol", "0.7"]) == 0


class TestExact:
    def test_exact_diff_names_the_files(self, ref, tmp_path):
        new = _results(tmp_path / "new")
        (new / "tables/table4.csv").write_text(
            (new / "tables/table4.csv").read_text().replace("0.284", "0.2840")
        )
        (new / "notes.md").write_text("x\n")
        _png(new / "figures/fig09.png", _figure())  # PNG bytes are not compared
        result = exact_diff(ref, new)
        assert [(c.file, c.column) for c in result.changes] == [
            ("notes.md", "only in new"),
            ("tables/table4.csv", "bytes differ"),
        ]
        # table4's numbers are the same: report-diff names only the files of one side
        changes = compare_dirs(ref, new, rtol=0).changes
        assert {c.file for c in changes} == {"figures/fig09.png", "notes.md"}

    def test_cli_exact_exit_codes(self, ref, tmp_path, capsys):
        new = _results(tmp_path / "new")
        assert main(["report-diff", "--exact", str(ref), str(new)]) == 0
        assert "3 CSV and Markdown files byte-identical" in capsys.readouterr().out
        (new / "stats/v_avg/kruskal.csv").unlink()
        assert main(["report-diff", "--exact", str(ref), str(new)]) == 1
        out = capsys.readouterr().out
        assert "stats/v_avg/kruskal.csv: only in reference" in out

    def test_cli_exact_and_update_exclude_each_other(self, ref, capsys):
        with pytest.raises(SystemExit) as exit_:
            main(["report-diff", "--exact", "--update", str(ref), str(ref)])
        assert exit_.value.code == 2


class TestUpdate:
    def test_update_reference_copies_and_prunes(self, tmp_path):
        new = _results(tmp_path / "results")
        (new / "runs.parquet").write_bytes(b"x")
        (new / "fidelity.md").write_text("Summary\n")
        _write(new, {"replicates/0/claims.csv": KRUSKAL})
        ref = _write(
            tmp_path / "ref", {"tables/old.csv": KRUSKAL, "old/x.csv": KRUSKAL}
        )
        actions = update_reference(ref, new)
        assert {"removed tables/old.csv", "removed old/x.csv"} <= set(actions)
        assert mirrored_files(ref) == [
            "fidelity.md",
            "replicates/0/claims.csv",
            "stats/v_avg/bca.csv",
            "stats/v_avg/kruskal.csv",
            "tables/table4.csv",
        ]
        assert not (ref / "old").exists() and not (ref / "runs.parquet").exists()
        assert not compare_dirs(ref, new).changed
        assert not exact_diff(ref, new).changed

    def test_update_copies_power_and_figures(self, tmp_path):
        new = _results(tmp_path / "results")
        _write(new, {"stats/power.csv": KRUSKAL})
        _png(new / "figures/fig09.png", _figure())
        ref = _png(tmp_path / "ref" / "figures/fig99.png", _figure()).parents[1]
        actions = update_reference(ref, new)
        assert {"copied stats/power.csv", "copied figures/fig09.png"} <= set(actions)
        assert "removed figures/fig99.png" in actions
        assert not compare_dirs(ref, new).changed

    def test_update_writes_nothing_when_a_target_cannot_be_written(self, tmp_path):
        new = _results(tmp_path / "results")
        ref = tmp_path / "ref"
        (ref / "tables/table4.csv").mkdir(parents=True)  # a directory in the way
        with pytest.raises(ReportDiffError, match="table4.csv"):
            update_reference(ref, new)
        assert [p.relative_to(ref).as_posix() for p in ref.rglob("*")] == [
            "tables",
            "tables/table4.csv",
        ]

    def test_update_without_csv_raises(self, tmp_path):
        (tmp_path / "results").mkdir()
        (tmp_path / "results" / "a.md").write_text("x")
        with pytest.raises(ReportDiffError, match="no CSV"):
            update_reference(tmp_path / "ref", tmp_path / "results")
        assert not (tmp_path / "ref").exists()


class TestCli:
    def test_cli_identical_exits_0(self, ref, tmp_path, capsys):
        assert main(["report-diff", str(ref), str(_results(tmp_path / "n"))]) == 0
        assert "No changes" in capsys.readouterr().out

    def test_cli_changed_exits_1_and_names_it(self, ref, tmp_path, capsys):
        def bump(df):
            df.loc[1, "cot"] = 0.5

        new = _results(tmp_path / "n", {"tables/table4.csv": bump})
        assert main(["report-diff", str(ref), str(new)]) == 1
        out = capsys.readouterr().out
        assert "tables/table4.csv" in out and "shc_anguilliform" in out
        assert "| cot | 0.072 | 0.5 |" in out

    def test_cli_bootstrap_option_loosens_the_bounds(self, ref, tmp_path):
        def jitter(df):
            df.loc[0, "upper"] *= 1.01

        new = _results(tmp_path / "n", {"stats/v_avg/bca.csv": jitter})
        assert main(["report-diff", str(ref), str(new)]) == 1
        assert (
            main(["report-diff", str(ref), str(new), "--bootstrap-rtol", "0.02"]) == 0
        )

    def test_cli_rtol_option_loosens_exact_columns(self, ref, tmp_path):
        def bump(df):
            df.loc[0, "cot"] *= 1.001

        new = _results(tmp_path / "n", {"tables/table4.csv": bump})
        assert main(["report-diff", str(ref), str(new)]) == 1
        assert main(["report-diff", str(ref), str(new), "--rtol", "0.01"]) == 0

    def test_cli_p_tol_option_loosens_p_values(self, ref, tmp_path):
        def bump(df):
            df.loc[0, "p"] = 2.7e-31

        new = _results(tmp_path / "n", {"stats/v_avg/kruskal.csv": bump})
        assert main(["report-diff", str(ref), str(new)]) == 1
        assert main(["report-diff", str(ref), str(new), "--p-tol", "1.01"]) == 0

    @pytest.mark.parametrize(
        "option", ["--rtol", "--bootstrap-rtol", "--p-tol", "--image-tol"]
    )
    @pytest.mark.parametrize(
        "value", ["x", "-1", "inf", "-inf", "Infinity", "nan", "1e999", ""]
    )
    def test_cli_bad_tolerance_is_one_line(self, ref, tmp_path, capsys, option, value):
        """Issue 29: an infinite tolerance would switch the comparison off."""
        with pytest.raises(SystemExit) as exit_:
            main(["report-diff", str(ref), str(ref), f"{option}={value}"])
        assert exit_.value.code == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith(f"shcsnake report-diff: error: argument {option}"), err
        assert len(err.splitlines()) == 1 and "usage" not in err

    def test_cli_missing_dir_exits_2(self, ref, tmp_path, capsys):
        assert main(["report-diff", str(ref), str(tmp_path / "missing")]) == 2
        assert "missing" in capsys.readouterr().err

    def test_cli_update_then_diff_exits_0(self, tmp_path, capsys):
        new = _results(tmp_path / "results")
        ref = tmp_path / "reference"
        assert main(["report-diff", str(ref), str(new), "--update"]) == 0
        assert "copied tables/table4.csv" in capsys.readouterr().out
        assert main(["report-diff", str(ref), str(new)]) == 0


def test_tolerances_default_and_checked():
    assert Tolerances().rtol == 1e-9
    with pytest.raises(ReportDiffError, match="p_tol must be a finite"):
        Tolerances(p_tol=math.inf)


# --- tampering of a copy of reports/reference (issue 28 §4) ------------------------


def _rows(path: Path) -> list[list[str]]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.reader(f))


def _write_rows(path: Path, rows: list[list[str]]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as f:
        csv.writer(f, lineterminator="\n").writerows(rows)


def _set(path: Path, row: int, column: str, value: str) -> str:
    """Set data row ``row`` (0-based) of ``column``; returns the old text."""
    rows = _rows(path)
    j = rows[0].index(column)
    old, rows[row + 1][j] = rows[row + 1][j], value
    _write_rows(path, rows)
    return old


def _draw(path: Path, draw) -> None:
    from PIL import Image, ImageDraw

    with Image.open(path) as image:
        image.load()
        im = image.copy()
    draw(ImageDraw.Draw(im), im)
    im.save(path, compress_level=0)


@pytest.fixture
def trees(tmp_path):
    ref, new = tmp_path / "ref", tmp_path / "new"
    shutil.copytree(REFERENCE, ref)
    shutil.copytree(REFERENCE, new)
    return ref, new


@pytest.fixture
def diff(trees, capsys):
    """Run report-diff on the two trees: (exit code, stdout)."""

    def run(*options: str) -> tuple[int, str]:
        capsys.readouterr()
        code = main(["report-diff", str(trees[0]), str(trees[1]), *options])
        return code, capsys.readouterr().out

    return run


def _positions(size: tuple[int, int], box: int) -> list[tuple[int, int]]:
    """Top-left corners of a ``box``-px square near the corners and at the centre."""
    w, h = size
    return [(3, 3), ((w - box) // 2, (h - box) // 2), (w - box - 3, h - box - 3)]


def test_self_comparison_passes(diff):
    code, out = diff()
    assert code == 0 and out.startswith("No changes"), out
    code, out = diff("--exact")
    assert code == 0 and "byte-identical" in out, out


def test_last_bit_change_is_tiny_and_exact_mode_names_it(trees, diff):
    """The AVX-512 differences of issue 28 (a Šidák p printed with 17 digits moving in
    its last bit): within tolerance, and a byte difference for --exact."""
    path = trees[1] / "fidelity.csv"
    rows = _rows(path)
    j = rows[0].index("ours")
    i = next(i for i, r in enumerate(rows[1:]) if len(r[j]) >= 17 and "e" not in r[j])
    old = rows[i + 1][j]
    new = repr(math.nextafter(float(old), math.inf))
    assert new != old
    _set(path, i, "ours", new)
    code, out = diff()
    assert code == 0 and out.startswith("No changes"), out
    code, out = diff("--exact")
    assert (code, out.splitlines()[1:]) == (1, ["fidelity.csv: bytes differ"]), out
    code, out = diff("--rtol", "0")
    assert code == 1 and f"| ours | {old} | {new} |" in out, out


def test_fig09_black_box_with_red_label(trees, diff):
    def tamper(d, im):
        d.rectangle([700, 300, 750, 350], fill="black")  # 51 x 51 px
        d.text((700, 355), "TAMPERED 0.123 m/s", fill="red")

    _draw(trees[1] / "figures/fig09.png", tamper)
    code, out = diff()
    assert code == 1 and "figures/fig09.png" in out, out


@pytest.mark.parametrize("where", [0, 1, 2])
def test_16px_box_anywhere_on_every_figure(trees, diff, where):
    for name in FIGURES:
        path = trees[1] / "figures" / name

        def tamper(d, im):
            x, y = _positions(im.size, 16)[where]
            d.rectangle([x, y, x + 15, y + 15], fill=(255, 0, 255))

        _draw(path, tamper)
    code, out = diff()
    assert code == 1
    assert [n for n in FIGURES if f"figures/{n}" not in out] == []


@pytest.mark.parametrize("where", [0, 1, 2])
def test_short_text_label_anywhere_on_every_figure(trees, diff, where):
    for name in FIGURES:
        path = trees[1] / "figures" / name

        def tamper(d, im):
            x, y = _positions(im.size, 16)[where]
            patch = np.asarray(im.convert("L").crop((x, y, x + 16, y + 16)))
            ink = "black" if patch.mean() > 127 else "white"
            d.text((x, y), "0.1", fill=ink)

        _draw(path, tamper)
    code, out = diff()
    assert code == 1
    assert [n for n in FIGURES if f"figures/{n}" not in out] == []


def test_alpha_hole(trees, diff):
    def tamper(d, im):
        alpha = np.asarray(im.getchannel("A")).copy()
        alpha[300:316, 700:716] = 0
        from PIL import Image

        im.putalpha(Image.fromarray(alpha))

    _draw(trees[1] / "figures/fig09.png", tamper)
    code, out = diff()
    assert code == 1 and "figures/fig09.png" in out, out


def test_alpha_whole_figure_half_transparent(trees, diff):
    _draw(trees[1] / "figures/fig05.png", lambda d, im: im.putalpha(128))
    code, out = diff()
    assert code == 1 and "figures/fig05.png" in out, out


def test_mode_rgb_instead_of_rgba(trees, diff):
    from PIL import Image

    path = trees[1] / "figures/fig04.png"
    with Image.open(path) as im:
        rgb = im.convert("RGB")
    rgb.save(path, compress_level=0)
    code, out = diff()
    assert code == 1 and "figures/fig04.png" in out and "mode" in out, out


def test_reordered_rows(trees, diff):
    path = trees[1] / "tables/table4.csv"
    rows = _rows(path)
    rows[1], rows[2] = rows[2], rows[1]
    _write_rows(path, rows)
    code, out = diff()
    assert code == 1 and "row order" in out, out


def test_reordered_columns(trees, diff):
    path = trees[1] / "tables/table4.csv"
    rows = [[r[0], r[1], r[3], r[2], *r[4:]] for r in _rows(path)]
    _write_rows(path, rows)
    code, out = diff()
    assert code == 1 and "column order" in out, out


def test_trailing_space_in_a_verdict(trees, diff):
    old = _set(trees[1] / "fidelity.csv", 0, "verdict", "")
    _set(trees[1] / "fidelity.csv", 0, "verdict", old + " ")
    code, out = diff()
    assert code == 1 and f'| verdict | {old} | "{old} " |' in out, out


@pytest.mark.parametrize("missing", ["None", "nan", "NA"])
def test_empty_against_missing(trees, diff, missing):
    path = trees[1] / "fidelity.csv"
    rows = _rows(path)
    j = rows[0].index("note")
    i = next(i for i, r in enumerate(rows[1:]) if r[j] == "")
    _set(path, i, "note", missing)
    code, out = diff()
    assert code == 1 and "note" in out, out


def _markdown(path: Path, verdict: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(
        "Summary: 2 holds\n\n| id | verdict |\n|---|---|\n"
        f"| ow.lu.v_comparable | {verdict} |\n| ow.lu.cot1_better | holds |\n",
        encoding="utf-8",
    )


def test_markdown_only_in_new(trees, diff):
    _markdown(trees[1] / "fidelity.md", "fails")
    code, out = diff()
    assert code == 1 and "fidelity.md" in out, out


def test_markdown_only_in_reference(trees, diff):
    _markdown(trees[0] / "tables/table4.md", "fails")
    code, out = diff()
    assert code == 1 and "tables/table4.md" in out, out


@pytest.mark.parametrize(
    "name", ["fidelity.md", "tables/table4.md", "tables/table5.md"]
)
def test_markdown_verdict_changed(trees, diff, name):
    _markdown(trees[0] / name, "fails")
    _markdown(trees[1] / name, "holds")
    code, out = diff()
    assert code == 1 and name in out, out


@pytest.mark.parametrize("rel", ["replicates/table5.csv", "replicates/0/claims.csv"])
def test_csv_outside_the_old_patterns_only_in_new(trees, diff, rel):
    (trees[0] / rel).unlink(missing_ok=True)
    (trees[1] / rel).parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(REFERENCE / "tables/table5.csv", trees[1] / rel)
    code, out = diff()
    assert code == 1 and rel in out, out


@pytest.mark.parametrize(
    ("rel", "column"),
    [("stats/v_avg/bca.csv", "lower"), ("tables/table5.csv", "v_lower")],
)
def test_bca_bound_moved_4_percent(trees, diff, rel, column):
    path = trees[1] / rel
    old = float(_set(path, 0, column, ""))
    _set(path, 0, column, repr(old * 1.04))
    code, out = diff()
    assert code == 1 and column in out, out


@pytest.mark.parametrize(
    ("rel", "column"), [("stats/cot/kruskal.csv", "p"), ("stats/cot/dunn.csv", "p_adj")]
)
def test_p_value_from_2_7e_42_to_5e_13(trees, diff, rel, column):
    _set(trees[0] / rel, 0, column, "2.7e-42")
    _set(trees[1] / rel, 0, column, "5e-13")
    code, out = diff()
    assert code == 1 and rel in out, out
