"""Numbers in the docs that a run produces, written by a command, never by hand.

The README and ``docs/*.md`` hold *generated blocks*::

    <!-- generated: NAME -->
    ...
    <!-- /generated -->

whose text :func:`render` makes from a committed full-scale summary,
``reports/full/`` (:data:`SUMMARY_FILES`: the scorecard, Tables 4-5, the statistics,
the straight-channel summary and the channel draws of one full reproduction).
``shcsnake docs --update RESULTS`` copies that summary from a full run's results and
rewrites every block; ``shcsnake docs --check`` (CI) fails when a block is not what the
committed summary gives, so the docs cannot drift from it, and CI's full-scale check
(``report-diff reports/full``) fails when the code moves the summary's numbers.

The summary also records the *code fingerprint* of the checkout that made it
(:data:`FINGERPRINT`, :func:`code_fingerprint`: a hash of every tracked file that can
change a full-scale output). CI reruns the full reproduction (``.ci/full.sh``, ~8 min)
only when the checkout's fingerprint differs from the committed one, that is, when the
code changed since the summary was made.
"""

from __future__ import annotations

import hashlib
import re
import shutil
import subprocess
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np
import pandas as pd

from shcsnake import CONTROLLER_LABELS, STUDY_CONTROLLERS

__all__ = [
    "BLOCKS",
    "DOCS",
    "FINGERPRINT",
    "FINGERPRINTED",
    "SUMMARY_FILES",
    "code_fingerprint",
    "fingerprint_matches",
    "render",
    "stale_blocks",
    "straight_summary",
    "update_summary",
    "write_blocks",
    "write_fingerprint",
]

#: The files of a full run that the blocks read, relative to its results directory.
SUMMARY_FILES = (
    "fidelity.csv",
    "tables/table4.csv",
    "tables/table5.csv",
    "stats/v_avg/kruskal.csv",
    "stats/v_avg/dunn.csv",
    "stats/cot/kruskal.csv",
    "stats/cot/dunn.csv",
    "replicates/claims.csv",
    "replicates/table5_spread.csv",
)
#: Derived from the run rows (``runs.parquet`` is too large to commit).
STRAIGHT = "straight.csv"
#: The summary's record of the code that made it (not compared by the byte check).
FINGERPRINT = "FINGERPRINT"
#: What can change a full-scale output: the package, the workflow, the default config
#: and the pinned environment (not the tests, docs, reports or CI scripts).
FINGERPRINTED = (
    "src",
    "workflow",
    "Snakefile",
    "config/config.yaml",
    "pyproject.toml",
    "requirements.lock",
    "tools/bootstrap.sh",
)
#: The files that hold generated blocks, relative to the repository.
DOCS = ("README.md", "docs/fidelity.md")

_BLOCK = re.compile(
    r"(<!-- generated: (?P<name>[a-z0-9_]+) -->\n)(?P<body>.*?)(<!-- /generated -->)",
    re.S,
)


# --------------------------------------------------------------------- the summary


def straight_summary(runs: pd.DataFrame) -> pd.DataFrame:
    """Per study controller: first width with forward progress, v at 0.30 m, the first
    width reaching 95 % of its fastest, v and contact fraction at the widest channel."""
    st = runs[(runs["experiment"].astype(str) == "straight")]
    st = st[st["status"].astype(str) == "ok"]
    rows = []
    for c in STUDY_CONTROLLERS:
        d = st[st["controller"].astype(str) == c].sort_values("width")
        if d.empty:
            continue
        w, v = d["width"].to_numpy(float), d["v_avg"].to_numpy(float)
        fwd = w[v > 0]
        near = w[v >= 0.95 * v.max()]
        at30 = v[np.isclose(w, 0.30)]
        rows.append(
            {
                "controller": c,
                "first_forward_width": float(fwd.min()) if len(fwd) else np.nan,
                "v_at_030": float(at30[0]) if len(at30) else np.nan,
                "width_95pct_max_v": float(near.min()),
                "widest": float(w[-1]),
                "v_at_widest": float(v[-1]),
                "contact_at_widest": float(d["contact_fraction"].to_numpy(float)[-1]),
            }
        )
    return pd.DataFrame(rows)


