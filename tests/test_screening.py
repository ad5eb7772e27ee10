"""The screening study (issue 31 §3 and §8, SPEC §12; shcsnake.screening).

The design is SALib's and seeded; every point is a valid config that differs from the
base only in the screened keys and the screening's scale; the points share what they
cannot change (the readings' machinery); the Morris indices of a known function; the
robustness shares of a hand-made table; the workflow's dry runs (local and SLURM);
and, slow, a real run of the quick configuration.
"""

from __future__ import annotations

import copy
import math
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
from test_slurm_profile import _dry_run, _local_rules, fake_slurm  # noqa: F401
from test_workflow import job_counts

from shcsnake import contact, seeds
from shcsnake import screening as S
from shcsnake.channels import channel_params
from shcsnake.cli import main as cli_main
from shcsnake.cli.screening import REPORT_FILES as S_REPORT_FILES
from shcsnake.config import load_config, validate_config
from shcsnake.screening.orderings import _FIVE
from shcsnake.stages import stage_key

ROOT = Path(__file__).resolve().parents[1]
QUICK = ROOT / "config" / "quick.yaml"


@pytest.fixture(scope="module")
def cfg() -> dict[str, Any]:
    return load_config()


@pytest.fixture(scope="module")
def quick() -> dict[str, Any]:
    return load_config(QUICK)


@pytest.fixture(scope="module")
def points(cfg) -> dict[str, dict[str, Any]]:
    return S.point_configs(cfg)


def _toy(cfg: dict[str, Any], specs: list[dict], r: int = 6, seed: int = 7) -> dict:
    out = copy.deepcopy(cfg)
    out["seed"] = seed
    out["screening"] = {**out["screening"], "parameters": specs, "trajectories": r}
    return out


def _leaves(node: Any, prefix: str = "") -> dict[str, Any]:
    if isinstance(node, dict):
        out = {}
        for k, v in node.items():
            out |= _leaves(v, f"{prefix}{k}.")
        return out
    return {prefix[:-1]: node}


# ------------------------------------------------------------------------ the design


