"""The sensitivity study: which of the paper's claims hold under which reading.

Each *reading* of the paper's ambiguous words (``config/readings/<name>.yaml``, SPEC
§10) is run through the whole pipeline into its own results tree,
``results/readings/<name>/``, laid out like ``results/`` (``fidelity.csv``,
``tables/table4.csv``, ``tables/table5.csv``, ``stats/``, …). This module turns those
trees into

* the claims matrix (:func:`claims_matrix`): one row per claim and reading, with our
  value and the verdict of that reading's scorecard;
* a summary per reading (:func:`summary`): claims held, Table 4 errors, the mean
  absolute error of Table 5's progress categories against the paper's, and how many
  of our 95 % BCa intervals overlap the paper's;
* a Markdown report (:func:`format_markdown`) and a claims × readings heatmap
  (:func:`shcsnake.figures.sensitivity.plot_sensitivity`).

:func:`shcsnake.cli.sensitivity.write_sensitivity` writes all four (``claims.csv``,
``summary.csv``, ``summary.md``, ``heatmap.png`` and ``.pdf``) for ``shcsnake
sensitivity``: the writer sits in the command layer, beside the figure it draws, so
this module and :mod:`shcsnake.figures.sensitivity` do not import each other. The first reading given is the *reference* the others are compared with (flips,
change in claims held) unless another is named.

Nothing here recomputes a claim: each verdict is the one its own tree's scorecard gave,
so each reading is judged by the same rules (``results/fidelity.md``'s header).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from shcsnake import layout
from shcsnake.tables import TABLE4_COLUMNS

__all__ = [
    "CLAIM_COLUMNS",
    "SUMMARY_COLUMNS",
    "Reading",
    "SensitivityError",
    "ci_overlaps",
    "claims_matrix",
    "format_markdown",
    "parse_readings",
    "summary",
    "table4_errors",
    "table5_category_mae",
    "velocity_z",
]

CLAIM_COLUMNS = (
    "id",
    "section",
    "statement",
    "paper",
    "tolerance",
    "reading",
    "ours",
    "verdict",
    "sampling_verdict",
)
SUMMARY_COLUMNS = (
    "reading",
    "results",
    "claims",
    "holds",
    "fails",
    "n_a",
    "consistent",
    "inconsistent",
    "holds_vs_reference",
    "flips_vs_reference",
    "table4_mean_abs_error_pct",
    "table4_max_abs_error_pct",
    "table4_cells",
    "table5_category_mae_pp",
    "table5_category_cells",
    "ci_overlaps",
    "ci_compared",
)
VERDICTS = ("holds", "fails", "n/a")
#: verdict of a claim that a reading's scorecard does not list
ABSENT = "absent"
CATEGORY_COLUMNS = ("continual_pct", "intermittent_pct", "ceased_pct")
CI_COLUMNS = (("cot_lower", "cot_upper"), ("v_lower", "v_upper"))

_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]*")


class SensitivityError(ValueError):
    """Unusable input: a bad reading name, a missing tree or scorecard."""


@dataclass(frozen=True)
class Reading:
    """One reading: its name and its results tree."""

    name: str
    root: Path

    def path(self, *parts: str) -> Path:
        return self.root.joinpath(*parts)


def parse_readings(specs: Sequence[str]) -> list[Reading]:
    """``NAME=DIR`` strings → readings (names unique, each DIR with a ``fidelity.csv``).

    Raises
    ------
    SensitivityError
        A malformed or repeated name, or a DIR without ``fidelity.csv``.
    """
    out: list[Reading] = []
    for spec in specs:
        name, sep, root = spec.partition("=")
        if not sep or not root:
            raise SensitivityError(f"expected NAME=DIR, got {spec!r}")
        if not _NAME.fullmatch(name):
            raise SensitivityError(
                f"reading name {name!r}: letters, digits and _ . + - only"
            )
        if name in {r.name for r in out}:
            raise SensitivityError(f"reading {name!r} given twice")
        reading = Reading(name, Path(root))
        if not reading.path(layout.FIDELITY_CSV).is_file():
            raise SensitivityError(
                f"reading {name!r}: no scorecard {reading.path(layout.FIDELITY_CSV)}"
            )
        out.append(reading)
    if not out:
        raise SensitivityError("no readings given")
    return out


def _scorecard(reading: Reading) -> pd.DataFrame:
    """A tree's ``fidelity.csv``, every cell as its text (``ours`` exactly as written)."""
    path = reading.path(layout.FIDELITY_CSV)
    card = pd.read_csv(path, dtype=str, keep_default_na=False)
    missing = {"id", "verdict", "ours"} - set(card.columns)
    if missing:
        raise SensitivityError(f"{path}: no column(s) {sorted(missing)}")
    return card


