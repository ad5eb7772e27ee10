"""Fidelity scorecard: every number and claim of the paper's results, checked.

The paper's §3.1–3.3, its Discussion (§4) and Tables 4–5 are broken into *claims*. The
claims are data, ``data/claims.yaml``: each has an id, a section, a short statement, the
paper's value, the name and arguments of a metric (a function of
:mod:`shcsnake.claim_metrics` computing our value from the pipeline's tables) and a
check deciding whether the claim holds. :func:`load_claims` reads them into
:class:`Claim` records (:data:`CLAIMS`), :func:`scorecard` evaluates them on an
:class:`Inputs` (the files under ``results/``) and :func:`format_markdown` /
:func:`write_scorecard` render the result.

Verdicts: ``holds``, ``fails`` or ``n/a``. The rules are in :data:`RULES` and in the
header of the Markdown output. An undefined value of ours (NaN, e.g. a COT where the
robot made no progress) *fails*; a missing input is ``n/a``.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from shcsnake.claim_metrics import ALPHA, METRICS, Inputs, Missing, Ours
from shcsnake.io import write_text_atomic
from shcsnake.tables import (
    PAPER_TABLE4,
    PAPER_TABLE5,
    TABLE4_COLUMNS,
    TABLE5_COLUMNS,
)

__all__ = [
    "ALPHA",
    "CLAIMS",
    "COLUMNS",
    "Check",
    "Claim",
    "Inputs",
    "Missing",
    "Ours",
    "RULES",
    "SAMPLING_VERDICTS",
    "SECTIONS",
    "format_cell",
    "format_markdown",
    "load_claims",
    "sampling_counts",
    "scorecard",
    "summary_counts",
    "write_scorecard",
]

COLUMNS = (
    "id",
    "section",
    "statement",
    "paper",
    "ours",
    "diff_abs",
    "diff_pct",
    "tolerance",
    "verdict",
    "note",
)
#: Columns a row carries beyond :data:`COLUMNS` for the judgement over channel draws
#: (:mod:`shcsnake.replicates`): the test statistic behind a p-value, the count behind
#: a percentage of runs, and whether the claim read anything a draw changes.
DRAW_COLUMNS = ("statistic", "count_k", "count_n", "reads_draw")
#: ... and the verdict over draws, with its note (:func:`shcsnake.replicates.judge`).
SAMPLING_COLUMNS = ("sampling_verdict", "sampling_note")

RULES = (
    "A measured number holds when ours is within the row's tolerance of the paper's "
    "(`±10 %` relative, `±3` absolute, `±5 pp` percentage points, ...).",
    'A relative difference ("12.3 % faster") holds when ours has the same sign and, '
    "if a tolerance in pp is given, lies within it.",
    "A comparison or trend (`> 0`, `< 0`, `≥ 90 %`, `yes`) holds when our data satisfy "
    "it; `same sign` means ours points the same way as the paper's number.",
    f"A p-value holds when our test reaches the same conclusion at α = {ALPHA} as the "
    "paper's (both significant or both not); where the paper states a direction "
    '("more efficient"), a significant result must also have that direction '
    "(sign of the Dunn mean-rank difference). p-values get no difference columns.",
    "`n/a`: an input (file, experiment, controller, column) is missing. An undefined "
    "value of ours (NaN) *fails*.",
)

#: How a claim is judged over the replicated channel draws (SPEC §11).
SAMPLING_RULES = (
    "Over draws: a claim that holds on the primary draw *holds*. One that does not, "
    "and reads the uneven channels (their runs, statistics or walls), is *consistent* "
    "when the paper's value lies within our sampling distribution over the draws: "
    "Fisher's exact test (p ≥ 0.05) of our pooled runs against the paper's count for "
    "a percentage of runs or a count of valid runs; the paper's statistic (H, or the "
    "signed Dunn z recovered from its p) inside the 95 % prediction interval of ours "
    "for a test; the paper's number inside that prediction interval for any other "
    "number; the condition holding in at least one draw for a condition without a "
    "number. Otherwise, and for every failing claim that reads no channel, "
    "*inconsistent*.",
)


#: The verdicts over draws (:mod:`shcsnake.replicates`), in the order of the summary line.
SAMPLING_VERDICTS = ("holds", "consistent", "inconsistent", "n/a")


def _is_num(v: Any) -> bool:
    return isinstance(v, int | float | np.integer | np.floating) and not isinstance(
        v, bool
    )


def _finite(v: Any) -> bool:
    return _is_num(v) and math.isfinite(float(v))


# ----------------------------------------------------------------------------- checks


@dataclass(frozen=True)
class Check:
    """How a claim is decided: ``test(ours, paper) -> bool`` and its description."""

    tolerance: str
    test: Callable[[float, Any], bool]
    kind: str = "value"  # value | pval | flag

    # constructors -------------------------------------------------------------
    @staticmethod
    def rel(tol: float) -> Check:
        return Check(f"±{tol * 100:g} %", lambda o, p: abs(o - p) <= tol * abs(p))

    @staticmethod
    def abs(tol: float, unit: str = "") -> Check:
        return Check(f"±{tol:g}{unit}", lambda o, p: abs(o - p) <= tol + 1e-12)

    @staticmethod
    def sign(tol_pp: float | None = None) -> Check:
        def test(o: float, p: float) -> bool:
            same = o != 0 and np.sign(o) == np.sign(p)
            return bool(same and (tol_pp is None or abs(o - p) <= tol_pp))

        text = "same sign" if tol_pp is None else f"same sign, ±{tol_pp:g} pp"
        return Check(text, test)

    @staticmethod
    def above(thr: float, unit: str = "") -> Check:
        return Check(f"> {thr:g}{unit}", lambda o, p: o > thr)

    @staticmethod
    def below(thr: float, unit: str = "") -> Check:
        return Check(f"< {thr:g}{unit}", lambda o, p: o < thr)

    @staticmethod
    def at_least(thr: float, unit: str = "") -> Check:
        return Check(f"≥ {thr:g}{unit}", lambda o, p: o >= thr)

    @staticmethod
    def within(thr: float, unit: str = "") -> Check:
        return Check(f"|ours| ≤ {thr:g}{unit}", lambda o, p: abs(o) <= thr)

    @staticmethod
    def pval() -> Check:
        return Check(
            f"same conclusion at α = {ALPHA}",
            lambda o, p: (o < ALPHA) == (p < ALPHA),
            kind="pval",
        )

    @staticmethod
    def flag() -> Check:
        return Check("yes", lambda o, p: True, kind="flag")

    @staticmethod
    def from_spec(spec: str | Mapping[str, Any]) -> Check:
        """The check of a ``check:`` entry of ``claims.yaml``.

        ``"sign"``, ``"pval"``, ``"flag"``, or a mapping with one of ``rel``, ``abs``,
        ``sign``, ``above``, ``below``, ``at_least``, ``within`` (its threshold) and,
        where the check takes one, a ``unit``.

        Examples
        --------
        >>> Check.from_spec({"abs": 10, "unit": " pp"}).tolerance
        '±10 pp'
        >>> Check.from_spec("sign").test(-3.0, -10.31)
        True
        """
        if isinstance(spec, str):
            spec = {spec: None}
        spec = dict(spec)
        unit = spec.pop("unit", None)
        if len(spec) != 1 or next(iter(spec)) not in _CHECKS:
            raise ValueError(f"unknown check {spec!r} (one of {', '.join(_CHECKS)})")
        ((name, arg),) = spec.items()
        make = getattr(Check, name)
        args = [] if arg is None else [arg]
        return make(*args, unit) if unit is not None else make(*args)


_CHECKS = ("rel", "abs", "sign", "above", "below", "at_least", "within", "pval", "flag")


# ----------------------------------------------------------------------------- claims


@dataclass(frozen=True)
class Claim:
    """One number or statement of the paper and how to check it.

    ``metric`` names a function of :data:`shcsnake.claim_metrics.METRICS`, called as
    ``METRICS[metric](inputs, **args)``.
    """

    id: str
    section: str
    statement: str
    paper: Any
    metric: str
    check: Check
    args: Mapping[str, Any] = field(default_factory=dict)

    def ours(self, inp: Inputs) -> Any:
        """Our value: the claim's metric on ``inp`` (may raise :class:`Missing`)."""
        return METRICS[self.metric](inp, **self.args)

    def evaluate(self, inp: Inputs) -> dict[str, Any]:
        """One scorecard row (:data:`COLUMNS`): ours, the differences and the verdict."""
        row: dict[str, Any] = {
            "id": self.id,
            "section": self.section,
            "statement": self.statement,
            "paper": self.paper,
            "ours": None,
            "diff_abs": np.nan,
            "diff_pct": np.nan,
            "tolerance": self.check.tolerance,
            "verdict": "n/a",
            "note": "",
            "statistic": np.nan,
            "count_k": np.nan,
            "count_n": np.nan,
            "reads_draw": False,
        }
        inp.reads.clear()
        try:
            r = self.ours(inp)
        except Missing as exc:
            row["note"], row["reads_draw"] = str(exc), inp.reads_draw()
            return row
        except Exception as exc:  # a claim must never crash the scorecard
            row["note"] = f"error: {type(exc).__name__}: {exc}"
            row["reads_draw"] = inp.reads_draw()
            return row
        row["reads_draw"] = inp.reads_draw()
        if not isinstance(r, Ours):
            r = Ours(r)
        if r.statistic is not None:
            row["statistic"] = float(r.statistic)
        if r.count is not None:
            row["count_k"], row["count_n"] = (float(x) for x in r.count)
        v = float(r.value) if _is_num(r.value) else r.value
        row["ours"], row["note"] = v, r.note
        if self.check.kind == "flag":
            holds = bool(r.ok)
        elif not _finite(v):
            holds = False
            row["note"] = "; ".join(x for x in (r.note, "ours undefined") if x)
        else:
            holds = bool(self.check.test(v, self.paper)) and r.ok is not False
            if self._fragile(v, r.error, holds):
                row["note"] = "; ".join(
                    x for x in (r.note, "verdict within 2 Monte-Carlo errors") if x
                )
        if _finite(v) and _finite(self.paper) and self.check.kind != "pval":
            p = float(self.paper)
            row["diff_abs"] = v - p
            row["diff_pct"] = 100.0 * (v - p) / abs(p) if p != 0 else np.nan
        row["verdict"] = "holds" if holds else "fails"
        return row

    def _fragile(self, v: float, error: float | None, holds: bool) -> bool:
        """Whether ours ± 2 Monte-Carlo errors would change the verdict."""
        if error is None or not _finite(error) or self.check.kind != "value":
            return False
        return any(
            bool(self.check.test(v + d, self.paper)) != holds
            for d in (-2.0 * error, 2.0 * error)
        )


