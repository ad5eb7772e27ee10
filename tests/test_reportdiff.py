"""Tests of shcsnake.reportdiff and ``shcsnake report-diff``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from shcsnake.cli import main
from shcsnake.reportdiff import (
    ReportDiffError,
    compare_dirs,
    compare_tables,
    format_markdown,
    is_monte_carlo,
    update_reference,
)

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
        result = compare_dirs(ref, new)
        assert len(result.changes) == 1
        c = result.changes[0]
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

    def test_compare_dirs_bootstrap_bound_within_tolerance(self, ref, tmp_path):
        def jitter(df):
            df.loc[0, "lower"] *= 1.02
            df.loc[1, "upper"] *= 0.99

        new = _results(tmp_path / "new", {"stats/v_avg/bca.csv": jitter})
        assert not compare_dirs(ref, new).changed
        changed = compare_dirs(ref, new, bootstrap_rtol=0.001)
        assert {c.column for c in changed.changes} == {"lower", "upper"}

    def test_compare_dirs_bootstrap_bound_beyond_tolerance(self, ref, tmp_path):
        def shift(df):
            df.loc[0, "lower"] = 0.05

        new = _results(tmp_path / "new", {"stats/v_avg/bca.csv": shift})
        (c,) = compare_dirs(ref, new).changes
        assert (c.row, c.column) == ("serpenoid", "lower")

    def test_compare_dirs_mean_is_compared_exactly(self, ref, tmp_path):
        def shift(df):
            df.loc[0, "mean"] *= 1.001

        new = _results(tmp_path / "new", {"stats/v_avg/bca.csv": shift})
        assert [c.column for c in compare_dirs(ref, new).changes] == ["mean"]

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
        assert c.new == "constant data" and c.diff is None

    def test_compare_dirs_missing_directory_raises(self, ref, tmp_path):
        with pytest.raises(ReportDiffError, match="not found"):
            compare_dirs(ref, tmp_path / "nope")
        with pytest.raises(ReportDiffError, match="not found"):
            compare_dirs(tmp_path / "nope", ref)

    def test_compare_dirs_missing_file_raises(self, ref, tmp_path):
        new = _results(tmp_path / "new")
        (new / "tables" / "table4.csv").unlink()
        with pytest.raises(ReportDiffError, match="table4.csv"):
            compare_dirs(ref, new)

    def test_compare_dirs_empty_reference_raises(self, tmp_path):
        (tmp_path / "ref").mkdir()
        with pytest.raises(ReportDiffError, match="no CSV"):
            compare_dirs(tmp_path / "ref", tmp_path)

    def test_compare_dirs_unreadable_csv_raises(self, ref, tmp_path):
        new = _results(tmp_path / "new")
        (new / "tables" / "table4.csv").write_text("")
        with pytest.raises(ReportDiffError, match="table4.csv"):
            compare_dirs(ref, new)

    def test_compare_tables_duplicate_keys_are_numbered(self):
        df = pd.DataFrame({"k": ["a", "a"], "x": ["1", "2"]})
        new = pd.DataFrame({"k": ["a", "a"], "x": ["1", "3"]})
        (c,) = compare_tables("t.csv", df, new)
        assert c.row == "a #2"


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
            ("stats/v_avg/bca.csv", "lower_mcse", True),
            ("stats/cot/bca.csv", "mean", False),
            ("stats/cot/dunn.csv", "lower", False),
            ("stats/cot/dunn.csv", "upper", False),
            ("tables/table5.csv", "v_lower_paper", False),
            ("tables/table4.csv", "cot_after_1s", False),
        ],
    )
    def test_is_monte_carlo_follows_what_the_column_is(self, file, column, expected):
        assert is_monte_carlo(file, column) is expected

    @pytest.mark.parametrize(
        ("rel", "frame", "column", "factor"),
        [
            ("stats/cot/dunn.csv", "dunn", "upper", 1.045),
            ("tables/table5.csv", "table5", "v_lower_paper", 1.03),
        ],
    )
    def test_deterministic_bounds_get_the_exact_tolerance(
        self, tmp_path, rel, frame, column, factor
    ):
        df = {
            "dunn": pd.DataFrame(
                {"group_a": ["a"], "group_b": ["b"], "lower": [1.0], "upper": [2.0]}
            ),
            "table5": pd.DataFrame(
                {
                    "controller": ["serpenoid"],
                    "v_lower": [0.03],
                    "v_lower_paper": [0.036],
                }
            ),
        }[frame]
        ref = _write(tmp_path / "ref", {rel: df})
        df = df.copy()
        df[column] *= factor
        (c,) = compare_dirs(ref, _write(tmp_path / "new", {rel: df})).changes
        assert c.column == column


def _png(path: Path, pixels) -> Path:
    """Write ``pixels`` (H, W, 3 in [0, 1]) as a PNG."""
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


class TestNewFilesAndFigures:
    """Issue 23: a CSV only the new results have, and figures (PNG)."""

    def test_csv_only_in_new_is_a_change(self, ref, tmp_path):
        new = _results(tmp_path / "new")
        _write(new, {"stats/power.csv": KRUSKAL, "sensitivity/x.csv": KRUSKAL})
        result = compare_dirs(ref, new)
        assert [(c.file, c.row, c.new) for c in result.changes] == [
            (
                "stats/power.csv",
                "(file)",
                "file",
            )  # not sensitivity/: not a reference kind
        ]
        assert "stats/power.csv" in format_markdown(result)

    def test_identical_figure_is_no_change(self, ref, tmp_path):
        _png(ref / "figures/fig09.png", _figure())
        new = _results(tmp_path / "new")
        _png(new / "figures/fig09.png", _figure())
        result = compare_dirs(ref, new)
        assert "figures/fig09.png" in result.files and not result.changed

    def test_changed_figure_is_reported_with_its_pixel_difference(self, ref, tmp_path):
        _png(ref / "figures/fig09.png", _figure())
        new = _results(tmp_path / "new")
        _png(new / "figures/fig09.png", _figure(shift=0.4))
        (c,) = compare_dirs(ref, new).changes
        assert (c.file, c.row) == ("figures/fig09.png", "(image)")
        # 2 x 6 rows x 30 columns of 30 x 40 pixels went from black to white or back
        assert c.diff == pytest.approx(2 * 6 * 30 / (30 * 40))
        assert not compare_dirs(ref, new, image_tol=0.5).changed

    def test_figure_of_another_size_is_a_change(self, ref, tmp_path):
        _png(ref / "figures/fig09.png", _figure())
        new = _results(tmp_path / "new")
        _png(new / "figures/fig09.png", _figure(width=41))
        (c,) = compare_dirs(ref, new).changes
        assert (c.column, c.reference, c.new) == ("size", "40x30 px", "41x30 px")

    def test_new_figure_and_missing_figure(self, ref, tmp_path):
        new = _results(tmp_path / "new")
        _png(new / "figures/fig04.png", _figure())
        (c,) = compare_dirs(ref, new).changes
        assert (c.file, c.row) == ("figures/fig04.png", "(file)")
        _png(ref / "figures/fig05.png", _figure())
        with pytest.raises(ReportDiffError, match="figures/fig05.png"):
            compare_dirs(ref, new)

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
        assert main(["report-diff", str(ref), str(new), "--image-tol", "0.5"]) == 0


class TestUpdate:
    def test_update_reference_copies_and_prunes(self, tmp_path):
        new = _results(tmp_path / "results")
        (new / "runs.parquet").write_bytes(b"x")
        ref = _write(tmp_path / "ref", {"tables/old.csv": KRUSKAL})
        actions = update_reference(ref, new)
        assert "removed tables/old.csv" in actions
        assert sorted(p.relative_to(ref).as_posix() for p in ref.rglob("*.csv")) == [
            "stats/v_avg/bca.csv",
            "stats/v_avg/kruskal.csv",
            "tables/table4.csv",
        ]
        assert not compare_dirs(ref, new).changed

    def test_update_copies_power_and_figures(self, tmp_path):
        new = _results(tmp_path / "results")
        _write(new, {"stats/power.csv": KRUSKAL})
        _png(new / "figures/fig09.png", _figure())
        ref = _png(tmp_path / "ref" / "figures/fig99.png", _figure()).parents[1]
        actions = update_reference(ref, new)
        assert {"copied stats/power.csv", "copied figures/fig09.png"} <= set(actions)
        assert "removed figures/fig99.png" in actions
        assert (ref / "stats/power.csv").is_file()
        assert not compare_dirs(ref, new).changed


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

    def test_cli_bootstrap_within_tolerance_exits_0(self, ref, tmp_path):
        def jitter(df):
            df.loc[0, "upper"] *= 1.01

        new = _results(tmp_path / "n", {"stats/v_avg/bca.csv": jitter})
        assert main(["report-diff", str(ref), str(new)]) == 0
        assert main(["report-diff", str(ref), str(new), "--bootstrap-rtol", "0"]) == 1

    def test_cli_rtol_option_loosens_exact_columns(self, ref, tmp_path):
        def bump(df):
            df.loc[0, "cot"] *= 1.001

        new = _results(tmp_path / "n", {"tables/table4.csv": bump})
        assert main(["report-diff", str(ref), str(new)]) == 1
        assert main(["report-diff", str(ref), str(new), "--rtol", "0.01"]) == 0

    @pytest.mark.parametrize("option", ["--rtol", "--bootstrap-rtol", "--image-tol"])
    @pytest.mark.parametrize("value", ["x", "-1"])
    def test_cli_bad_tolerance_is_one_line(self, ref, tmp_path, capsys, option, value):
        with pytest.raises(SystemExit) as exit_:
            main(["report-diff", str(ref), str(ref), option, value])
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
