"""Numbers in the docs that a run produces, written by a command, never by hand.

The README and ``docs/*.md`` hold *generated blocks*::

    <!-- generated: NAME -->
    ...
    <!-- /generated -->

whose text :func:`render` makes from the committed summaries under ``reports/``
(:mod:`shcsnake_dev.summaries`: the full reproduction's ``reports/full`` and the
studies'). ``shcsnake docs`` rewrites every block; ``shcsnake docs --check`` (CI) fails
when a block is not what the committed summaries give, or a summary is stale, so the
docs cannot drift from the runs.

Repository tooling, not part of the simulation package: it reads ``reports/`` and
the docs of a checkout.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from shcsnake import CONTROLLER_LABELS, STUDY_CONTROLLERS

__all__ = [
    "BLOCKS",
    "DOCS",
    "render",
    "stale_blocks",
    "straight_summary",
    "write_blocks",
]

#: The files that hold generated blocks, relative to the repository.
DOCS = ("README.md", "docs/fidelity.md", "docs/future.md")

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
    t = pd.read_csv(s / "straight.csv")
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


#: The sensitivity study on today's base (issue 31 §1): `snakemake sensitivity`'s
#: summary.csv over the default tree and every reading, committed beside reports/full
#: (reports/sensitivity/, with its summary.md, claims.csv and heatmap).
SENSITIVITY = "sensitivity"
#: The default tree's name in the sensitivity study (shcsnake.readings).
DEFAULT_TREE = "default"


def _sensitivity(s: Path) -> str:
    summ = pd.read_csv(s.parent / SENSITIVITY / "summary.csv")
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
    return "\n".join(lines + ["", _sensitivity_extremes(summ, z_cols)])


def _sensitivity_extremes(summ: pd.DataFrame, z_cols: list[str]) -> str:
    """One sentence on the table: the mean z(v) over the controllers under the
    default and the readings that move it most either way; the most holds or
    consistent, with its Table 5 category error."""
    mean_z = {
        str(r["reading"]): sum(float(r[c]) for c in z_cols) / len(z_cols)
        for _, r in summ.iterrows()
    }
    good = {
        str(r["reading"]): (int(r["holds"]) + int(r["consistent"]), r)
        for _, r in summ.iterrows()
    }
    up = max(mean_z, key=mean_z.__getitem__)
    down = min(mean_z, key=mean_z.__getitem__)
    best = max(good, key=lambda k: good[k][0])
    n, row = good[best]
    return (
        f"Mean z(v) over the controllers: `{DEFAULT_TREE}` "
        f"{_f(mean_z.get(DEFAULT_TREE, float('nan')), '+.1f')}; highest under `{up}` "
        f"({_f(mean_z[up], '+.1f')}), lowest under `{down}` "
        f"({_f(mean_z[down], '+.1f')}). The most claims hold or are consistent under "
        f"`{best}`: {n} of {row['claims']} (Table 5 category MAE "
        f"{_f(row['table5_category_mae_pp'])} pp)."
    )


def _energy(s: Path) -> str:
    """The energy table of the full run (tables/energy.md), its title dropped."""
    lines = (s / "tables" / "energy.md").read_text(encoding="utf-8").splitlines()
    # the table's Eq. 20 header holds a bare |uφ̇|, which Markdown reads as cell
    # borders: escaped here (the results file is fixed with the next change of code)
    text = "\n".join(line for line in lines if not line.startswith("#")).strip()
    return text.replace("Σ|uφ̇|", "Σ \\|uφ̇\\|")


#: The sinks of the motors' positive work in the energy table, by their columns.
_SINKS = (
    ("drag", "e_drag_w"),
    ("kinetic friction", "e_kinetic_friction_w"),
    ("wall damping", "e_wall_damping_w"),
    ("stiction", "e_stiction_w"),
)


def _energy_findings(s: Path) -> str:
    """Per controller in the uneven channels: where the motors' positive work goes,
    our power over the COT window against the power the paper's Table 5 implies
    (COT · G · m · v at its intervals' midpoints), and how much larger each sink alone
    would have to be to dissipate the difference."""
    t = pd.read_csv(s / "tables" / "energy.csv")
    t = t[t["experiment"] == "uneven"]
    lines = [
        "| controller | motor + (W) | into drag / kinetic friction / wall damping / "
        "stiction / the motors' own negative work (% of motor +) | ours Σ \\|uφ̇\\| over "
        "the COT window (W) | paper COT·G·m·v (W) | paper ÷ ours | that gap by drag "
        "alone: drag × | by kinetic friction alone: × | by wall damping alone: × |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in t.itertuples(index=False):
        pos = float(r.e_motor_pos_w)
        shares = [-float(getattr(r, col)) / pos * 100.0 for _, col in _SINKS]
        shares.append(-float(r.e_motor_neg_w) / pos * 100.0)
        ours, paper = float(r.e_eq20_window_w), float(r.paper_eq20_implied_w)
        gap = paper - ours

        def factor(col: str, r=r, gap=gap) -> str:
            sink = -float(getattr(r, col))
            return _f((sink + gap) / sink, ".2g") if sink > 0 else "—"

        lines.append(
            f"| {r.label} | {pos:.2f} | {' / '.join(f'{x:.0f}' for x in shares)} | "
            f"{ours:.2f} | {paper:.2f} | {paper / ours:.2f} | {factor('e_drag_w')} | "
            f"{factor('e_kinetic_friction_w')} | {factor('e_wall_damping_w')} |"
        )
    largest = sum(
        max(_SINKS, key=lambda s, r=r: -float(getattr(r, s[1])))[0] == "drag"
        for r in t.itertuples(index=False)
    )
    ratio = t["paper_eq20_implied_w"].astype(float) / t["e_eq20_window_w"].astype(float)
    lines += [
        "",
        f"The paper's implied power is {_f(ratio.min(), '.2f')}–{_f(ratio.max(), '.2f')}"
        f"× ours; drag takes the largest share of the motors' positive work for "
        f"{largest} of {len(t)} controllers (so it is the sink that alone would need "
        "the smallest factor).",
    ]
    return "\n".join(lines)


#: The screening study's committed summary (reports/screening, issue 31 §3).
SCREENING = "screening"


def _screening(s: Path) -> str:
    """summary.md of the screening (its levels, top parameters, orderings), its own
    title dropped and its headings two levels down."""
    text = (s.parent / SCREENING / "summary.md").read_text(encoding="utf-8")
    lines = text.strip().splitlines()[1:]
    return "\n".join("##" + ln if ln.startswith("#") else ln for ln in lines).strip()


def _pearson(x: Sequence[float], y: Sequence[float]) -> float:
    """Pearson's r by its definition, in plain float arithmetic."""
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y, strict=True))
    sxx = sum((a - mx) ** 2 for a in x)
    syy = sum((b - my) ** 2 for b in y)
    return sxy / math.sqrt(sxx * syy)