def _paper_cell(ref: Sequence[str], table: str) -> float:
    controller, column = ref
    if table == "table4":
        return PAPER_TABLE4[controller][TABLE4_COLUMNS.index(column)]
    return PAPER_TABLE5[controller][TABLE5_COLUMNS.index(column)]


def _paper_value(spec: Any) -> Any:
    """The paper's value of a ``paper:`` entry (a literal or a Table 4/5 cell)."""
    if not isinstance(spec, Mapping):
        return spec
    tables = [t for t in ("table4", "table5") if t in spec]
    if len(tables) != 1 or set(spec) - {"table4", "table5", "minus"}:
        raise ValueError(f"paper: expected a value or a table4/table5 cell, got {spec}")
    value = _paper_cell(spec[tables[0]], tables[0])
    if "minus" in spec:
        value = value - _paper_cell(spec["minus"], tables[0])
    return value


def _claim(entry: Mapping[str, Any], section: str) -> Claim:
    unknown = set(entry) - {"id", "statement", "paper", "metric", "args", "check"}
    cid = entry.get("id", "?")
    if unknown:
        raise ValueError(f"claim {cid}: unknown keys {sorted(unknown)}")
    if entry.get("metric") not in METRICS:
        raise ValueError(f"claim {cid}: unknown metric {entry.get('metric')!r}")
    args = dict(entry.get("args") or {})
    try:
        inspect.signature(METRICS[entry["metric"]]).bind(None, **args)
    except TypeError as exc:
        raise ValueError(
            f"claim {cid}: bad args for {entry['metric']}: {exc}"
        ) from None
    try:
        check = Check.from_spec(entry["check"])
        paper = _paper_value(entry["paper"])
    except (KeyError, ValueError) as exc:
        raise ValueError(f"claim {cid}: {exc}") from None
    return Claim(cid, section, str(entry["statement"]), paper, entry["metric"], check,
                 args)  # fmt: skip