def update_summary(results: str | Path, summary: str | Path) -> list[Path]:
    """Copy :data:`SUMMARY_FILES` of a full run's ``results`` into ``summary`` and
    derive :data:`STRAIGHT` from its run rows; return the files written."""
    from shcsnake.io import write_text_atomic

    results, summary = Path(results), Path(summary)
    missing = [
        f for f in (*SUMMARY_FILES, "runs.parquet") if not (results / f).is_file()
    ]
    if missing:
        raise FileNotFoundError(f"{results} has no {', '.join(missing)}")
    out = []
    for rel in SUMMARY_FILES:
        dst = summary / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(results / rel, dst)
        out.append(dst)
    straight = straight_summary(pd.read_parquet(results / "runs.parquet"))
    text = straight.to_csv(index=False, float_format="%.6g", lineterminator="\n")
    write_text_atomic(summary / STRAIGHT, text)
    return [*out, summary / STRAIGHT]


def code_fingerprint(repo: str | Path) -> str:
    """SHA-256 over the path and bytes of every git-tracked file of
    :data:`FINGERPRINTED` in the checkout ``repo`` (its working tree's contents)."""
    repo = Path(repo)
    listed = subprocess.run(
        ["git", "ls-files", "-z", "--", *FINGERPRINTED],
        cwd=repo,
        capture_output=True,
        check=True,
    ).stdout.split(b"\0")
    h = hashlib.sha256()
    for rel in sorted(f.decode() for f in listed if f):
        path = repo / rel
        if not path.is_file():  # deleted in the working tree
            continue
        h.update(rel.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


def write_fingerprint(repo: str | Path, summary: str | Path) -> str:
    """Record ``repo``'s :func:`code_fingerprint` in ``summary``; return it."""
    from shcsnake.io import write_text_atomic

    fp = code_fingerprint(repo)
    write_text_atomic(Path(summary) / FINGERPRINT, fp + "\n")
    return fp


def fingerprint_matches(repo: str | Path, summary: str | Path) -> bool:
    """Whether ``summary`` was recorded from code identical to ``repo``'s."""
    path = Path(summary) / FINGERPRINT
    return path.is_file() and path.read_text().strip() == code_fingerprint(repo)


# ---------------------------------------------------------------------- the blocks


def _f(x: float, fmt: str = ".3g") -> str:
    return "—" if not np.isfinite(x) else format(x, fmt)


def _label(c: str) -> str:
    return CONTROLLER_LABELS.get(c, c)


def _summary(s: Path) -> str:
    card = pd.read_csv(s / "fidelity.csv", keep_default_na=False)
    draws = pd.read_csv(s / "replicates" / "claims.csv")["draw"].nunique()
    over = card["sampling_verdict"].value_counts()
    tol = card["verdict"].value_counts()
    reads = int((card["reads_draw"].astype(str) == "True").sum())
    return (
        f"**Summary: {over.get('holds', 0)} holds, {over.get('consistent', 0)} "
        f"consistent, {over.get('inconsistent', 0)} inconsistent** (of {len(card)} "
        f"claims; {draws} channel draws). By tolerance on the primary draw alone: "
        f"{tol.get('holds', 0)} hold, {tol.get('fails', 0)} fail. {reads} claims read "
        "the uneven channels and are judged over the draws (SPEC §11)."
    )


def _table4(s: Path) -> str:
    t = pd.read_csv(s / "tables" / "table4.csv")
    lines = [
        "| controller | v_avg ours | paper | overall COT ours | paper | "
        "COT after 1 s ours | paper |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in t.itertuples(index=False):
        lines.append(
            f"| {r.label} | {r.v_avg:.3f} | {r.v_avg_paper:.3f} | {r.cot:.3f} | "
            f"{r.cot_paper:.3f} | {r.cot_after_1s:.3f} | {r.cot_after_1s_paper:.3f} |"
        )
    return "\n".join(lines)


def _straight(s: Path) -> str:
    t = pd.read_csv(s / STRAIGHT)
    widest = t["widest"].iloc[0] if len(t) else np.nan
    lines = [
        "| controller | first width with forward progress (m) | v at 0.30 m | "
        f"width reaching 95 % of max v (m) | v at {widest:.2f} m | contact fraction "
        f"at {widest:.2f} m |",
        "|---|---|---|---|---|---|",
    ]
    for r in t.itertuples(index=False):
        lines.append(
            f"| {_label(r.controller)} | {_f(r.first_forward_width, '.2f')} | "
            f"{_f(r.v_at_030, '.3f')} | {_f(r.width_95pct_max_v, '.2f')} | "
            f"{_f(r.v_at_widest, '.3f')} | {_f(r.contact_at_widest, '.2f')} |"
        )
    return "\n".join(lines)


def _cell(spread: pd.DataFrame, c: str, col: str, fmt: str) -> str:
    r = spread[(spread["controller"] == c) & (spread["column"] == col)]
    if r.empty or not np.isfinite(r["min"].iloc[0]):
        return "—"
    lo, hi = r["min"].iloc[0], r["max"].iloc[0]
    return f"{lo:{fmt}}–{hi:{fmt}}"


def _table5(s: Path) -> str:
    t = pd.read_csv(s / "tables" / "table5.csv")
    spread = pd.read_csv(s / "replicates" / "table5_spread.csv")
    lines = [
        "| controller | valid ours | paper | continual / intermittent / ceased (%) ours "
        "| over draws | paper | COT 95 % BCa ours | paper | velocity 95 % BCa ours "
        "| paper |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    from shcsnake.replicates import paper_counts
    from shcsnake.scorecard import CLAIMS

    valid_paper, _ = paper_counts(CLAIMS)
    for r in t.itertuples(index=False):
        c = r.controller
        draws = " / ".join(
            _cell(spread, c, f"{k}_pct", ".0f")
            for k in ("continual", "intermittent", "ceased")
        )
        lines.append(
            f"| {r.label} | {r.n_valid} ({_cell(spread, c, 'n_valid', '.0f')}) | "
            f"{valid_paper.get(c, '—')} | {r.continual_pct:.0f} / "
            f"{r.intermittent_pct:.0f} / {r.ceased_pct:.0f} | {draws} | "
            f"{r.continual_pct_paper:g} / {r.intermittent_pct_paper:g} / "
            f"{r.ceased_pct_paper:g} | {r.cot_lower:.3g}–{r.cot_upper:.3g} | "
            f"{r.cot_lower_paper:g}–{r.cot_upper_paper:g} | "
            f"{r.v_lower:.3f}–{r.v_upper:.3f} | {r.v_lower_paper:.3f}–"
            f"{r.v_upper_paper:.3f} |"
        )
    lines += [
        "",
        "*valid ours* is the primary draw (the study's 65 channels) with the range over "
        "the draws in brackets; *over draws* the range of each class over the draws.",
    ]
    return "\n".join(lines)


def _stats(s: Path) -> str:
    lines = ["| test | ours | paper |", "|---|---|---|"]
    for value, name in (("v_avg", "velocity"), ("cot", "COT")):
        k = pd.read_csv(s / "stats" / value / "kruskal.csv").iloc[0]
        lines.append(
            f"| Kruskal–Wallis, {name} | H = {k['H']:.1f}, p = {k['p']:.2g} "
            f"(n = {int(k['n_total'])}) | {_paper_p(f'un.kw.{value}')} |"
        )
    card = pd.read_csv(s / "fidelity.csv", keep_default_na=False).set_index("id")
    for cid in card.index[card.index.str.startswith("un.dunn.")]:
        r = card.loc[cid]
        lines.append(
            f"| {r['statement'].split(':')[0]} | p_adj = {float(r['ours']):.2g}; "
            f"{r['note']} | p = {_f(float(r['paper']), '.2g')} |"
        )
    return "\n".join(lines)


def _paper_p(cid: str) -> str:
    from shcsnake.scorecard import CLAIMS

    (claim,) = [c for c in CLAIMS if c.id == cid]
    return f"p = {float(claim.paper):.2g}"


def _inconsistent(s: Path) -> str:
    card = pd.read_csv(s / "fidelity.csv", keep_default_na=False)
    bad = card[card["sampling_verdict"] == "inconsistent"]
    lines = [
        f"{len(bad)} claims are inconsistent with the paper"
        + (
            " (the tolerance fails and, for those that read the channels, the paper's "
            "value lies outside our sampling distribution over the draws):"
            if len(bad)
            else "."
        ),  # fmt: skip
        "",
        "| id | statement | paper | ours | why |",
        "|---|---|---|---|---|",
    ]
    from shcsnake.scorecard import format_cell

    for r in bad.itertuples(index=False):
        why = r.sampling_note or "tolerance " + r.tolerance
        ours = format_cell(_maybe_float(r.ours))
        lines.append(
            f"| `{r.id}` | {format_cell(r.statement)} | "
            f"{format_cell(_maybe_float(r.paper))} | {ours} | {format_cell(why)} |"
        )
    return "\n".join(lines)


def _maybe_float(text: str) -> float | str:
    try:
        return float(text)
    except ValueError:
        return text


#: The blocks by name: each renders its Markdown from the summary directory.
#: The physical readings' study (issue 20 §3): the summary.csv of `shcsnake
#: sensitivity` over the default and the physical readings' full-scale trees, committed
#: beside reports/full (reports/physics/, with its summary.md and claims.csv).
PHYSICS = "physics"


def _physics(s: Path) -> str:
    summ = pd.read_csv(s.parent / PHYSICS / "summary.csv")
    z_cols = [c for c in summ.columns if c.startswith("v_z.")]
    head = " | ".join(f"z(v) {_label(c[4:])}" for c in z_cols)
    lines = [
        "| reading | holds | consistent | inconsistent | holds or consistent "
        "| Table 4 error, mean (max) % "
        f"| Table 5 category MAE, pp | {head} |",
        "|---|---|---|---|---|---|---|" + "---|" * len(z_cols),
    ]
    for _, r in summ.iterrows():
        z = " | ".join(_f(r[c], "+.1f") for c in z_cols)
        lines.append(
            f"| `{r['reading']}` | {r['holds']} | {r['consistent']} | "
            f"{r['inconsistent']} | {r['holds'] + r['consistent']} of {r['claims']} | "
            f"{_f(r['table4_mean_abs_error_pct'])} "
            f"({_f(r['table4_max_abs_error_pct'])}) | "
            f"{_f(r['table5_category_mae_pp'])} | {z} |"
        )
    return "\n".join(lines)


BLOCKS: dict[str, Callable[[Path], str]] = {
    "summary": _summary,
    "table4": _table4,
    "straight": _straight,
    "table5": _table5,
    "stats": _stats,
    "inconsistent": _inconsistent,
    "physics": _physics,
}


def render(name: str, summary: str | Path) -> str:
    """The text of block ``name`` from the summary directory ``summary``."""
    if name not in BLOCKS:
        raise KeyError(f"unknown generated block {name!r} (one of {', '.join(BLOCKS)})")
    return BLOCKS[name](Path(summary)).rstrip("\n") + "\n"


def _rewrite(text: str, summary: Path) -> str:
    return _BLOCK.sub(
        lambda m: m.group(1) + render(m.group("name"), summary) + m.group(4), text
    )


def stale_blocks(
    files: Iterable[str | Path], summary: str | Path
) -> list[tuple[Path, str]]:
    """(file, block name) of every block whose text is not what ``summary`` gives."""
    out = []
    for path in map(Path, files):
        text = path.read_text(encoding="utf-8")
        for m in _BLOCK.finditer(text):
            if m.group("body") != render(m.group("name"), summary):
                out.append((path, m.group("name")))
    return out


def write_blocks(files: Iterable[str | Path], summary: str | Path) -> list[Path]:
    """Rewrite every block of ``files`` from ``summary``; return the files changed."""
    from shcsnake.io import write_text_atomic

    changed = []
    for path in map(Path, files):
        text = path.read_text(encoding="utf-8")
        new = _rewrite(text, Path(summary))
        if new != text:
            write_text_atomic(path, new)
            changed.append(path)
    return changed