def _value(x: object) -> str:
    try:
        return _f(float(x), ".3g")  # type: ignore[arg-type]
    except ValueError:
        return str(x)


def _range(values: pd.Series) -> str:
    """lo – hi of a numeric design column; its levels in order of first use else."""
    num = pd.to_numeric(values, errors="coerce")
    if num.notna().all():
        return f"{_value(num.min())} – {_value(num.max())}"
    return ", ".join(f"`{v}`" for v in pd.unique(values))


def _direction(mu: float, noise: float, up: str, down: str) -> str:
    return "·" if abs(mu) <= noise else (up if mu > 0 else down)


def _arrows(ev: pd.Series, ec: pd.Series) -> str:
    """↑/↓ of an effect on v and on COT beyond its noise floor, · within it."""
    return (
        _direction(float(ev["mu"]), float(ev["noise_ee"]), "v ↑", "v ↓")
        + " / "
        + _direction(float(ec["mu"]), float(ec["noise_ee"]), "COT ↑", "COT ↓")
    )


def _levels_counts(lv: pd.DataFrame, grid: pd.DataFrame) -> list[str]:
    n, base = len(grid), lv.loc["base"]
    v_ok, c_ok = grid["v_ratio"] >= 1.0, grid["cot_ratio"] >= 1.0
    r = _pearson(list(grid["v_ratio"]), list(grid["cot_ratio"]))
    return [
        f"Over the screening's {n} points (the base: velocity level "
        f"{_f(base['v_ratio'])}, COT level {_f(base['cot_ratio'])} of the paper's):",
        "",
        f"- the paper's velocity level (v_ratio ≥ 1) is reached at **{int(v_ok.sum())}"
        f" of {n}** points, its COT level (cot_ratio ≥ 1) at **{int(c_ok.sum())} of "
        f"{n}**, both at once at **{int((v_ok & c_ok).sum())} of {n}**;",
        f"- over the points the two levels move against each other: Pearson's r of "
        f"v_ratio and cot_ratio is {_f(r, '+.2f')}.",
    ]