def _optional_csv(path: Path) -> pd.DataFrame | None:
    return pd.read_csv(path) if path.is_file() else None


# ----------------------------------------------------------------------- the matrix


def claims_matrix(readings: Sequence[Reading]) -> pd.DataFrame:
    """One row per claim and reading (:data:`CLAIM_COLUMNS`), claims in scorecard order.

    A claim that a reading's scorecard does not list (another version of the claims)
    has verdict :data:`ABSENT` there; the claim's text comes from the first scorecard
    that lists it.
    """
    cards = {r.name: _scorecard(r) for r in readings}
    order: list[str] = []
    info: dict[str, dict[str, str]] = {}
    for card in cards.values():
        for row in card.to_dict("records"):
            if row["id"] not in info:
                order.append(row["id"])
                info[row["id"]] = row
    rows = []
    for cid in order:
        first = info[cid]
        for name, card in cards.items():
            hit = card[card["id"] == cid]
            ours = hit["ours"].iloc[0] if len(hit) else ""
            verdict = hit["verdict"].iloc[0] if len(hit) else ABSENT
            # the verdict over channel draws, where the tree's scorecard has one
            over = ABSENT
            if len(hit) and "sampling_verdict" in hit:
                over = hit["sampling_verdict"].iloc[0]
            rows.append(
                {
                    k: first.get(k, "")
                    for k in ("id", "section", "statement", "paper", "tolerance")
                }  # fmt: skip
                | {
                    "reading": name,
                    "ours": ours,
                    "verdict": verdict,
                    "sampling_verdict": over,
                }  # fmt: skip
            )
    return pd.DataFrame(rows, columns=list(CLAIM_COLUMNS))


def verdict_table(claims: pd.DataFrame, column: str = "verdict") -> pd.DataFrame:
    """Claims × readings table of verdicts (claim and reading order kept).

    ``column``: ``verdict`` (tolerance on the primary draw) or ``sampling_verdict``
    (over the channel draws).
    """
    ids = list(dict.fromkeys(claims["id"]))
    names = list(dict.fromkeys(claims["reading"]))
    if column not in claims:
        claims = claims.assign(**{column: ABSENT})
    wide = claims.pivot(index="id", columns="reading", values=column)
    return wide.reindex(index=ids, columns=names)


# --------------------------------------------------------------------- the summary


def table4_errors(table4: pd.DataFrame | None) -> tuple[float, float, int]:
    """(mean, max) of |ours − paper| / |paper| in % over Table 4's numeric cells, and
    how many cells that is (``pending`` or missing values are left out).

    Examples
    --------
    >>> t4 = pd.DataFrame({"v_avg": [0.3, "pending"], "v_avg_paper": [0.25, 0.3],
    ...                    "cot": [0.1, 0.1], "cot_paper": [0.1, 0.1],
    ...                    "cot_after_1s": [0.1, 0.1], "cot_after_1s_paper": [0.1, 0.1]})
    >>> [round(x, 9) for x in table4_errors(t4)]
    [4.0, 20.0, 5]
    """
    if table4 is None:
        return math.nan, math.nan, 0
    errors = []
    for col in TABLE4_COLUMNS:
        ours = pd.to_numeric(table4[col], errors="coerce").to_numpy(float)
        paper = table4[f"{col}_paper"].to_numpy(float)
        ok = np.isfinite(ours) & np.isfinite(paper) & (paper != 0)
        errors.append(100.0 * np.abs(ours[ok] - paper[ok]) / np.abs(paper[ok]))
    e = np.concatenate(errors)
    if not e.size:
        return math.nan, math.nan, 0
    return float(e.mean()), float(e.max()), int(e.size)


