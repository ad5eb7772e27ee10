"""Tables 4 and 5, ours beside the paper's, and the energy accounts, as CSV, Markdown
and LaTeX.

Table 4: obstacle-free swimming (§3.1): average velocity, overall COT, COT after 1 s.
Table 5: uneven channels (§3.3): progress categories (% of valid runs) and the 95 % BCa
intervals of COT and velocity, each bound with its Monte-Carlo error and no more digits
than that error supports.
Energy: the mean of each energy account (:mod:`shcsnake.energy`) per experiment and
controller, and the mean power (account / duration), beside the motor power that the
paper's Tables 4 and 5 imply (:func:`energy_table`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from shcsnake import controller_label, layout
from shcsnake.io import write_text_atomic
from shcsnake.progress import progress_percentages
from shcsnake.stats import format_with_error, round_to_error

__all__ = [
    "ENERGY_DISPLAY",
    "PAPER_GRAVITY",
    "PAPER_MASS",
    "PAPER_TABLE4",
    "PAPER_TABLE5",
    "energy_display",
    "energy_table",
    "format_latex",
    "format_markdown",
    "table4",
    "table5",
    "table5_display",
    "write_table",
]

# Table 4 of the paper: (average velocity m/s, overall COT, COT after t = 1 s)
PAPER_TABLE4 = {
    "serpenoid": (0.284, 0.126, 0.097),
    "shc_lu": (0.281, 0.088, 0.087),
    "shc_anguilliform": (0.166, 0.072, 0.072),
    "shc_learned": (0.319, 0.102, 0.101),
}
TABLE4_ORDER = tuple(PAPER_TABLE4)
TABLE4_COLUMNS = ("v_avg", "cot", "cot_after_1s")

# Table 5 of the paper: continual, intermittent, ceased (%), COT CI, velocity CI
PAPER_TABLE5 = {
    "serpenoid": (5, 10, 85, 6.54, 9.05, 0.036, 0.043),
    "serpenoid_T": (62, 14, 25, 0.89, 1.48, 0.072, 0.082),
    "shc_lu": (6.6, 15, 79, 4.86, 7.17, 0.040, 0.050),
    "shc_lu_T": (45, 20, 34, 1.68, 3.24, 0.079, 0.096),
    "shc_learned_T": (45, 27, 27, 1.48, 2.73, 0.091, 0.106),
}
#: The rows of Tables 4 and 5 are the paper's: a controller of the config that is not
#: in them (no paper values) is left out of the tables.
TABLE5_ORDER = tuple(PAPER_TABLE5)
TABLE5_COLUMNS = (
    "continual_pct",
    "intermittent_pct",
    "ceased_pct",
    "cot_lower",
    "cot_upper",
    "v_lower",
    "v_upper",
)


def table4(runs: pd.DataFrame) -> pd.DataFrame:
    """Table 4 from open-water run rows; controllers without a run read ``pending``."""
    ow = runs[runs["experiment"] == "open_water"]
    rows = []
    for c in TABLE4_ORDER:
        pv, pc, pc1 = PAPER_TABLE4[c]
        r = ow[ow["controller"].astype(str) == c]
        if len(r):
            r = r.iloc[0]
            ours: list[Any] = [r["v_avg"], r["cot"], r["cot_after_1s"], r["status"]]
        else:
            ours = ["pending", "pending", "pending", "pending"]
        rows.append(
            {
                "controller": c,
                "label": controller_label(c),
                "v_avg": ours[0],
                "v_avg_paper": pv,
                "cot": ours[1],
                "cot_paper": pc,
                "cot_after_1s": ours[2],
                "cot_after_1s_paper": pc1,
                "status": ours[3],
            }
        )
    return pd.DataFrame(rows)


#: The BCa bounds of Table 5: column → (metric of ``shcsnake stats``, bound).
TABLE5_BOUNDS = {
    "cot_lower": ("cot", "lower"),
    "cot_upper": ("cot", "upper"),
    "v_lower": ("v_avg", "lower"),
    "v_upper": ("v_avg", "upper"),
}


def _bound(bca: pd.DataFrame, c: str, bound: str) -> tuple[float, float]:
    """(BCa bound, its Monte-Carlo error) of group ``c``; NaN where absent."""
    r = bca[bca["group"].astype(str) == c]
    if not len(r):
        return np.nan, np.nan
    err = f"{bound}_mcse"
    return float(r[bound].iloc[0]), float(r[err].iloc[0]) if err in r else np.nan


def table5(
    runs: pd.DataFrame, bca_cot: pd.DataFrame, bca_v: pd.DataFrame
) -> pd.DataFrame:
    """Table 5 from uneven-channel run rows and the BCa intervals of ``shcsnake stats``.

    Each BCa bound is rounded to the decimals its Monte-Carlo error supports
    (:func:`shcsnake.stats.round_to_error`; unrounded when ``bca.csv`` has no error)
    and its error, to two significant digits, is in the column ``<bound>_mcse``.
    """
    un = runs[runs["experiment"] == "uneven"]
    pct = progress_percentages(runs, TABLE5_ORDER)
    bca = {"cot": bca_cot, "v_avg": bca_v}
    rows = []
    for c in TABLE5_ORDER:
        row = {
            "controller": c,
            "label": controller_label(c),
            "n_channels": int((un["controller"].astype(str) == c).sum()),
            "n_valid": int(pct.loc[c, "n"]),
            "continual_pct": pct.loc[c, "continual"],
            "intermittent_pct": pct.loc[c, "intermittent"],
            "ceased_pct": pct.loc[c, "ceased"],
        }
        errors = {}
        for col, (value, bound) in TABLE5_BOUNDS.items():
            b, e = _bound(bca[value], c, bound)
            row[col] = round_to_error(b, e)
            errors[f"{col}_mcse"] = float(f"{e:.2g}") if np.isfinite(e) else np.nan
        row |= errors
        paper = dict(zip(TABLE5_COLUMNS, PAPER_TABLE5[c], strict=True))
        row |= {f"{k}_paper": paper[k] for k in TABLE5_COLUMNS}
        rows.append(row)
    return pd.DataFrame(rows)


def table5_display(df: pd.DataFrame) -> pd.DataFrame:
    """Table 5 for reading (Markdown, LaTeX): each bound as ``value ± MC error``."""
    out = df.copy()
    for col in TABLE5_BOUNDS:
        out[col] = [
            format_with_error(v, e)
            for v, e in zip(df[col], df[f"{col}_mcse"], strict=True)
        ]
    return out.drop(columns=[f"{col}_mcse" for col in TABLE5_BOUNDS])


# ---- the energy accounts ------------------------------------------------------------

#: G and m_total of Eq. (20) as the paper gives them (SPEC §5), for the motor power
#: its tables imply.
PAPER_GRAVITY = 9.81  # m/s²
PAPER_MASS = 3.44  # kg


def _mean(values: Any) -> float:
    """Mean of the finite values, exactly rounded (math.fsum: the same on any host);
    NaN when there are none."""
    v = [float(x) for x in values if math.isfinite(float(x))]
    return math.fsum(v) / len(v) if v else float("nan")


def _paper_cot_v(experiment: str, controller: str) -> tuple[float, float]:
    """The paper's mean COT and velocity: Table 4's values in open water, the
    midpoints of Table 5's 95 % intervals in the uneven channels; NaN elsewhere."""
    if experiment == "open_water" and controller in PAPER_TABLE4:
        v, cot, _ = PAPER_TABLE4[controller]
        return cot, v
    if experiment == "uneven" and controller in PAPER_TABLE5:
        p = dict(zip(TABLE5_COLUMNS, PAPER_TABLE5[controller], strict=True))
        return (p["cot_lower"] + p["cot_upper"]) / 2, (p["v_lower"] + p["v_upper"]) / 2
    return float("nan"), float("nan")