def load_claims(
    path: str | Path | None = None,
) -> tuple[tuple[str, ...], tuple[Claim, ...]]:
    """The sections and claims of ``path`` (default: the packaged ``claims.yaml``).

    Returns
    -------
    (sections, claims)
        Section titles and claims, both in the file's order.

    Raises
    ------
    ValueError
        A malformed entry (unknown metric, arguments it does not take, unknown check,
        unknown table cell) or a repeated id; the message names the claim.
    """
    if path is None:
        text = resources.files("shcsnake").joinpath("data/claims.yaml").read_text()
    else:
        text = Path(path).read_text(encoding="utf-8")
    doc = yaml.safe_load(text)
    sections, claims = [], []
    for block in doc["sections"]:
        title = str(block["section"])
        sections.append(title)
        claims += [_claim(e, title) for e in block["claims"]]
    ids = [c.id for c in claims]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup or len(set(sections)) != len(sections):
        raise ValueError(
            f"repeated claim ids {dup} or sections in {path or 'claims.yaml'}"
        )
    return tuple(sections), tuple(claims)


SECTIONS, CLAIMS = load_claims()


# ---------------------------------------------------------------------------- outputs


def scorecard(inp: Inputs, claims: Sequence[Claim] = CLAIMS) -> pd.DataFrame:
    """Evaluate ``claims`` on ``inp``: one row per claim, columns :data:`COLUMNS`
    and :data:`DRAW_COLUMNS`."""
    return pd.DataFrame(
        [c.evaluate(inp) for c in claims], columns=[*COLUMNS, *DRAW_COLUMNS]
    )