def table5_category_mae(table5: pd.DataFrame | None) -> tuple[float, int]:
    """Mean |ours − paper| of Table 5's progress categories (percentage points) over
    the defined cells, and their number.

    Examples
    --------
    >>> t5 = pd.DataFrame({"continual_pct": [50.0], "continual_pct_paper": [45],
    ...                    "intermittent_pct": [20.0], "intermittent_pct_paper": [20],
    ...                    "ceased_pct": [30.0], "ceased_pct_paper": [34]})
    >>> table5_category_mae(t5)
    (3.0, 3)
    """
    if table5 is None:
        return math.nan, 0
    ours = table5[list(CATEGORY_COLUMNS)].to_numpy(float)
    paper = table5[[f"{c}_paper" for c in CATEGORY_COLUMNS]].to_numpy(float)
    d = np.abs(ours - paper)[np.isfinite(ours) & np.isfinite(paper)]
    return (float(d.mean()) if d.size else math.nan), int(d.size)


def ci_overlaps(table5: pd.DataFrame | None) -> tuple[int, int]:
    """How many of our 95 % BCa intervals (COT and velocity, per controller) overlap the
    paper's, of how many with both intervals defined.

    Examples
    --------
    >>> t5 = pd.DataFrame({"cot_lower": [1.0], "cot_upper": [2.0],
    ...                    "cot_lower_paper": [1.9], "cot_upper_paper": [3.0],
    ...                    "v_lower": [0.1], "v_upper": [0.2],
    ...                    "v_lower_paper": [0.3], "v_upper_paper": [0.4]})
    >>> ci_overlaps(t5)
    (1, 2)
    """
    if table5 is None:
        return 0, 0
    hit = compared = 0
    for lo, hi in CI_COLUMNS:
        a, b = table5[lo].to_numpy(float), table5[hi].to_numpy(float)
        pa = table5[f"{lo}_paper"].to_numpy(float)
        pb = table5[f"{hi}_paper"].to_numpy(float)
        ok = np.isfinite(a) & np.isfinite(b) & np.isfinite(pa) & np.isfinite(pb)
        compared += int(ok.sum())
        hit += int(np.sum((a <= pb) & (pa <= b) & ok))
    return hit, compared


def velocity_z(spread: pd.DataFrame | None) -> dict[str, float]:
    """Per controller, how far our mean uneven-channel velocity lies from the paper's,
    in the paper's own standard errors: ``z = (m̄ − m_p) / (h_p / 1.96)``, with m̄ the
    mean over the channel draws of our BCa interval's midpoint, m_p the midpoint of the
    paper's interval and h_p its half-width (a 95 % interval is ±1.96 standard errors
    of the mean). ``replicates/table5_spread.csv`` holds both.

    Examples
    --------
    >>> spread = pd.DataFrame({"controller": ["a", "a"],
    ...                        "column": ["v_lower", "v_upper"],
    ...                        "paper": [0.10, 0.14], "mean": [0.05, 0.07]})
    >>> round(velocity_z(spread)["a"], 2)
    -5.88
    """
    if spread is None:
        return {}
    v = spread[spread["column"].isin(["v_lower", "v_upper"])]
    wide = v.pivot(index="controller", columns="column", values=["paper", "mean"])
    out = {}
    for c, row in wide.iterrows():
        lo_p, hi_p = float(row[("paper", "v_lower")]), float(row[("paper", "v_upper")])
        ours = (float(row[("mean", "v_lower")]) + float(row[("mean", "v_upper")])) / 2
        se = (hi_p - lo_p) / 2 / 1.96
        out[str(c)] = (ours - (lo_p + hi_p) / 2) / se if se > 0 else math.nan
    return out