def _order(col: pd.Series) -> list[str]:
    """The labels of a column in its categorical order (else order of appearance)."""
    if isinstance(col.dtype, pd.CategoricalDtype):
        present = set(col.dropna().astype(str))
        return [str(c) for c in col.cat.categories if str(c) in present]
    return list(dict.fromkeys(col.dropna().astype(str)))


def energy_table(runs: pd.DataFrame) -> pd.DataFrame:
    """The energy accounts per experiment and controller (runs with status ``ok``).

    For each account A of :data:`shcsnake.energy.COLUMNS` (J, the work done on the
    robot, so a sink is negative): ``A``, its mean over the runs, and ``A_w``, the
    mean power A / duration (W). Then Eq. (20)'s numerator Σ |u φ̇| dt over the
    whole run (``e_eq20`` = e_motor_pos − e_motor_neg, and ``e_eq20_w``) and over the
    COT window (``e_eq20_window``: energy_end − energy_first, from t_start in the
    uneven channels; ``e_eq20_window_w``, each run's divided by its window); the
    mean COT and velocity and the power they imply, ``eq20_implied_w`` =
    COT · G · m_total · v (G, m_total: :data:`PAPER_GRAVITY`, :data:`PAPER_MASS`);
    and the same of the paper (``paper_cot``, ``paper_v``: Table 4 in open water,
    the midpoints of Table 5's intervals in the uneven channels),
    ``paper_eq20_implied_w`` and ``paper_eq20_implied`` (J, over our run's duration:
    the paper's motor work per run, with its mean velocity × duration as the
    distance). The accounts need the run rows' energy columns (runs made before
    them have none: a one-line ``ValueError``).
    """
    from shcsnake import energy  # numba's import only where the accounts are read

    need = ["experiment", "controller", "status", "duration", *energy.COLUMNS]
    missing = [c for c in need if c not in runs.columns]
    if missing:
        raise ValueError(
            f"runs lack the energy accounts' columns: {', '.join(missing)} (runs made "
            "before the accounts existed: simulate them again)"
        )
    ok = runs[runs["status"].astype(str) == "ok"]
    g, m = PAPER_GRAVITY, PAPER_MASS
    rows = []
    for exp in _order(ok["experiment"]):
        e_runs = ok[ok["experiment"].astype(str) == exp]
        for c in _order(e_runs["controller"]):
            r = e_runs[e_runs["controller"].astype(str) == c]
            dur = r["duration"].to_numpy(float)
            row: dict[str, Any] = {
                "experiment": exp,
                "controller": c,
                "label": controller_label(c),
                "n_runs": len(r),
                "duration": _mean(dur),
            }
            for a in energy.COLUMNS:
                row[a] = _mean(r[a])
            for a in energy.COLUMNS:
                row[f"{a}_w"] = _mean(r[a].to_numpy(float) / dur)
            eq20 = r["e_motor_pos"].to_numpy(float) - r["e_motor_neg"].to_numpy(float)
            row["e_eq20"] = _mean(eq20)
            row["e_eq20_w"] = _mean(eq20 / dur)
            if {"energy_end", "energy_first", "t_end", "t_first"} <= set(r.columns):
                win = r["energy_end"].to_numpy(float) - r["energy_first"].to_numpy(
                    float
                )
                span = r["t_end"].to_numpy(float) - r["t_first"].to_numpy(float)
                row["e_eq20_window"] = _mean(win)
                row["e_eq20_window_w"] = _mean(win / span)
            row["cot_mean"] = _mean(r["cot"]) if "cot" in r else float("nan")
            row["v_mean"] = _mean(r["v_avg"]) if "v_avg" in r else float("nan")
            row["eq20_implied_w"] = row["cot_mean"] * g * m * row["v_mean"]
            p_cot, p_v = _paper_cot_v(exp, c)
            row["paper_cot"] = p_cot
            row["paper_v"] = p_v
            row["paper_eq20_implied_w"] = p_cot * g * m * p_v
            row["paper_eq20_implied"] = row["paper_eq20_implied_w"] * row["duration"]
            rows.append(row)
    return pd.DataFrame(rows)