def _levels_effects(
    eff: dict[str, pd.DataFrame], order: list[str], design: pd.DataFrame
) -> list[str]:
    lines = [
        "",
        "Each parameter's signed mean elementary effect on the two levels (mu, per "
        "whole range; ↑/↓ when |mu| exceeds the channel-sample noise floor of an "
        "elementary effect, · when not). Both levels lie below the paper's, so a "
        "parameter moves Table 5 toward the paper's only where both arrows point up:",
        "",
        "| parameter | range | mu, v_ratio | mu, cot_ratio | v / COT |",
        "|---|---|---|---|---|",
    ]
    kinds: dict[str, list[str]] = {}
    for p in order:
        ev, ec = eff["v_ratio"].loc[p], eff["cot_ratio"].loc[p]
        arrows = _arrows(ev, ec)
        kinds.setdefault(arrows, []).append(f"`{p}`")
        lines.append(
            f"| `{p}` | {_range(design[p].drop(index='base'))} | "
            f"{_f(float(ev['mu']), '+.3g')} | {_f(float(ec['mu']), '+.3g')} | "
            f"{arrows} |"
        )

    def named(key: str) -> str:
        return ", ".join(kinds.get(key, [])) or "none"

    trading = len(kinds.get("v ↑ / COT ↓", [])) + len(kinds.get("v ↓ / COT ↑", []))
    return lines + [
        "",
        f"- toward both of the paper's levels (v ↑ / COT ↑): {named('v ↑ / COT ↑')};",
        f"- the COT level up with no velocity effect beyond the noise (· / COT ↑): "
        f"{named('· / COT ↑')};",
        f"- the velocity level up with no COT effect beyond the noise (v ↑ / ·): "
        f"{named('v ↑ / ·')};",
        f"- trading one level against the other (v ↑ / COT ↓ or v ↓ / COT ↑): "
        f"{trading} of {len(order)} parameters.",
    ]


def _levels_nearest(
    lv: pd.DataFrame, grid: pd.DataFrame, design: pd.DataFrame, top: list[str]
) -> list[str]:
    dist = grid["v_ratio"].map(math.log).abs() + grid["cot_ratio"].map(math.log).abs()
    lines = [
        "",
        "The points nearest the paper's two levels at once (the base first), with "
        "the values of the five parameters above:",
        "",
        "| point | v_ratio | cot_ratio | " + " | ".join(f"`{p}`" for p in top) + " |",
        "|---|---|---|" + "---|" * len(top),
    ]
    for name in ["base", *dist.sort_values().index[:3]]:
        row = lv.loc[name]
        vals = " | ".join(_value(design.loc[name, p]) for p in top)
        lines.append(
            f"| `{name}` | {_f(row['v_ratio'])} ± {_f(row['v_ratio_se'], '.2g')} | "
            f"{_f(row['cot_ratio'])} ± {_f(row['cot_ratio_se'], '.2g')} | {vals} |"
        )
    return lines


def _levels(s: Path) -> str:
    """Issue 31 §4's question asked of the screening's points: how many reach the
    paper's velocity level, its COT level, both; how the two levels move together;
    each parameter's signed mean effect on both levels (mu, beyond the channel-sample
    noise floor or not), and the points nearest the paper's two levels at once (the
    sum of |ln ratio|), with the values of the parameters ranked first."""
    from shcsnake.screening.analysis import level_quantities

    d = s.parent / SCREENING
    design = pd.read_csv(d / "design.csv").set_index("point")
    morris = pd.read_csv(d / "morris.csv")
    lv = level_quantities(pd.read_csv(d / "points.csv")).set_index("point")
    grid = lv.drop(index="base", errors="ignore")
    grid = grid.dropna(subset=["v_ratio", "cot_ratio"])
    eff = {
        q: morris[morris["quantity"] == f"level.{q}"].set_index("parameter")
        for q in ("v_ratio", "cot_ratio")
    }
    order = sorted(
        eff["v_ratio"].index,
        key=lambda p: -max(eff["v_ratio"].loc[p, "mu_star"],
                           eff["cot_ratio"].loc[p, "mu_star"]),
    )  # fmt: skip
    lines = _levels_counts(lv, grid) + _levels_effects(eff, order, design)
    return "\n".join(lines + _levels_nearest(lv, grid, design, order[:5]))