class TestDesign:
    def test_the_same_config_gives_the_same_design_bytes(self, cfg):
        a = S.design(cfg).to_csv(index=False)
        b = S.design(copy.deepcopy(cfg)).to_csv(index=False)
        assert a == b

    def test_another_seed_gives_another_design(self, cfg):
        other = copy.deepcopy(cfg)
        other["seed"] = cfg["seed"] + 1
        levels = [c for c in S.design(cfg).columns if c.startswith("level:")]
        assert not S.design(cfg)[levels].equals(S.design(other)[levels])

    def test_it_is_salibs_design_from_the_screening_seed(self, cfg):
        from SALib.sample.morris import sample

        params = S.parameters(cfg)
        sc = cfg["screening"]
        x = sample(
            S.problem(params), sc["trajectories"], num_levels=sc["levels"],
            seed=seeds.rng(cfg["seed"], "screening", S.DESIGN_ID),
        )  # fmt: skip
        d = S.design(cfg)
        grid = d[d["point"] != S.BASE_POINT]
        levels = grid[[f"level:{p.key}" for p in params]].to_numpy(float)
        np.testing.assert_array_equal(levels, x * (sc["levels"] - 1))

    def test_each_step_moves_one_key_by_half_the_grid(self, cfg):
        d = S.design(cfg)
        sc = cfg["screening"]
        k = len(sc["parameters"])
        assert len(d) == sc["trajectories"] * (k + 1) + 1
        grid = d[d["point"] != S.BASE_POINT]
        cols = [c for c in d.columns if c.startswith("level:")]
        for _, traj in grid.groupby("trajectory"):
            lv = traj[cols].to_numpy()
            jumps = np.abs(np.diff(lv, axis=0))
            assert (np.count_nonzero(jumps, axis=1) == 1).all()
            assert set(jumps[jumps > 0]) == {sc["levels"] // 2}
            # every key moves once per trajectory, and "changed" names it
            moved = [cols[i].removeprefix("level:") for i in np.argmax(jumps, axis=1)]
            assert sorted(moved) == sorted(c.removeprefix("level:") for c in cols)
            assert list(traj["changed"].iloc[1:]) == moved

    def test_levels_map_to_the_range_ends_and_the_scale(self):
        lin = S.Parameter("a.b", 2.0, 5.0, "lin")
        log = S.Parameter("a.c", 1e-3, 1e-2, "log")
        assert [lin.value(j, 4) for j in range(4)] == [2.0, 3.0, 4.0, 5.0]
        v = [log.value(j, 4) for j in range(4)]
        assert v[0] == 1e-3 and v[-1] == 1e-2
        assert math.log10(v[1]) == pytest.approx(-3 + 1 / 3, abs=1e-12)
        assert math.log10(v[2]) == pytest.approx(-3 + 2 / 3, abs=1e-12)
        two = S.Parameter("a.d", values=("spacing", 0.01))
        assert [two.value(j, 4) for j in range(4)] == ["spacing", "spacing", 0.01, 0.01]

    @pytest.mark.parametrize(
        ("spec", "needle"),
        [
            ({"key": "contact.nope", "low": 1.0, "high": 2.0, "scale": "lin"},
             "unknown config key 'contact.nope'"),
            ({"key": "contact.k_wall", "low": 2.0, "high": 1.0, "scale": "lin"},
             "needs low < high"),
            ({"key": "contact.k_wall", "low": 0.0, "high": 1.0, "scale": "log"},
             "log scale needs low > 0"),
            ({"key": "contact.stiction", "low": 0.0, "high": 1.0, "scale": "lin"},
             "is not a number"),
            ({"key": "uneven.n_channels", "low": 2.0, "high": 9.0, "scale": "lin"},
             "the screening's scale"),
        ],
    )  # fmt: skip
    def test_bad_parameters_are_named(self, cfg, spec, needle):
        with pytest.raises(S.ScreeningError, match=needle):
            S.parameters(_toy(cfg, [spec]))


# ------------------------------------------------------------------------ the points


class TestPoints:
    def test_every_point_is_a_valid_config(self, cfg, points):
        assert list(points) == S.point_names(cfg)
        for point in points.values():
            validate_config(copy.deepcopy(point))

    def test_the_range_corners_are_valid_configs(self, cfg):
        """All parameters at their low ends, at their high ends, and v0/mu_s/W at the
        ends that meet their partners (v0 high with v1 low, ...)."""
        params = S.parameters(cfg)
        p = cfg["screening"]["levels"]
        worst = {"contact.v0": p - 1, "contact.v1": 0, "contact.mu_s": 0,
                 "contact.mu_k": p - 1, "uneven.width_min": p - 1,
                 "uneven.width_max": 0}  # fmt: skip
        for levels in (
            {q.key: 0 for q in params},
            {q.key: p - 1 for q in params},
            {q.key: worst.get(q.key, 0) for q in params},
        ):
            point = copy.deepcopy(cfg)
            for q in params:
                node = point
                *parents, last = q.key.split(".")
                for part in parents:
                    node = node[part]
                node[last] = q.value(levels[q.key], p)
            validate_config(point)
            contact.pack(point["contact"])
            channel_params(point["uneven"])  # the generator's own checks
            assert point["contact"]["mu_s"] >= point["contact"]["mu_k"]

    def test_a_point_changes_only_the_screened_and_scale_keys(self, cfg, points):
        screened = {p.key for p in S.parameters(cfg)}
        allowed = screened | set(S.SCALE_KEYS)
        base = _leaves({k: v for k, v in cfg.items() if k != "tree"})
        table = S.design(cfg).set_index("point")
        for name, point in points.items():
            mine = _leaves({k: v for k, v in point.items() if k != "tree"})
            assert set(mine) == set(base)
            changed = {k for k in base if mine[k] != base[k]}
            assert changed <= allowed, (name, changed - allowed)
            for key in screened:
                assert mine[key] == table.loc[name, key] or (
                    str(mine[key]) == str(table.loc[name, key])
                )
            assert mine["uneven.n_channels"] == cfg["screening"]["n_channels"]
            assert mine["uneven.shards"] == 1

    def test_the_base_point_is_the_config_at_the_screening_scale(self, cfg, points):
        base = copy.deepcopy(points[S.BASE_POINT])
        base.pop("tree")
        base["uneven"] |= {k: cfg["uneven"][k] for k in ("n_channels", "shards")}
        assert base == {k: v for k, v in cfg.items() if k != "tree"}

    def test_every_point_learns_nothing_it_reads_the_bases_gait(self, points):
        for point in points.values():
            assert point["tree"]["from"]["learning"] == "results"
            assert point["tree"]["results"].startswith("results/screening/points/")

    def test_a_contact_only_point_shares_open_water_with_the_default_tree(self, cfg):
        spec = [{"key": "contact.mu_k", "low": 0.3, "high": 0.6, "scale": "lin"}]
        toy = _toy(cfg, spec, r=2)
        toy["seed"] = cfg["seed"]
        pts = S.point_configs(toy)
        for name, point in pts.items():
            shared = point["tree"]["from"]
            for c in cfg["open_water"]["controllers"]:
                assert shared[f"open_water/{c}"] == "results", name
            # the channels: the base makes them, every other point shares them
            if name == S.BASE_POINT:
                assert "channels" not in shared
            else:
                assert shared["channels"] == pts[S.BASE_POINT]["tree"]["results"]

    def test_a_step_reruns_only_the_controllers_it_changes(self, cfg, points):
        plan = S.run_plan(points, cfg["uneven"]["controllers"])
        table = S.design(cfg).set_index("point")
        five = list(cfg["uneven"]["controllers"])
        for name in points:
            step = int(table.loc[name, "step"])
            changed = table.loc[name, "changed"]
            if step <= 0:
                assert plan[name] == five  # the base and a trajectory's first point
            elif changed == "serpenoid.tactile.k_T":
                assert plan[name] == ["serpenoid_T"]
            elif changed == "shc.tactile.k_T":
                assert plan[name] == ["shc_lu_T", "shc_learned_T"]
            else:
                assert plan[name] == five, (name, changed)
        # and a shared run is the same stage key as the one that makes it
        for name, point in points.items():
            for c in five:
                if c not in plan[name]:
                    src = S.run_file(points, name, c).split("/")[-2]
                    assert stage_key(point, "uneven", c) == stage_key(
                        points[src], "uneven", c
                    )


# ------------------------------------------------------------- quantities, Morris


def _points_table(
    names: list[str], values: dict[str, dict[str, float]]
) -> pd.DataFrame:
    """A points.csv: every controller's quantities 1.0 (shares 50/25/25, 10 valid runs)
    unless ``values[point]`` sets ``"<controller>.<column>"``."""
    rows = []
    for name in names:
        for c in _FIVE:
            row = {col: 1.0 for col in S.POINT_COLUMNS}
            row |= {"point": name, "controller": c, "n_runs": 10, "n_valid": 10,
                    "n_cot": 10, "continual_pct": 50.0, "intermittent_pct": 25.0,
                    "ceased_pct": 25.0, "v_se": 0.01, "cot_se": 0.01}  # fmt: skip
            for key, v in values.get(name, {}).items():
                cc, col = key.rsplit(".", 1)
                if cc == c:
                    row[col] = v
            rows.append(row)
    return pd.DataFrame(rows, columns=list(S.POINT_COLUMNS))


class TestMorris:
    def test_a_linear_function_gives_its_slope_and_zero(self, cfg):
        """y = 3 a + 0 b (+ 1): mu*_a = mu_a = 3 per whole range, sigma_a = 0,
        mu*_b = 0."""
        specs = [
            {"key": "contact.mu_k", "low": 0.3, "high": 0.6, "scale": "lin"},
            {"key": "motor.k_p", "low": 25.0, "high": 75.0, "scale": "lin"},
        ]
        toy = _toy(cfg, specs, r=6)
        d = S.design(toy)
        u = {q: d[f"level:{q}"] / (toy["screening"]["levels"] - 1) for q in
             ("contact.mu_k", "motor.k_p")}  # fmt: skip
        values = {
            name: {"serpenoid.v_mean": 1.0 + 3.0 * ua}
            for name, ua in zip(d["point"], u["contact.mu_k"], strict=True)
        }
        pts = _points_table(list(d["point"]), values)
        m = S.morris_indices(toy, d, pts)
        q = m[m["quantity"] == "serpenoid.v_mean"].set_index("parameter")
        assert q.loc["contact.mu_k", "mu_star"] == pytest.approx(3.0, abs=1e-12)
        assert q.loc["contact.mu_k", "mu"] == pytest.approx(3.0, abs=1e-12)
        assert q.loc["contact.mu_k", "sigma"] == pytest.approx(0.0, abs=1e-12)
        assert q.loc["motor.k_p", "mu_star"] == 0.0
        assert q.loc["motor.k_p", "mu_star_conf"] == 0.0
        # a constant quantity has no effect at all
        const = m[m["quantity"] == "serpenoid_T.v_mean"]
        assert (const["mu_star"] == 0).all()

    def test_a_quantity_undefined_somewhere_gets_a_reason(self, cfg):
        specs = [{"key": "contact.mu_k", "low": 0.3, "high": 0.6, "scale": "lin"}]
        toy = _toy(cfg, specs, r=2)
        d = S.design(toy)
        pts = _points_table(list(d["point"]), {d["point"].iloc[2]: {
            "shc_lu.cot_mean": math.nan}})  # fmt: skip
        m = S.morris_indices(toy, d, pts)
        bad = m[m["quantity"] == "shc_lu.cot_mean"]
        assert bad["mu_star"].isna().all()
        assert bad["reason"].iloc[0] == "not finite at 1 of 4 points"
        assert m[m["quantity"] == "level.cot_ratio"]["mu_star"].isna().all()

    def test_levels_are_ours_over_the_papers_midpoints(self):
        from shcsnake.tables import PAPER_TABLE5

        pts = _points_table(["base"], {})
        lv = S.level_quantities(pts).iloc[0]
        mids = [0.5 * (v[5] + v[6]) for v in PAPER_TABLE5.values()]
        assert lv["v_ratio"] == pytest.approx(np.mean([1.0 / m for m in mids]))

    def test_point_quantities_of_hand_made_runs(self):
        runs = pd.DataFrame({
            "experiment": "uneven", "controller": ["a"] * 4 + ["b"],
            "status": ["ok", "ok", "ok", "excluded", "ok"],
            "v_avg": [0.1, 0.2, 0.3, 9.0, 0.05],
            "cot": [1.0, np.nan, 3.0, 9.0, 2.0],
            "progress": ["continual", "ceased", "continual", None, "intermittent"],
        })  # fmt: skip
        q = S.point_quantities("p", runs, ["a", "b"]).set_index("controller")
        assert q.loc["a", "n_runs"] == 4 and q.loc["a", "n_valid"] == 3
        assert q.loc["a", "v_mean"] == pytest.approx(0.2)
        assert q.loc["a", "v_se"] == pytest.approx(0.1 / math.sqrt(3))
        assert q.loc["a", "cot_mean"] == pytest.approx(2.0)  # NaN COT left out
        assert q.loc["a", "v_continual"] == pytest.approx(0.2)
        assert q.loc["a", "continual_pct"] == pytest.approx(200 / 3)
        assert q.loc["b", "intermittent_pct"] == 100.0 and np.isnan(q.loc["b", "v_se"])


# --------------------------------------------------------------------- robustness


class TestRobustness:
    def test_shares_of_a_hand_made_table(self):
        names = ["base", "p0", "p1", "p2", "p3"]
        values = {
            # learned (+T) fastest at p0, p1, p2 (and the base); not at p3
            "base": {"shc_learned_T.v_mean": 2.0},
            "p0": {"shc_learned_T.v_mean": 2.0},
            "p1": {"shc_learned_T.v_mean": 1.5},
            "p2": {"shc_learned_T.v_mean": 1.1},
            "p3": {"shc_learned_T.v_mean": 0.5},
        }
        values["p2"]["serpenoid_T.cot_mean"] = math.nan  # not evaluable there
        values["p1"]["serpenoid_T.cot_mean"] = 0.5  # serpenoid (+T) lowest COT
        rob = S.robustness(_points_table(names, values)).set_index("id")
        fast = rob.loc["learned_T_fastest"]
        assert (fast["holds"], fast["evaluable"], fast["points"]) == (3, 4, 4)
        assert fast["share"] == 0.75 and fast["holds_at_base"] == "True"
        cot = rob.loc["serpenoid_T_lowest_cot"]
        # ties (all 1.0) count as the lowest; p2 cannot be judged
        assert (cot["holds"], cot["evaluable"]) == (3, 3)
        twin = rob.loc["lu_T_beats_twin_v"]  # all equal: never strictly faster
        assert twin["holds"] == 0 and twin["share"] == 0.0
        assert set(rob.index) == {o.id for o in S.ORDERINGS}

    def test_the_pooled_velocity_weighs_each_controllers_valid_runs(self):
        o = next(o for o in S.ORDERINGS if o.id == "shc_T_pooled_faster")
        v = {("shc_lu_T", "n_valid"): 9.0, ("shc_lu_T", "v_mean"): 0.05,
             ("shc_learned_T", "n_valid"): 1.0, ("shc_learned_T", "v_mean"): 0.5,
             ("serpenoid_T", "v_mean"): 0.1}  # fmt: skip
        assert o.test(v) is False  # pooled 0.095 < 0.1, though the plain mean is 0.275
        v[("shc_learned_T", "n_valid")] = 2.0
        assert o.test(v) is True  # pooled 0.1245

    def test_the_orderings_read_the_scorecards_claims(self):
        from shcsnake.scorecard import CLAIMS

        ids = {c.id for c in CLAIMS}
        for o in S.ORDERINGS:
            cited = [w for w in o.source.replace(",", " ").split() if "." in w]
            cited = [w for w in cited if w.startswith(("un.", "disc."))]
            assert all(w in ids for w in cited), (o.id, cited)


# ------------------------------------------------------------------ the command


class TestCommand:
    def test_help(self, capsys):
        for action in ("design", "point", "collect", "report"):
            with pytest.raises(SystemExit) as exc:
                cli_main(["screening", action, "--help"])
            assert exc.value.code == 0
            assert "usage: shcsnake screening" in capsys.readouterr().out

    def test_design_writes_the_design(self, tmp_path, capsys):
        out = tmp_path / "design.csv"
        assert cli_main(["screening", "design", "--config", str(QUICK),
                         "--out", str(out)]) == 0  # fmt: skip
        assert out.read_text() == S.design(load_config(QUICK)).to_csv(
            index=False, float_format="%.10g", lineterminator="\n"
        )

    def test_a_bad_range_is_a_one_line_error_and_writes_nothing(self, tmp_path, capsys):
        bad = tmp_path / "bad.yaml"
        bad.write_text(
            "screening:\n  parameters:\n"
            "    - {key: uneven.width_max, low: 0.4, high: 0.6, scale: lin}\n"
        )
        out = tmp_path / "design.csv"
        code = cli_main(
            ["screening", "design", "--config", str(bad), "--out", str(out)]
        )
        err = capsys.readouterr().err.strip()
        assert code == 2 and len(err.splitlines()) == 1
        assert "screening point p" in err and "lead_in_width" in err
        assert not out.exists()

    def test_report_writes_every_file_from_a_design_and_its_points(self, tmp_path):
        quick = load_config(QUICK)
        d = S.design(quick)
        u = d["level:uneven.sigma"] / (quick["screening"]["levels"] - 1)
        values = {n: {"shc_lu_T.v_mean": 0.05 + 0.04 * x}  # only sigma moves it
                  for n, x in zip(d["point"], u, strict=True)}  # fmt: skip
        values[S.BASE_POINT] = {"shc_lu_T.v_mean": 0.07}
        design, points = tmp_path / "design.csv", tmp_path / "points.csv"
        d.to_csv(design, index=False)
        _points_table(list(d["point"]), values).to_csv(points, index=False)
        out = tmp_path / "out"
        assert cli_main(["screening", "report", "--config", str(QUICK), "--design",
                         str(design), "--points", str(points), "--out",
                         str(out)]) == 0  # fmt: skip
        for name in (*S_REPORT_FILES, "mu_star.png", "mu_star.pdf"):
            assert (out / name).stat().st_size > 0, name
        m = pd.read_csv(out / "morris.csv")
        q = m[m["quantity"] == "level.v_ratio"].set_index("parameter")["mu_star"]
        assert q.idxmax() == "uneven.sigma" and (q.drop("uneven.sigma") == 0).all()
        summary = (out / "summary.md").read_text()
        top = summary.split("## Top parameters for the velocity level")[1]
        assert top.split("| `")[1].startswith("uneven.sigma")

    def test_a_foreign_design_is_refused(self, tmp_path, capsys):
        d = S.design(load_config(QUICK))
        d.loc[1, d.columns[d.columns.str.startswith("level:")][0]] += 1
        design = tmp_path / "design.csv"
        d.to_csv(design, index=False)
        points = tmp_path / "points.csv"
        _points_table(list(d["point"]), {}).to_csv(points, index=False)
        code = cli_main(["screening", "report", "--config", str(QUICK), "--design",
                         str(design), "--points", str(points), "--out",
                         str(tmp_path / "out")])  # fmt: skip
        assert code == 2
        assert "is not the design" in capsys.readouterr().err
        assert not (tmp_path / "out" / "morris.csv").exists()


# -------------------------------------------------------------------- the workflow


def _dry(work: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "2",
         "-s", str(ROOT / "Snakefile"), "--directory", str(work), *extra,
         "--configfile", str(QUICK), "--", "screening"],
        capture_output=True, text=True, check=False, cwd=work,
    )  # fmt: skip