#: The columns of the energy table's Markdown and LaTeX (mean power, W): column of
#: :func:`energy_table` → heading.
ENERGY_DISPLAY = {
    "e_motor_pos_w": "motor +",
    "e_motor_neg_w": "motor −",
    "e_motor_w": "motor net",
    "e_drag_w": "drag",
    "e_added_mass_w": "added mass",
    "e_wall_damping_w": "wall damping",
    "e_wall_spring_w": "wall spring",
    "e_stiction_w": "stiction",
    "e_stiction_implicit_w": "stiction (implicit)",
    "e_kinetic_friction_w": "kinetic friction",
    "e_residual_w": "residual",
    "e_eq20_w": "Eq. 20 Σ|uφ̇|",
    "e_eq20_window_w": "Eq. 20, COT window",
    "eq20_implied_w": "COT·G·m·v",
    "paper_eq20_implied_w": "paper COT·G·m·v",
}


def energy_display(df: pd.DataFrame) -> pd.DataFrame:
    """The energy table for reading: mean powers (W) of the main accounts."""
    cols = [c for c in ENERGY_DISPLAY if c in df.columns]
    out = df[["experiment", "label", "n_runs", *cols]].rename(columns=ENERGY_DISPLAY)
    return out.rename(columns={"label": "controller", "n_runs": "n"})


