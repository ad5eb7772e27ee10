"""Tables 4 and 5, ours beside the paper's, as CSV, Markdown and LaTeX.

Table 4: obstacle-free swimming (§3.1): average velocity, overall COT, COT after 1 s.
Table 5: uneven channels (§3.3): progress categories (% of valid runs) and the 95 % BCa
intervals of COT and velocity.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from shcsnake import CONTROLLER_LABELS, STUDY_CONTROLLERS
from shcsnake.io import write_text_atomic
from shcsnake.progress import progress_percentages

__all__ = [
    "PAPER_TABLE4",
    "PAPER_TABLE5",
    "format_latex",
    "format_markdown",
    "table4",
    "table5",
    "write_table",
]

LABELS = CONTROLLER_LABELS

# Table 4 of the paper: (average velocity m/s, overall COT, COT after t = 1 s)
PAPER_TABLE4 = {
    "serpenoid": (0.284, 0.126, 0.097),
    "shc_lu": (0.281, 0.088, 0.087),
    "shc_anguilliform": (0.166, 0.072, 0.072),
    "shc_learned": (0.319, 0.102, 0.101),
}
TABLE4_ORDER = ("serpenoid", "shc_lu", "shc_anguilliform", "shc_learned")
TABLE4_COLUMNS = ("v_avg", "cot", "cot_after_1s")

# Table 5 of the paper: continual, intermittent, ceased (%), COT CI, velocity CI
PAPER_TABLE5 = {
    "serpenoid": (5, 10, 85, 6.54, 9.05, 0.036, 0.043),
    "serpenoid_T": (62, 14, 25, 0.89, 1.48, 0.072, 0.082),
    "shc_lu": (6.6, 15, 79, 4.86, 7.17, 0.040, 0.050),
    "shc_lu_T": (45, 20, 34, 1.68, 3.24, 0.079, 0.096),
    "shc_learned_T": (45, 27, 27, 1.48, 2.73, 0.091, 0.106),
}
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
                "label": LABELS[c],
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


def table5(
    runs: pd.DataFrame, bca_cot: pd.DataFrame, bca_v: pd.DataFrame
) -> pd.DataFrame:
    """Table 5 from uneven-channel run rows and the BCa intervals of ``shcsnake stats``."""
    un = runs[runs["experiment"] == "uneven"]
    pct = progress_percentages(runs, STUDY_CONTROLLERS)
    rows = []
    for c in STUDY_CONTROLLERS:
        bc = bca_cot[bca_cot["group"].astype(str) == c]
        bv = bca_v[bca_v["group"].astype(str) == c]
        paper = dict(zip(TABLE5_COLUMNS, PAPER_TABLE5[c], strict=True))
        row = {
            "controller": c,
            "label": LABELS[c],
            "n_channels": int((un["controller"].astype(str) == c).sum()),
            "n_valid": int(pct.loc[c, "n"]),
            "continual_pct": pct.loc[c, "continual"],
            "intermittent_pct": pct.loc[c, "intermittent"],
            "ceased_pct": pct.loc[c, "ceased"],
            "cot_lower": bc["lower"].iloc[0] if len(bc) else np.nan,
            "cot_upper": bc["upper"].iloc[0] if len(bc) else np.nan,
            "v_lower": bv["lower"].iloc[0] if len(bv) else np.nan,
            "v_upper": bv["upper"].iloc[0] if len(bv) else np.nan,
        }
        for k in TABLE5_COLUMNS:
            row[f"{k}_paper"] = paper[k]
        rows.append(row)
    return pd.DataFrame(rows)


def _fmt(v: Any) -> str:
    if isinstance(v, float | np.floating):
        if not np.isfinite(v):
            return "—"
        return f"{v:.4g}" if abs(v) < 1000 else f"{v:.0f}"
    return str(v)


def format_markdown(df: pd.DataFrame, title: str = "") -> str:
    head = "| " + " | ".join(df.columns) + " |"
    sep = "|" + "|".join("---" for _ in df.columns) + "|"
    body = [
        "| " + " | ".join(_fmt(v) for v in row) + " |"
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
    df: pd.DataFrame, out_dir: str | Path, name: str, title: str
) -> list[Path]:
    """Write ``name``.csv, .md and .tex atomically into ``out_dir``."""
    out = Path(out_dir)
    csv = df.to_csv(index=False, float_format="%.6g", lineterminator="\n")
    return [
        write_text_atomic(out / f"{name}.csv", csv),
        write_text_atomic(out / f"{name}.md", format_markdown(df, title)),
        write_text_atomic(out / f"{name}.tex", format_latex(df, title)),
    ]