def summary(
    readings: Sequence[Reading],
    claims: pd.DataFrame | None = None,
    reference: str | None = None,
) -> pd.DataFrame:
    """One row per reading, :data:`SUMMARY_COLUMNS`.

    ``holds_vs_reference`` and ``flips_vs_reference`` (claims whose verdict differs)
    compare with the ``reference`` reading (default: the first).
    """
    if claims is None:
        claims = claims_matrix(readings)
    names = [r.name for r in readings]
    reference = reference or names[0]
    if reference not in names:
        raise SensitivityError(f"reference {reference!r} is not a reading")
    verdicts = verdict_table(claims)
    counts = {n: verdicts[n].value_counts() for n in names}
    over = verdict_table(claims, "sampling_verdict")
    over_counts = {n: over[n].value_counts() for n in names}
    rows = []
    zs = {
        r.name: velocity_z(_optional_csv(r.path(layout.REPLICATE_SPREAD)))
        for r in readings
    }
    z_cols = [f"v_z.{c}" for c in dict.fromkeys(c for z in zs.values() for c in z)]
    for r in readings:
        t4 = _optional_csv(r.path(layout.table("table4", "csv")))
        t5 = _optional_csv(r.path(layout.table("table5", "csv")))
        mean4, max4, n4 = table4_errors(t4)
        mae5, n5 = table5_category_mae(t5)
        overlap, compared = ci_overlaps(t5)
        c = counts[r.name]
        rows.append(
            {
                "reading": r.name,
                "results": str(r.root),
                "claims": int((verdicts[r.name] != ABSENT).sum()),
                "holds": int(c.get("holds", 0)),
                "fails": int(c.get("fails", 0)),
                "n_a": int(c.get("n/a", 0)),
                "consistent": int(over_counts[r.name].get("consistent", 0)),
                "inconsistent": int(over_counts[r.name].get("inconsistent", 0)),
                "holds_vs_reference": int(c.get("holds", 0))
                - int(counts[reference].get("holds", 0)),
                "flips_vs_reference": int(
                    (verdicts[r.name] != verdicts[reference]).sum()
                ),
                "table4_mean_abs_error_pct": mean4,
                "table4_max_abs_error_pct": max4,
                "table4_cells": n4,
                "table5_category_mae_pp": mae5,
                "table5_category_cells": n5,
                "ci_overlaps": overlap,
                "ci_compared": compared,
                **{f"v_z.{c}": z for c, z in zs[r.name].items()},
            }
        )
    # then one column v_z.<controller> per uneven controller (velocity_z)
    return pd.DataFrame(rows, columns=[*SUMMARY_COLUMNS, *z_cols])


# -------------------------------------------------------------------- the report


def _num(v: float, fmt: str = ".3g") -> str:
    return (
        "—" if not (isinstance(v, int | float) and math.isfinite(v)) else f"{v:{fmt}}"
    )