def _fmt(v: Any) -> str:
    if isinstance(v, float | np.floating):
        if not np.isfinite(v):
            return "—"
        return f"{v:.4g}" if abs(v) < 1000 else f"{v:.0f}"
    return str(v)


def _md_cell(text: str) -> str:
    """``text`` as one Markdown table cell: a ``|`` in it escaped (``Σ\\|uφ̇\\|``), so
    it does not end the cell."""
    return text.replace("|", r"\|")


def format_markdown(df: pd.DataFrame, title: str = "") -> str:
    """``df`` as a Markdown table (under ``## title`` when given); a ``|`` in a heading
    or a cell is escaped (the CSV keeps the names as they are)."""
    head = "| " + " | ".join(_md_cell(str(c)) for c in df.columns) + " |"
    sep = "|" + "|".join("---" for _ in df.columns) + "|"
    body = [
        "| " + " | ".join(_md_cell(_fmt(v)) for v in row) + " |"
        for row in df.itertuples(index=False)
    ]
    text = "\n".join([head, sep, *body]) + "\n"
    return (f"## {title}\n\n" if title else "") + text


def format_latex(df: pd.DataFrame, caption: str = "") -> str:
    cols = [c.replace("_", r"\_") for c in df.columns]
    lines = [
        r"\begin{table}[ht]",
        r"\centering",
        r"\begin{tabular}{" + "l" * len(cols) + "}",
        r"\hline",
        " & ".join(cols) + r" \\",
        r"\hline",
    ]
    for row in df.itertuples(index=False):
        lines.append(" & ".join(_fmt(v).replace("_", r"\_").replace("—", "--") for v in row)
                     + r" \\")  # fmt: skip
    lines += [r"\hline", r"\end{tabular}"]
    if caption:
        lines.append(r"\caption{" + caption + "}")
    lines.append(r"\end{table}")
    return "\n".join(lines) + "\n"


def write_table(
    df: pd.DataFrame,
    out_dir: str | Path,
    name: str,
    title: str,
    display: pd.DataFrame | None = None,
) -> list[Path]:
    """Write ``name``.csv, .md and .tex atomically into ``out_dir``.

    The CSV holds ``df``; Markdown and LaTeX show ``display`` when given (e.g.
    :func:`table5_display`), else ``df``.
    """
    out = Path(out_dir)
    csv = df.to_csv(index=False, float_format="%.6g", lineterminator="\n")
    shown = df if display is None else display
    return [
        write_text_atomic(out / layout.table_file(name, "csv"), csv),
        write_text_atomic(
            out / layout.table_file(name, "md"), format_markdown(shown, title)
        ),
        write_text_atomic(
            out / layout.table_file(name, "tex"), format_latex(shown, title)
        ),
    ]