def summary_counts(card: pd.DataFrame) -> dict[str, int]:
    v = card["verdict"].value_counts()
    return {k: int(v.get(k, 0)) for k in ("holds", "fails", "n/a")}


def format_cell(v: Any) -> str:
    """A scorecard value as Markdown text (numbers to 4 significant digits)."""
    if v is None:
        return "—"
    if isinstance(v, bool | np.bool_):
        return "yes" if v else "no"
    if _is_num(v):
        x = float(v)
        if not math.isfinite(x):
            return "NaN" if math.isnan(x) else ("∞" if x > 0 else "−∞")
        if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e5):
            return f"{x:.2g}"
        return f"{x:.4g}"
    return str(v).replace("|", "\\|").replace("\n", " ")


def sampling_counts(card: pd.DataFrame) -> dict[str, int]:
    """How many claims have each verdict over draws (:data:`SAMPLING_VERDICTS`)."""
    v = card["sampling_verdict"].value_counts()
    return {k: int(v.get(k, 0)) for k in SAMPLING_VERDICTS}


def sampling_summary(card: pd.DataFrame, draws: int) -> str:
    """``Summary: N holds, M consistent, K inconsistent (of C claims; R draws)``."""
    n = sampling_counts(card)
    na = f", {n['n/a']} n/a" if n["n/a"] else ""
    return (
        f"Summary: {n['holds']} holds, {n['consistent']} consistent, "
        f"{n['inconsistent']} inconsistent{na} (of {len(card)} claims; {draws} draws)"
    )