#: The claims that test the channel generator against the paper's own description
#: of its channels (§2.3.3 and the Discussion), issue 31 §6.
CHANNEL_CLAIMS = ("disc.width_min", "disc.width_max", "disc.wander_low", "disc.wander")


def _sensitivity_claims(s: Path) -> pd.DataFrame:
    return pd.read_csv(s.parent / SENSITIVITY / "claims.csv", keep_default_na=False)


def _channel_readings(s: Path) -> str:
    """The channel claims under every reading whose channels differ from the
    default's (the others reuse the default's channels), ours and the verdict."""
    c = _sensitivity_claims(s)
    c = c[c["id"].isin(CHANNEL_CLAIMS)]
    wide = c.pivot_table(index="reading", columns="id", values="ours", aggfunc="first")
    base = wide.loc[DEFAULT_TREE]
    keep = [r for r in wide.index if r == DEFAULT_TREE or not wide.loc[r].equals(base)]
    verdict = c.set_index(["reading", "id"])["sampling_verdict"]
    paper = c.drop_duplicates("id").set_index("id")["paper"]
    lines = [
        "| reading | " + " | ".join(f"`{i}` (paper {paper[i]})" for i in CHANNEL_CLAIMS)
        + " |",
        "|---|" + "---|" * len(CHANNEL_CLAIMS),
    ]  # fmt: skip
    for r in keep:
        cells = [
            f"{float(wide.loc[r, i]):.2f} ({verdict[(r, i)]})" for i in CHANNEL_CLAIMS
        ]
        lines.append(f"| `{r}` | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _no_reading(s: Path) -> str:
    """The claims inconsistent with the paper under every reading of the study."""
    c = _sensitivity_claims(s)
    n = c["reading"].nunique()
    bad = c[c["sampling_verdict"] == "inconsistent"].groupby("id")["reading"].nunique()
    ids = [i for i in dict.fromkeys(c["id"]) if bad.get(i, 0) == n]
    first = c.drop_duplicates("id").set_index("id")
    ours = c[c["reading"] == DEFAULT_TREE].set_index("id")["ours"]
    lines = [
        f"{len(ids)} claims are inconsistent under all {n} trees of the study (ours "
        "under the default):",
        "",
        "| id | statement | paper | ours (default) |",
        "|---|---|---|---|",
    ]
    from shcsnake.scorecard import format_cell

    for i in ids:
        lines.append(
            f"| `{i}` | {format_cell(first.loc[i, 'statement'])} | "
            f"{format_cell(_maybe_float(first.loc[i, 'paper']))} | "
            f"{format_cell(_maybe_float(ours.get(i, '')))} |"
        )
    return "\n".join(lines)


#: The claims whose metric issue 31 §6-§7 changed or added, and the commit whose
#: reports/full was the last made before (the "before" column of the block).
CHANGED_CLAIMS = (
    "st.tactile_cot_lower.serpenoid",
    "st.tactile_cot_lower.shc_lu",
    "disc.width_min",
    "disc.wander",
    "disc.wander_low",
)
BEFORE_CLAIM_CHANGES = "f05a8e0"


def _claim_changes(s: Path) -> str:
    """Each changed claim's value and verdict before (reports/full at
    :data:`BEFORE_CLAIM_CHANGES`, read from git) and after (today's reports/full)."""
    import io
    import subprocess

    repo = s.resolve().parent.parent
    old = subprocess.run(
        ["git", "show", f"{BEFORE_CLAIM_CHANGES}:reports/full/fidelity.csv"],
        cwd=repo, capture_output=True, text=True, check=True,
    ).stdout  # fmt: skip
    before = pd.read_csv(io.StringIO(old), keep_default_na=False).set_index("id")
    after = pd.read_csv(s / "fidelity.csv", keep_default_na=False).set_index("id")
    from shcsnake.scorecard import format_cell

    lines = [
        f"| id | statement | paper | before (reports/full at {BEFORE_CLAIM_CHANGES}) "
        "| after |",
        "|---|---|---|---|---|",
    ]
    for i in CHANGED_CLAIMS:
        a = after.loc[i]

        def cell(r) -> str:
            return f"{format_cell(_maybe_float(r['ours']))} ({r['sampling_verdict']})"

        was = cell(before.loc[i]) if i in before.index else "— (new claim)"
        lines.append(
            f"| `{i}` | {format_cell(a['statement'])} | "
            f"{format_cell(_maybe_float(a['paper']))} | {was} | {cell(a)} |"
        )
    return "\n".join(lines)


#: The S/T-channel experiment's committed summary (reports/future, issue 22).
FUTURE = "future"


def _future_table(s: Path) -> str:
    lines = (s.parent / FUTURE / "table.md").read_text(encoding="utf-8").splitlines()
    return "\n".join(line for line in lines if not line.startswith("#")).strip()


def _future_kruskal(s: Path) -> str:
    text = (s.parent / FUTURE / "kruskal.txt").read_text(encoding="utf-8").strip()
    return f"```\n{text}\n```"


def _future_findings(s: Path) -> str:
    """The per-joint variants against the global controllers, number by number."""
    t = pd.read_csv(s.parent / FUTURE / "table.csv").set_index(
        ["channel_type", "controller"]
    )

    def v(kind, c, col):
        return float(t.loc[(kind, c), col])

    def exits(c):
        r = t.loc[("T", c)]
        n = int(r["n_valid"])
        k = round((100.0 - float(r["exit_none_pct"])) * n / 100.0)
        return f"{k} of {n}"

    kw = {}
    for line in (s.parent / FUTURE / "kruskal.txt").read_text().splitlines():
        kind, metric = line.split()[:2]
        kw[(kind, metric.rstrip(":"))] = line.split("p = ")[1].split(",")[0]
    dunn_v = [
        pd.read_csv(s.parent / FUTURE / "stats" / k / "v_avg" / "dunn.csv")["p_adj"]
        for k in ("S", "T")
    ]
    lo = min(float(d.min()) for d in dunn_v)
    sj, sg, lu, jj = "serpenoid_joint_T", "serpenoid_T", "shc_lu_T", "shc_joint_T"
    return "\n".join(
        [
            f"* **The per-joint serpenoid** against the global serpenoid (+T): "
            f"{v('S', sj, 'continual_pct'):.0f} % of S runs continual against "
            f"{v('S', sg, 'continual_pct'):.0f} %; T exits {exits(sj)} against "
            f"{exits(sg)} (LU SHC (+T) {exits(lu)}, learned SHC (+T) "
            f"{exits('shc_learned_T')}, per-joint SHC {exits(jj)}); mean velocity "
            f"{v('S', sj, 'v_avg'):.3f} vs {v('S', sg, 'v_avg'):.3f} m/s in S, "
            f"{v('T', sj, 'v_avg'):.3f} vs {v('T', sg, 'v_avg'):.3f} in T; COT "
            f"{v('S', sj, 'cot'):.2f} vs {v('S', sg, 'cot'):.2f} in S, "
            f"{v('T', sj, 'cot'):.2f} vs {v('T', sg, 'cot'):.2f} in T.",
            f"* **The per-joint SHC** against LU SHC (+T): "
            f"{v('S', jj, 'continual_pct'):.0f} % of S runs continual against "
            f"{v('S', lu, 'continual_pct'):.0f} %; T exits {exits(jj)} against "
            f"{exits(lu)}; mean velocity {v('S', jj, 'v_avg'):.3f} vs "
            f"{v('S', lu, 'v_avg'):.3f} m/s in S; COT {v('S', jj, 'cot'):.2f} vs "
            f"{v('S', lu, 'cot'):.2f} in S.",
            f"* **Velocity tests:** Kruskal–Wallis p = {kw[('S', 'v_avg')]} in S, "
            f"{kw[('T', 'v_avg')]} in T; the smallest Dunn–Šidák adjusted p of a "
            f"velocity pair is {lo:.2g} (COT: Kruskal–Wallis p = {kw[('S', 'cot')]} "
            f"in S, {kw[('T', 'cot')]} in T).",
        ]
    )


BLOCKS: dict[str, Callable[[Path], str]] = {
    "summary": _summary,
    "table4": _table4,
    "straight": _straight,
    "table5": _table5,
    "stats": _stats,
    "inconsistent": _inconsistent,
    "energy": _energy,
    "energy_findings": _energy_findings,
    "sensitivity": _sensitivity,
    "channel_readings": _channel_readings,
    "no_reading": _no_reading,
    "claim_changes": _claim_changes,
    "screening": _screening,
    "levels": _levels,
    "future_table": _future_table,
    "future_kruskal": _future_kruskal,
    "future_findings": _future_findings,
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