def test_dry_run_runs_each_point_once_and_nothing_it_shares(tmp_path, quick):
    res = _dry(tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]
    jobs = job_counts(res.stdout)
    pts = S.point_configs(quick)
    plan = S.run_plan(pts, quick["uneven"]["controllers"])
    own_channels = [p for p, c in pts.items() if "channels" not in c["tree"]["from"]]
    assert jobs["screening_point"] == len(plan) == len(S.point_names(quick))
    assert jobs["screening_channels"] == len(own_channels) < len(pts)
    assert jobs["learn_weights"] == 1  # the base tree's, for every point
    assert not {r for r in jobs if r.startswith(("simulate", "merge", "generate"))}
    for rule in ("screening_design", "screening_collect", "screening_report"):
        assert jobs[rule] == 1
    assert not (tmp_path / "results").exists()  # a dry run writes nothing


def test_screening_is_not_in_the_default_target(tmp_path):
    res = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "2",
         "-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
         "--configfile", str(QUICK)],
        capture_output=True, text=True, check=False, cwd=tmp_path,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr[-3000:]
    assert not any(r.startswith("screening") for r in job_counts(res.stdout))


def test_slurm_profile_runs_the_study_as_one_group_job(fake_slurm, tmp_path):  # noqa: F811
    """Through workflow/profiles/slurm unchanged: the screening's rules are their own
    group (one connected component, one SLURM job) after the `simulate` group that
    learns the gait; no lone SLURM job."""
    work = tmp_path / "work"
    work.mkdir()
    out = _dry_run(work, "screening")
    assert sorted(re.findall(r"Group job (\w+)", out)) == ["screening", "simulate"]
    ungrouped = set(re.findall(r"^(?:local)?rule (\w+):", out, re.M))
    assert ungrouped <= _local_rules(), ungrouped - _local_rules()