def _md(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _cell(verdict: str, ours: str) -> str:
    from shcsnake.scorecard import format_cell

    mark = {"holds": "holds", "fails": "**fails**"}.get(verdict, verdict)
    if not ours:
        return mark
    try:
        text = format_cell(float(ours))
    except ValueError:
        text = format_cell(ours)
    return f"{mark} ({text})"


def format_markdown(
    claims: pd.DataFrame, summ: pd.DataFrame, reference: str | None = None
) -> str:
    """The study as Markdown: the summary table, the claims whose verdict depends on the
    reading (with ours under each), and the claims no reading reproduces."""
    names = list(summ["reading"])
    reference = reference or names[0]
    verdicts = verdict_table(claims)
    ours = claims.pivot(index="id", columns="reading", values="ours").reindex(
        index=verdicts.index, columns=names
    )
    info = claims.drop_duplicates("id").set_index("id")
    lines = [
        "# Sensitivity of the paper's claims to its readings",
        "",
        f"{len(names)} readings, {len(verdicts)} claims; every verdict is that "
        "reading's own scorecard (`fidelity.csv`), judged by the same rules. "
        f"Reference for the changes: `{reference}`. Generated by `shcsnake "
        "sensitivity`; do not edit by hand.",
        "",
        "## Summary",
        "",
        "`holds` / `fails` / `n/a`: each claim's tolerance on the primary channel "
        "draw; `consistent` / `inconsistent`: of the claims that fail it, those whose "
        "paper value lies / does not lie within our sampling distribution over the "
        "reading's channel draws (SPEC §11, docs/statistics.md).",
        "",
        "| reading | holds | fails | n/a | consistent | inconsistent | Δ holds | flips "
        "| Table 4 mean (max) abs. error, % | Table 5 category MAE, pp "
        "| BCa CIs overlapping the paper's |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for s in summ.itertuples(index=False):
        lines.append(
            f"| `{s.reading}` | {s.holds} | {s.fails} | {s.n_a} | {s.consistent} | "
            f"{s.inconsistent} | "
            f"{s.holds_vs_reference:+d} | {s.flips_vs_reference} | "
            f"{_num(s.table4_mean_abs_error_pct)} ({_num(s.table4_max_abs_error_pct)}) "
            f"| {_num(s.table5_category_mae_pp)} | {s.ci_overlaps} of {s.ci_compared} |"
        )
    lines += _z_section(summ)
    lines += _flip_section(verdicts, ours, info, names)
    lines += _never_section(verdicts, ours, info, names)
    return "\n".join(lines) + "\n"


def _z_section(summ: pd.DataFrame) -> list[str]:
    z_cols = [c for c in summ.columns if c.startswith("v_z.")]
    if not z_cols:
        return []
    head = " | ".join(f"`{c[4:]}`" for c in z_cols)
    lines = [
        "",
        "## Mean uneven-channel velocity against the paper",
        "",
        "z per controller: our BCa interval's midpoint (mean over the channel draws) "
        "minus the paper's, in the paper's standard errors (its half-width / 1.96; "
        "`shcsnake.sensitivity.velocity_z`).",
        "",
        f"| reading | {head} |",
        "|---|" + "---|" * len(z_cols),
    ]
    for _, s in summ.iterrows():
        cells = " | ".join(_num(s[c], "+.1f") for c in z_cols)
        lines.append(f"| `{s['reading']}` | {cells} |")
    return lines


def _paper(text: str) -> str:
    from shcsnake.scorecard import format_cell

    try:
        return format_cell(float(text))
    except ValueError:
        return format_cell(text)


def _claim_rows(ids, verdicts, ours, info, names) -> list[str]:
    head = "| id | statement | paper | " + " | ".join(f"`{n}`" for n in names) + " |"
    rows = [head, "|" + "---|" * (3 + len(names))]
    for cid in ids:
        cells = [_cell(verdicts.loc[cid, n], ours.loc[cid, n]) for n in names]
        rows.append(
            f"| `{cid}` | {_md(info.loc[cid, 'statement'])} | "
            f"{_paper(info.loc[cid, 'paper'])} | " + " | ".join(cells) + " |"
        )
    return rows


def _flip_section(verdicts, ours, info, names) -> list[str]:
    flips = verdicts.index[verdicts.nunique(axis=1) > 1]
    always = verdicts.index[(verdicts == "holds").all(axis=1)]
    out = [
        "",
        f"## Claims whose verdict depends on the reading ({len(flips)})",
        "",
        f"{len(always)} claims hold under every reading. Each cell: the verdict and our "
        "value under that reading.",
        "",
    ]
    return out + (_claim_rows(flips, verdicts, ours, info, names) if len(flips) else
                  ["None: every claim has the same verdict under every reading."])  # fmt: skip


def _never_section(verdicts, ours, info, names) -> list[str]:
    never = verdicts.index[(verdicts == "fails").all(axis=1)]
    out = [
        "",
        f"## Claims no reading reproduces ({len(never)})",
        "",
        "They fail under every reading studied.",
        "",
    ]
    return out + (_claim_rows(never, verdicts, ours, info, names) if len(never) else
                  ["None."])  # fmt: skip