def format_markdown(
    card: pd.DataFrame, title: str = "Fidelity scorecard", draws: int | None = None
) -> str:
    """The scorecard as Markdown: header with the rules, summary line, table by section.

    With the verdicts over channel draws (``sampling_verdict``, ``draws`` of them) the
    file opens with their summary line and the table has their column.
    """
    n = summary_counts(card)
    sampled = "sampling_verdict" in card.columns and draws is not None
    lines = [sampling_summary(card, draws), ""] if sampled else []
    lines += [
        f"# {title}",
        "",
        "Every number and claim of the paper's results (§3.1–3.3), Discussion (§4) and "
        "Tables 4–5, with our value beside the paper's. Generated by `shcsnake "
        "scorecard`; do not edit by hand.",
        "",
        "Columns: **id** (stable claim id), **statement** (the paper's claim, short), "
        "**paper** (the paper's value), **ours** (the same quantity from our results), "
        "**Δ** = ours − paper and **Δ %** = Δ / |paper| (numbers only), **tolerance** "
        "(the rule applied), **verdict** (`holds` / `fails` / `n/a`), **note** (our "
        "inputs, or why a claim is n/a)"
        + (
            ", **over draws** (`holds` / `consistent` / `inconsistent` over the "
            f"{draws} channel draws, and why; docs/statistics.md)."
            if sampled
            else "."
        ),
        "",
        "Rules:",
        "",
        *[f"- {r}" for r in RULES],
        *([f"- {r}" for r in SAMPLING_RULES] if sampled else []),
        "",
        (
            f"**Tolerance: {n['holds']} holds, {n['fails']} fails, {n['n/a']} n/a** "
            f"(of {len(card)} claims, on the primary draw)."
            if sampled
            else f"**Summary: {n['holds']} holds, {n['fails']} fails, {n['n/a']} n/a** "
            f"(of {len(card)} claims)."
        ),
        "",
    ]
    head = "| id | statement | paper | ours | Δ | Δ % | tolerance | verdict | note |"
    if sampled:
        head += " over draws |"
    for section in SECTIONS:
        sub = card[card["section"] == section]
        if sub.empty:
            continue
        k = summary_counts(sub)
        counts = f"{k['holds']} holds, {k['fails']} fails, {k['n/a']} n/a"
        if sampled:
            m = sampling_counts(sub)
            counts += (
                f"; over draws {m['holds']} holds, {m['consistent']} consistent, "
                f"{m['inconsistent']} inconsistent"
            )
        lines += [
            f"## {section}",
            "",
            counts + ".",
            "",
            head,
            "|---" * head.count(" |") + "|",
        ]
        lines += [_markdown_row(r, sampled) for r in sub.itertuples(index=False)]
        lines.append("")
    return "\n".join(lines)


def _markdown_row(r: Any, sampled: bool) -> str:
    """One claim's row of :func:`format_markdown`'s table (``r``: a row of the card)."""
    verdict = {"holds": "holds", "fails": "**fails**"}.get(r.verdict, r.verdict)
    cells = [
        f"`{r.id}`",
        format_cell(r.statement),
        format_cell(r.paper),
        format_cell(r.ours),
        format_cell(r.diff_abs) if np.isfinite(r.diff_abs) else "",
        format_cell(r.diff_pct) if np.isfinite(r.diff_pct) else "",
        format_cell(r.tolerance),
        verdict,
        format_cell(r.note),
    ]
    if sampled:
        sv = r.sampling_verdict
        mark = f"**{sv}**" if sv == "inconsistent" else sv
        cells.append(
            mark + (f": {format_cell(r.sampling_note)}" if r.sampling_note else "")
        )
    return "| " + " | ".join(cells) + " |"


def _csv(card: pd.DataFrame) -> str:
    out = card.copy()
    for col in ("paper", "ours"):
        out[col] = [
            "" if v is None else (repr(float(v)) if _is_num(v) else str(v))
            for v in out[col]
        ]
    return out.to_csv(index=False, float_format="%.6g", lineterminator="\n")


def write_scorecard(
    card: pd.DataFrame, md_path: str | Path, draws: int | None = None
) -> tuple[Path, Path]:
    """Write ``md_path`` and the CSV beside it (same stem, ``.csv``), both atomically."""
    md_path = Path(md_path)
    csv_path = md_path.with_suffix(".csv")
    write_text_atomic(csv_path, _csv(card))
    write_text_atomic(md_path, format_markdown(card, draws=draws))
    return md_path, csv_path