# ------------------------------------------------------------------- a real run


@pytest.mark.slow
def test_quick_screening_end_to_end(tmp_path, quick):
    res = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "2",
         "-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
         "--configfile", str(QUICK), "--", "screening"],
        capture_output=True, text=True, check=False, cwd=tmp_path,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr[-3000:]
    out = tmp_path / "results" / "screening"
    design = pd.read_csv(out / "design.csv")
    assert list(design["point"]) == S.point_names(quick)
    points = pd.read_csv(out / "points.csv")
    assert len(points) == len(design) * len(quick["uneven"]["controllers"])
    assert (points["n_runs"] == quick["screening"]["n_channels"]).all()
    morris = pd.read_csv(out / "morris.csv")
    k = len(quick["screening"]["parameters"])
    n_quantities = len(S.QUANTITIES) * 5 + len(S.LEVEL_QUANTITIES)
    assert len(morris) == k * n_quantities
    finite = morris.dropna(subset=["mu_star"])
    assert (finite["mu_star"] >= finite["mu"].abs() - 1e-12).all()
    rob = pd.read_csv(out / "robustness.csv")
    assert rob["share"].dropna().between(0, 1).all()
    for name in ("summary.md", "robustness.md", "mu_star.png", "mu_star.pdf"):
        assert (out / name).stat().st_size > 0
    # the points' configs were written, and the runs are the points' own
    runs = pd.read_parquet(out / "points" / "p000" / "uneven.parquet")
    assert set(runs["controller"].astype(str)) == set(quick["uneven"]["controllers"])
    # a second run has nothing to do
    again = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "2",
         "-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
         "--configfile", str(QUICK), "--", "screening"],
        capture_output=True, text=True, check=False, cwd=tmp_path,
    )  # fmt: skip
    assert "Nothing to be done" in again.stdout + again.stderr
