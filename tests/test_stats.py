"""Tests of shcsnake.stats (paper §2.3.3, §3.3; SPEC §7)."""

from __future__ import annotations

import math
import os

import numpy as np
import pandas as pd
import pytest
import scikit_posthocs as sp
from scipy import special
from scipy import stats as ss

from shcsnake import stats as st
from shcsnake.stats.bca import _acceleration
from shcsnake.stats.kruskal import _kruskal_h
from shcsnake.stats.writers import _write_csv_atomic


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20250107)


def frame(groups: dict) -> pd.DataFrame:
    """Long frame with columns ``g`` and ``v`` from ``{label: values}``."""
    rows = [(g, float(v)) for g, vals in groups.items() for v in vals]
    return pd.DataFrame(rows, columns=["g", "v"])


# hand-worked example with ties: pooled 1 2 2 3 3 4 5 6 -> ranks 1 2.5 2.5 4.5 4.5 6 7 8
TIED = {"a": [1, 2, 2], "b": [3, 3, 4], "c": [5, 6]}


def random_frame(rng: np.random.Generator, k: int = 5, n: int = 30) -> pd.DataFrame:
    shift = np.repeat(np.linspace(0.0, 1.0, k), n)
    v = np.round(rng.normal(size=k * n) + shift, 1)  # rounding makes ties
    return pd.DataFrame({"g": np.repeat([f"g{i}" for i in range(k)], n), "v": v})


class TestGroupOrder:
    def test_group_order_first_appearance(self):
        df = pd.DataFrame({"g": ["z", "a", "z", "m"], "v": [1.0, 2, 3, 4]})
        assert st.group_order(df, "g") == ("z", "a", "m")

    def test_group_order_ordered_categorical_skips_unused(self):
        cat = pd.CategoricalDtype(["s", "sT", "lu", "luT", "lrn"], ordered=True)
        df = pd.DataFrame(
            {"g": pd.Series(["lrn", "s", "lu", "s"], dtype=cat), "v": 1.0}
        )
        assert st.group_order(df, "g") == ("s", "lu", "lrn")

    def test_group_order_unordered_categorical_first_appearance(self):
        cat = pd.CategoricalDtype(["a", "b", "c"], ordered=False)
        df = pd.DataFrame({"g": pd.Series(["c", "a"], dtype=cat), "v": 1.0})
        assert st.group_order(df, "g") == ("c", "a")

    def test_group_order_explicit_and_repeated(self):
        df = frame(TIED)
        assert st.group_order(df, "g", ["c", "a"]) == ("c", "a")
        with pytest.raises(ValueError, match="repeat"):
            st.group_order(df, "g", ["a", "a"])

    def test_group_order_missing_label_not_a_group(self):
        df = pd.DataFrame({"g": ["a", None, "b"], "v": [1.0, 2, 3]})
        assert st.group_order(df, "g") == ("a", "b")


class TestKruskalWallis:
    def test_kruskal_wallis_hand_worked_ties(self):
        r = st.kruskal_wallis(frame(TIED), "v", "g")
        # rank sums 6, 15, 15; H0 = 12/(8*9) (36/3 + 225/3 + 225/2) - 27 = 6.25
        # tie correction 1 - (6 + 6)/(8**3 - 8) = 41/42 -> H = 6.25 * 42/41
        H = 6.25 * 42 / 41
        assert r.H == pytest.approx(H, rel=1e-12)
        assert r.p == pytest.approx(math.exp(-H / 2), rel=1e-12)  # chi2(2) survival
        assert (r.df, r.n, r.n_total, r.reason) == (2, (3, 3, 2), 8, "")
        assert r.statistic == r.H and r.pvalue == r.p

    def test_kruskal_wallis_matches_scipy(self, rng):
        df = random_frame(rng)
        r = st.kruskal_wallis(df, "v", "g")
        ref = ss.kruskal(*[df.v[df.g == g] for g in r.groups])
        assert (r.H, r.p) == pytest.approx((ref.statistic, ref.pvalue), rel=1e-12)

    def test_kruskal_wallis_nan_dropped_and_counted(self):
        df = frame({"a": [1, 2, np.nan, 2], "b": [3, 3, 4, np.inf], "c": [5, 6]})
        r = st.kruskal_wallis(df, "v", "g")
        assert r.n_dropped == (1, 1, 0)
        assert r.H == pytest.approx(6.25 * 42 / 41)

    @pytest.mark.filterwarnings("error")
    def test_kruskal_wallis_empty_group_tested_without_it(self):
        df = frame({**TIED, "d": [np.nan, np.nan]})
        r = st.kruskal_wallis(df, "v", "g")
        assert r.df == 2 and r.n == (3, 3, 2, 0) and r.n_dropped == (0, 0, 0, 2)
        assert r.H == pytest.approx(6.25 * 42 / 41)
        assert "'d'" in r.reason

    @pytest.mark.filterwarnings("error")
    @pytest.mark.parametrize(
        ("groups", "why"),
        [
            ({"a": [1, 2, 3]}, "at least 2 groups"),
            ({"a": [1, 2], "b": [np.nan]}, "at least 2 groups"),
            ({"a": [2, 2], "b": [2, 2, 2]}, "identical"),
            ({}, "at least 2 groups"),
        ],
    )
    def test_kruskal_wallis_degenerate_gives_nan(self, groups, why):
        df = frame(groups) if groups else pd.DataFrame({"g": [], "v": []})
        r = st.kruskal_wallis(df, "v", "g")
        assert math.isnan(r.H) and math.isnan(r.p)
        assert why in r.reason

    def test_kruskal_wallis_single_values_per_group_work(self):
        r = st.kruskal_wallis(frame({"a": [1], "b": [2], "c": [3]}), "v", "g")
        assert math.isfinite(r.H) and r.reason == ""

    def test_kruskal_wallis_rejects_bad_columns(self):
        df = frame(TIED)
        with pytest.raises(ValueError, match="'w'"):
            st.kruskal_wallis(df, "w", "g")
        with pytest.raises(ValueError, match="numeric"):
            st.kruskal_wallis(df.assign(v=df.v.astype(str)), "v", "g")


class TestDunnSidak:
    def test_dunn_sidak_hand_worked_ties(self):
        r = st.dunn_sidak(frame(TIED), "v", "g")
        t = r.table.set_index(["group_a", "group_b"])
        assert t.loc[("a", "b"), ["mean_rank_a", "mean_rank_b"]].tolist() == [2.0, 5.0]
        assert t.loc[("a", "c"), "mean_rank_diff"] == -5.5
        # tie sum (2**3 - 2) * 2 = 12 -> 12 / (12 * 7) = 1/7
        assert r.tie_correction == pytest.approx(1 / 7)
        # se(a, c) = sqrt((8*9/12 - 1/7) (1/3 + 1/2)) = sqrt(205/42)
        z = -5.5 / math.sqrt(205 / 42)
        assert t.loc[("a", "c"), "z"] == pytest.approx(z, rel=1e-12)
        p = 2 * ss.norm.sf(abs(z))
        assert t.loc[("a", "c"), "p"] == pytest.approx(p, rel=1e-10)
        assert t.loc[("a", "c"), "p_adj"] == pytest.approx(1 - (1 - p) ** 3, rel=1e-10)
        # z_crit at the Sidak level 1 - 0.95**(1/3)
        assert r.m == 3
        assert r.z_crit == pytest.approx(ss.norm.ppf(1 - (1 - 0.95 ** (1 / 3)) / 2))
        lo = -5.5 - r.z_crit * math.sqrt(205 / 42)
        assert t.loc[("a", "c"), "lower"] == pytest.approx(lo, rel=1e-12)

    def test_dunn_sidak_matches_posthoc_dunn(self, rng):
        df = random_frame(rng)
        t = st.dunn_sidak(df, "v", "g").table
        ref = sp.posthoc_dunn(df, val_col="v", group_col="g", p_adjust="sidak")
        raw = sp.posthoc_dunn(df, val_col="v", group_col="g")
        for row in t.itertuples():
            assert row.p_adj == pytest.approx(
                ref.loc[row.group_a, row.group_b], rel=1e-12
            )
            # posthoc_dunn's p is 2 sf(|z|): invert it to check our z and SE
            assert abs(row.z) == pytest.approx(
                ss.norm.isf(raw.loc[row.group_a, row.group_b] / 2), rel=1e-8
            )

    def test_dunn_sidak_mean_ranks_match_pooled_ranking(self, rng):
        df = random_frame(rng, k=3, n=11)
        t = st.dunn_sidak(df, "v", "g").table
        means = df.assign(r=ss.rankdata(df.v)).groupby("g").r.mean()
        for row in t.itertuples():
            assert row.mean_rank_a == pytest.approx(means[row.group_a])
            assert row.mean_rank_diff == pytest.approx(
                means[row.group_a] - means[row.group_b]
            )

    @pytest.mark.parametrize("seed", range(12))
    @pytest.mark.parametrize("alpha", [0.05, 0.2])
    def test_dunn_sidak_interval_excludes_zero_iff_significant(self, seed, alpha):
        rng = np.random.default_rng(seed)
        df = random_frame(rng, k=4, n=int(rng.integers(5, 25)))
        t = st.dunn_sidak(df, "v", "g", alpha=alpha).table
        excludes = (t.lower > 0) | (t.upper < 0)
        assert (excludes == (t.p_adj < alpha)).all()
        assert (t.significant == (t.p_adj < alpha)).all()

    def test_dunn_sidak_interval_excludes_zero_on_clear_difference(self):
        df = frame({"lo": np.arange(10), "hi": np.arange(100, 110), "mid": [50] * 3})
        t = st.dunn_sidak(df, "v", "g").table.set_index(["group_a", "group_b"])
        assert t.loc[("lo", "hi"), "upper"] < 0 and t.loc[("lo", "hi"), "p_adj"] < 0.05

    def test_dunn_sidak_pair_order_follows_group_order(self):
        df = frame(TIED)
        t = st.dunn_sidak(df, "v", "g", order=["c", "a", "b"]).table
        assert list(zip(t.group_a, t.group_b, strict=True)) == [
            ("c", "a"),
            ("c", "b"),
            ("a", "b"),
        ]
        assert t.mean_rank_diff.iloc[0] == 5.5
        assert list(t.columns) == list(st.DUNN_COLUMNS)

    @pytest.mark.filterwarnings("error")
    def test_dunn_sidak_empty_group_pairs_are_nan(self):
        df = frame({**TIED, "d": [np.nan]})
        r = st.dunn_sidak(df, "v", "g")
        t = r.table
        assert r.m == 3 and len(t) == 6
        with_d = t[(t.group_b == "d")]
        assert with_d.p_adj.isna().all() and with_d.reason.str.contains("'d'").all()
        ref = st.dunn_sidak(frame(TIED), "v", "g").table
        np.testing.assert_allclose(t[t.group_b != "d"].p_adj, ref.p_adj)

    @pytest.mark.filterwarnings("error")
    def test_dunn_sidak_constant_data_is_nan(self):
        r = st.dunn_sidak(frame({"a": [1, 1], "b": [1, 1, 1]}), "v", "g")
        assert r.reason == "all values are identical"
        assert r.table.p_adj.isna().all() and r.table.lower.isna().all()
        assert (r.table.mean_rank_diff == 0).all()

    @pytest.mark.filterwarnings("error")
    def test_dunn_sidak_one_group_gives_empty_table(self):
        r = st.dunn_sidak(frame({"a": [1, 2, 3]}), "v", "g")
        assert r.table.empty and r.m == 0 and "at least 2" in r.reason

    def test_dunn_sidak_rejects_bad_alpha(self):
        with pytest.raises(ValueError, match="alpha"):
            st.dunn_sidak(frame(TIED), "v", "g", alpha=1.5)


class TestBCaFromDistribution:
    # x = [1, 2, 3, 4, 10]: mean 4; jackknife means 4.75, 4.5, 4.25, 4, 2.5 (mean 4)
    # d = 4 - theta_(i) = -0.75, -0.5, -0.25, 0, 1.5
    # a = sum d^3 / (6 (sum d^2)^1.5) = 2.8125 / (6 * 3.125**1.5)
    X = np.array([1.0, 2.0, 3.0, 4.0, 10.0])
    A = 2.8125 / (6 * 3.125**1.5)
    # fixed "bootstrap distribution" of 10 values, one tie with the estimate 4
    TB = np.array([2.0, 2.6, 3.0, 3.4, 3.8, 4.0, 4.4, 5.0, 5.6, 7.0])

    def test_acceleration_hand_computed(self):
        assert _acceleration(self.X) == pytest.approx(self.A, rel=1e-12)
        assert self.A == pytest.approx(0.0848528137, rel=1e-9)

    def test_bca_from_distribution_hand_computed(self):
        # p0 = (5 below + 0.5 tie) / 10 = 0.55
        z0 = special.ndtri(0.55)
        z = special.ndtri(0.025)
        a1 = special.ndtr(z0 + (z0 + z) / (1 - self.A * (z0 + z)))
        a2 = special.ndtr(z0 + (z0 - z) / (1 - self.A * (z0 - z)))

        # linear interpolation at h = (B - 1) q on the sorted distribution
        def quantile(q):
            h = 9 * q
            i = int(math.floor(h))
            return self.TB[i] + (h - i) * (self.TB[min(i + 1, 9)] - self.TB[i])

        got = st.bca_from_distribution(self.X, self.TB, 0.95)
        assert got.lower == pytest.approx(quantile(a1), rel=1e-12)
        assert got.upper == pytest.approx(quantile(a2), rel=1e-12)
        # by hand: z0 = 0.125661, z = -1.959964, a = 0.0848528
        # a1 = Phi(z0 + (-1.834303 / 1.155645)) = Phi(-1.461593) = 0.071926
        # a2 = Phi(z0 + (2.085625 / 0.823030)) = Phi(2.659743) = 0.996090
        # h = 9 a: 0.647334 -> 2 + 0.647334 * 0.6; 8.964810 -> 5.6 + 0.964810 * 1.4
        assert (a1, a2) == pytest.approx((0.071926, 0.996090), abs=2e-6)
        assert (got.lower, got.upper) == pytest.approx((2.388400, 6.950734), abs=1e-5)

    def test_bca_from_distribution_order_of_theta_b_irrelevant(self, rng):
        got = st.bca_from_distribution(self.X, rng.permutation(self.TB))
        assert got == st.bca_from_distribution(self.X, self.TB)

    def test_bca_from_distribution_equals_scipy_same_distribution(self, rng):
        x = rng.gamma(2.0, size=40)
        res = ss.bootstrap(
            (x,), np.mean, method="BCa", n_resamples=20_000, random_state=rng
        )
        got = st.bca_from_distribution(x, res.bootstrap_distribution)
        ci = res.confidence_interval
        assert (got.lower, got.upper) == pytest.approx((ci.low, ci.high), rel=1e-10)

    def test_bca_from_distribution_close_to_scipy_big_b(self, rng):
        x = rng.lognormal(size=30)
        tb = x[rng.integers(0, x.size, (200_000, x.size))].mean(axis=1)
        got = st.bca_from_distribution(x, tb)
        ci = ss.bootstrap(
            (x,), np.mean, method="BCa", n_resamples=200_000, random_state=rng
        ).confidence_interval
        width = ci.high - ci.low
        assert abs(got.lower - ci.low) < 0.02 * width
        assert abs(got.upper - ci.high) < 0.02 * width

    def test_bca_from_distribution_degenerate_is_nan(self):
        assert all(map(math.isnan, st.bca_from_distribution([3.0, 3.0], [3.0] * 5)))
        assert all(map(math.isnan, st.bca_from_distribution([3.0], [3.0])))
        # every resample below the estimate: p0 = 0, z0 = -inf
        assert all(map(math.isnan, st.bca_from_distribution(self.X, [1.0, 2.0])))

    def test_percentile_from_distribution(self):
        got = st.percentile_from_distribution(np.arange(101.0), 0.9)
        assert got == pytest.approx((5.0, 95.0), rel=1e-12)


class TestBCaInterval:
    def test_bca_interval_equals_scipy_call(self, rng):
        x = rng.normal(size=25)
        r = st.bca_interval(
            x, rng=np.random.default_rng(5), n_resamples=2000, group="g"
        )
        ci = ss.bootstrap(
            (x,),
            np.mean,
            method="BCa",
            n_resamples=2000,
            random_state=np.random.default_rng(5),
        ).confidence_interval
        assert (r.lower, r.upper) == (ci.low, ci.high)
        assert r.group == "g" and r.n == 25 and r.mean == pytest.approx(x.mean())
        assert r.lower < r.mean < r.upper and r.reason == ""

    def test_group_rng_is_spawned_seed_sequence(self):
        ref = np.random.default_rng(np.random.SeedSequence(123, spawn_key=(6, 4)))
        assert st.group_rng(123, 4).random(3).tolist() == ref.random(3).tolist()
        assert st.group_rng(123, 4).random() != st.group_rng(123, 3).random()

    def test_bca_interval_same_seed_identical(self, rng):
        x = rng.normal(size=20)
        a = st.bca_interval(x, rng=st.group_rng(7, 2), n_resamples=1000)
        b = st.bca_interval(x, rng=st.group_rng(7, 2), n_resamples=1000)
        c = st.bca_interval(x, rng=st.group_rng(8, 2), n_resamples=1000)
        assert a == b and a != c

    @pytest.mark.filterwarnings("error")
    @pytest.mark.parametrize(
        ("x", "n", "n_dropped", "why", "mean"),
        [
            ([], 0, 0, "no finite values", math.nan),
            ([np.nan, np.nan], 0, 2, "no finite values", math.nan),
            ([1.5], 1, 0, "only one value", 1.5),
            ([2.0, 2.0, 2.0], 3, 0, "constant", 2.0),
            ([2.0, np.nan, 2.0, np.inf], 2, 2, "constant", 2.0),
        ],
    )
    def test_bca_interval_degenerate_gives_nan(self, x, n, n_dropped, why, mean):
        r = st.bca_interval(x, rng=np.random.default_rng(0), n_resamples=100)
        assert (r.n, r.n_dropped) == (n, n_dropped)
        assert math.isnan(r.lower) and math.isnan(r.upper)
        assert why in r.reason
        assert (math.isnan(r.mean) and math.isnan(mean)) or r.mean == mean

    @pytest.mark.filterwarnings("error")
    def test_bca_interval_two_values_does_not_raise(self):
        r = st.bca_interval([1.0, 2.0], rng=np.random.default_rng(0), n_resamples=200)
        assert (r.n, r.mean, r.lower, r.upper, r.reason) == (2, 1.5, 1.0, 2.0, "")

    @pytest.mark.filterwarnings("error")
    def test_bca_interval_degenerate_bootstrap_distribution_is_nan(self):
        # one resample lies on one side of the estimate: p0 = 0 or 1, z0 infinite
        r = st.bca_interval(
            [0.0, 1.0, 5.0], rng=np.random.default_rng(0), n_resamples=1
        )
        assert math.isnan(r.lower) and math.isnan(r.upper) and r.mean == 2.0
        assert r.reason.startswith("BCa interval undefined")

    def test_bca_interval_rejects_bad_arguments(self):
        with pytest.raises(ValueError, match="n_resamples"):
            st.bca_interval([1.0, 2.0], rng=np.random.default_rng(0), n_resamples=0)
        with pytest.raises(ValueError, match="confidence"):
            st.bca_interval([1.0, 2.0], rng=np.random.default_rng(0), confidence=95)

    def test_bca_by_group_independent_of_other_groups(self, rng):
        a, b = rng.normal(size=15), rng.normal(size=15)
        one = st.bca_by_group(
            frame({"a": a, "b": b}), "v", "g", seed=3, n_resamples=500
        )
        two = st.bca_by_group(
            frame({"a": a[:5] * 10, "b": b}), "v", "g", seed=3, n_resamples=500
        )
        assert one[1] == two[1] and one[0] != two[0]
        assert one[1] == st.bca_interval(
            b, rng=st.group_rng(3, 1), n_resamples=500, group="b"
        )

    def test_bca_by_group_counts_dropped(self):
        df = frame({"a": [1.0, np.nan, 3.0, 4.0], "b": [np.nan]})
        r = st.bca_by_group(df, "v", "g", seed=0, n_resamples=200)
        assert [(x.group, x.n, x.n_dropped) for x in r] == [("a", 3, 1), ("b", 0, 1)]


class TestBootstrapConvergence:
    def test_bootstrap_convergence_shape_and_last_row(self, rng):
        x = rng.gamma(2.0, size=30)
        conv = st.bootstrap_convergence(
            x, rng=st.group_rng(11, 0), n_resamples=3000, step=250
        )
        assert list(conv.columns) == [
            "n_resamples",
            "method",
            "lower",
            "upper",
            "reason",
        ]
        assert sorted(conv.n_resamples.unique()) == list(range(250, 3001, 250))
        assert set(conv.method) == {"percentile", "BCa"}
        last = conv[(conv.n_resamples == 3000) & (conv.method == "BCa")].iloc[0]
        ref = st.bca_interval(x, rng=st.group_rng(11, 0), n_resamples=3000)
        assert (last.lower, last.upper) == pytest.approx(
            (ref.lower, ref.upper), rel=1e-12
        )

    def test_bootstrap_convergence_prefix_matches_direct(self, rng):
        x = rng.normal(size=12)
        conv = st.bootstrap_convergence(
            x, rng=np.random.default_rng(4), n_resamples=1000, step=300
        )
        tb = ss.bootstrap(
            (x,), np.mean, n_resamples=1000, random_state=np.random.default_rng(4)
        ).bootstrap_distribution
        assert list(conv.n_resamples.unique()) == [300, 600, 900, 1000]
        row = conv[(conv.n_resamples == 600) & (conv.method == "BCa")].iloc[0]
        assert (row.lower, row.upper) == st.bca_from_distribution(x, tb[:600])
        row = conv[(conv.n_resamples == 300) & (conv.method == "percentile")].iloc[0]
        assert (row.lower, row.upper) == st.percentile_from_distribution(tb[:300])

    def test_bootstrap_convergence_converges(self, rng):
        x = rng.normal(size=40)
        conv = st.bootstrap_convergence(
            x, rng=np.random.default_rng(1), n_resamples=20_000, step=1000
        )
        bca = conv[conv.method == "BCa"].set_index("n_resamples")
        spread = bca.loc[10_000:, "lower"].max() - bca.loc[10_000:, "lower"].min()
        assert spread < 0.05 * (bca.upper.iloc[-1] - bca.lower.iloc[-1])

    @pytest.mark.filterwarnings("error")
    def test_bootstrap_convergence_degenerate(self):
        conv = st.bootstrap_convergence(
            [1.0, 1.0], rng=np.random.default_rng(0), n_resamples=200, step=100
        )
        assert (
            conv.lower.isna().all()
            and (conv.reason == "constant data (all values equal)").all()
        )


class TestPower:
    def test_anova_sample_size_paper_61(self):
        r = st.anova_sample_size(effect_size=0.25, alpha=0.05, power=0.95, k_groups=5)
        assert r.nobs_total == pytest.approx(301.9, abs=0.05)
        assert r.n_per_group == 61
        assert r.achieved_power == pytest.approx(0.952, abs=5e-4)
        assert r.achieved_power >= 0.95

    def test_anova_power_monotone_and_consistent(self):
        r = st.anova_sample_size()
        assert st.anova_power(r.nobs_total) == pytest.approx(0.95, abs=1e-6)
        assert st.anova_power(60 * 5) < 0.95 < st.anova_power(305)


class TestRunStats:
    def test_run_stats_writes_three_csvs(self, tmp_path, rng):
        df = random_frame(rng, k=3, n=15)
        res = st.run_stats(df, "v", "g", tmp_path / "out", seed=1, n_resamples=500)
        kw = pd.read_csv(tmp_path / "out" / "kruskal.csv")
        dunn = pd.read_csv(tmp_path / "out" / "dunn.csv")
        bca = pd.read_csv(tmp_path / "out" / "bca.csv")
        assert {"H", "p", "df", "n_total", "reason"} <= set(kw.columns)
        assert {
            "group_a",
            "group_b",
            "mean_rank_diff",
            "lower",
            "upper",
            "z",
            "p_adj",
        } <= set(dunn.columns)
        assert list(bca.columns) == [
            "group",
            "n",
            "n_dropped",
            "mean",
            "lower",
            "upper",
            "lower_mcse",
            "upper_mcse",
            "mc_replicates",
            "reason",
        ]
        assert (bca.mc_replicates == st.MC_REPLICATES).all()
        assert (bca.lower_mcse > 0).all() and (bca.upper_mcse > 0).all()
        assert kw.H[0] == pytest.approx(res.kruskal.H) and kw.n_total[0] == 45
        assert len(dunn) == 3 and list(bca.group) == ["g0", "g1", "g2"]
        assert not [p for p in os.listdir(tmp_path / "out") if p.endswith(".tmp")]

    def test_run_stats_same_seed_identical_files(self, tmp_path, rng):
        df = random_frame(rng, k=3, n=10)
        st.run_stats(df, "v", "g", tmp_path / "a", seed=9, n_resamples=300)
        st.run_stats(df, "v", "g", tmp_path / "b", seed=9, n_resamples=300)
        for name in ("kruskal.csv", "dunn.csv", "bca.csv"):
            assert (tmp_path / "a" / name).read_bytes() == (
                tmp_path / "b" / name
            ).read_bytes()

    @pytest.mark.filterwarnings("error")
    def test_run_stats_degenerate_input_writes_nan(self, tmp_path):
        df = frame({"a": [1.0], "b": [np.nan, np.nan]})
        res = st.run_stats(df, "v", "g", tmp_path, seed=0, n_resamples=100)
        kw = pd.read_csv(tmp_path / "kruskal.csv")
        bca = pd.read_csv(tmp_path / "bca.csv")
        assert math.isnan(kw.H[0]) and isinstance(kw.reason[0], str)
        assert bca.lower.isna().all() and bca.n_dropped.tolist() == [0, 2]
        assert res.dunn.table.p_adj.isna().all()

    def test_write_csv_atomic_replaces_existing(self, tmp_path):
        path = tmp_path / "x.csv"
        path.write_text("old\n")
        _write_csv_atomic(pd.DataFrame({"a": [1]}), path)
        assert path.read_text() == "a\n1\n"
        assert os.listdir(tmp_path) == ["x.csv"]


class TestPowerAnalysis:
    def test_power_analysis_reads_the_config_keys(self, cfg):
        r = st.power_analysis(cfg)
        assert (r["effect_size"], r["alpha"], r["power"]) == (0.25, 0.05, 0.95)
        assert r["k_groups"] == len(cfg["uneven"]["controllers"]) == 5
        assert r["n_per_group"] == 61 and r["n_channels"] == 65
        assert r["achieved_power"] >= 0.95
        assert r["power_at_n_channels"] == pytest.approx(st.anova_power(5 * 65))

    def test_power_analysis_follows_changed_keys(self, cfg):
        import copy

        c = copy.deepcopy(cfg)
        c["stats"].update(power_effect_size=0.4, power_target=0.8, power_alpha=0.01)
        c["uneven"]["controllers"] = c["uneven"]["controllers"][:3]
        c["uneven"]["n_channels"] = 10
        r = st.power_analysis(c)
        ref = st.anova_sample_size(effect_size=0.4, alpha=0.01, power=0.8, k_groups=3)
        assert r["k_groups"] == 3 and r["n_per_group"] == ref.n_per_group
        assert r["n_per_group"] < 61
        assert r["power_at_n_channels"] == pytest.approx(
            st.anova_power(30, effect_size=0.4, alpha=0.01, k_groups=3)
        )
        assert r["power_at_n_channels"] < 0.8  # 10 channels are too few

    def test_write_power_one_row(self, cfg, tmp_path):
        path = st.write_power(st.power_analysis(cfg), tmp_path / "s" / "power.csv")
        df = pd.read_csv(path)
        assert list(df.columns) == list(st.POWER_COLUMNS) and len(df) == 1
        assert df.loc[0, "n_per_group"] == 61
        assert df.loc[0, "nobs_total"] == pytest.approx(301.93, abs=0.005)


class TestMonteCarloError:
    def test_replicate_streams_are_independent_of_the_reported_one(self):
        draws = {
            key: st.group_rng(5, 2, *key).integers(0, 2**62, 4).tolist()
            for key in ((), (1,), (2,))
        }
        assert len({tuple(v) for v in draws.values()}) == 3
        ref = np.random.default_rng(np.random.SeedSequence(5, spawn_key=(6, 2, 1)))
        assert draws[(1,)] == ref.integers(0, 2**62, 4).tolist()

    def test_mc_error_does_not_change_the_reported_interval(self, rng):
        df = frame({"a": rng.lognormal(0, 1, 30), "b": rng.normal(5, 1, 25)})
        plain = st.bca_by_group(df, "v", "g", seed=3, n_resamples=500)
        with_mc = st.bca_by_group(
            df, "v", "g", seed=3, n_resamples=500, mc_replicates=6
        )
        for p, m in zip(plain, with_mc, strict=True):
            assert (p.lower, p.upper, p.mean) == (m.lower, m.upper, m.mean)
            assert np.isnan(p.lower_mcse) and p.mc_replicates == 0
            assert m.lower_mcse > 0 and m.upper_mcse > 0 and m.mc_replicates == 6

    def test_mc_error_is_the_spread_over_seeds_and_shrinks_with_b(self):
        x = np.random.default_rng(11).lognormal(0.0, 1.2, 50)  # skewed, like COT
        se_1k = st.bca_mc_error(x, seed=1, k=0, replicates=30, n_resamples=1000)
        # by hand: the standard deviation of the bounds of 30 seeds
        bounds = np.array(
            [
                (r.lower, r.upper)
                for r in (
                    st.bca_interval(x, rng=st.group_rng(1, 0, j), n_resamples=1000)
                    for j in range(1, 31)
                )
            ]
        )
        np.testing.assert_allclose(se_1k, bounds.std(axis=0, ddof=1))
        # Monte-Carlo error ~ 1/sqrt(B): 4x the resamples, about half the error
        se_4k = st.bca_mc_error(x, seed=1, k=0, replicates=30, n_resamples=4000)
        ratio = np.asarray(se_4k) / np.asarray(se_1k)
        assert np.all((ratio > 0.3) & (ratio < 0.75)), ratio
        # the skewed upper tail is the less precise bound
        assert se_1k.upper > se_1k.lower

    def test_mc_error_degenerate_is_nan(self):
        assert np.isnan(st.bca_mc_error([2.0] * 5, seed=1, k=0, replicates=4)).all()
        assert np.isnan(
            st.bca_mc_error([1.0, 2.0, 4.0], seed=1, k=0, replicates=1)
        ).all()

    @pytest.mark.parametrize(
        "value, error, text, rounded",
        [
            (0.0226581, 0.00011, "0.0227 ± 0.0001", 0.0227),
            (2.01946, 0.027, "2.02 ± 0.03", 2.02),
            (1.57803, 0.0096, "1.58 ± 0.01", 1.58),  # error rounds up a decade
            (369.21, 23.0, "370 ± 20", 370.0),
            (1234.5, 260.0, "1200 ± 300", 1200.0),
            (0.41718, float("nan"), "0.4172", 0.41718),
            (0.41718, 0.0, "0.4172", 0.41718),
            (float("nan"), 0.1, "—", None),
        ],
    )
    def test_digits_follow_the_error(self, value, error, text, rounded):
        assert st.format_with_error(value, error) == text
        if rounded is not None:
            assert st.round_to_error(value, error) == rounded


class TestStableFrom:
    @pytest.mark.parametrize(
        "bound, error, expected",
        [
            ([1.5, 1.2, 1.31, 1.29], 0.05, 300),  # enters the band at 300, stays
            ([1.31, 1.2, 1.31, 1.29], 0.05, 300),  # inside early, leaves, re-enters
            ([1.3, 1.3, 1.3, 1.3], 0.05, 100),  # stable from the start
            ([1.3, 1.3, 1.3, 1.5], 0.05, None),  # the last prefix is outside
            ([1.5, 1.2, 1.31, 1.29], float("nan"), None),  # no error known
        ],
    )
    def test_stable_from(self, bound, error, expected):
        assert st.stable_from([100, 200, 300, 400], bound, 1.3, error) == expected


# ------------------------------------- the library steps computed host-independently


# statsmodels' own log1p(-p) warns at p = 1 (the case the last element pins)
@pytest.mark.filterwarnings("ignore:divide by zero encountered in log1p")
def test_sidak_adjust_is_statsmodels_sidak(rng):
    """st.sidak_adjust is multipletests(method="sidak")'s formula and values (its
    NumPy expm1/log1p are CPU-dispatched; ours are libm's)."""
    from statsmodels.stats.multitest import multipletests

    for m in (1, 3, 10, 21):
        p = np.concatenate([rng.uniform(0, 1, m - 1), [1.0]])
        want = multipletests(p, method="sidak")[1]
        np.testing.assert_allclose(st.sidak_adjust(p), want, rtol=1e-15, atol=0)
    # 1 − (1 − p)^m by hand; p = 1 stays 1
    assert st.sidak_adjust([0.5, 0.5]).tolist() == [0.75, 0.75]
    assert st.sidak_adjust([1.0, 0.0]).tolist() == [1.0, 0.0]


def test_dunn_p_adj_is_posthoc_dunn_sidak(rng):
    df = pd.DataFrame(
        {"v": rng.normal(size=60).round(1), "g": np.repeat(list("abcde"), 12)}
    )
    got = st.dunn_sidak(df, "v", "g").table
    want = sp.posthoc_dunn(df, val_col="v", group_col="g", p_adjust="sidak")
    for r in got.itertuples():
        assert r.p_adj == pytest.approx(want.loc[r.group_a, r.group_b], rel=1e-15)


_LIBRARY_AT_BASELINE = """
import json, numpy as np
from scipy import stats as ss
from statsmodels.stats.multitest import multipletests
rng = np.random.default_rng(7)
out = {"kw": [], "bca": [], "sidak": []}
for _ in range(150):
    k = int(rng.integers(2, 6))
    g = [rng.normal(size=int(rng.integers(1, 25))).round(int(rng.integers(0, 3))).tolist()
         for _ in range(k)]
    if np.ptp(np.concatenate(g)) == 0:
        continue
    r = ss.kruskal(*g)
    out["kw"].append([g, float(r.statistic), float(r.pvalue)])
for seed in range(40):
    x = rng.lognormal(size=int(rng.integers(3, 70)))
    ci = ss.bootstrap((x,), np.mean, method="BCa", n_resamples=1000,
                      random_state=np.random.default_rng(seed)).confidence_interval
    out["bca"].append([x.tolist(), seed, float(ci.low), float(ci.high)])
p = rng.uniform(0, 1, 10)
out["sidak"] = [p.tolist(), multipletests(p, method="sidak")[1].tolist()]
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def library_at_baseline(at_numpy_baseline) -> dict:
    """scipy's Kruskal-Wallis and BCa and statsmodels' Šidák as a host without NumPy's
    SIMD dispatch computes them (json round-trips floats exactly)."""
    import json

    return json.loads(at_numpy_baseline(_LIBRARY_AT_BASELINE))


def test_kruskal_h_is_scipys_at_numpy_baseline(library_at_baseline):
    """stats.kruskal._kruskal_h mirrors scipy.stats.kruskal (with ties) to the last bit, as
    scipy computes it with NumPy's baseline loops, on any host."""
    for groups, h, p in library_at_baseline["kw"]:
        assert _kruskal_h([np.asarray(g) for g in groups]) == (h, p)


def test_bca_interval_is_scipys_at_numpy_baseline(library_at_baseline):
    """bca_interval (scipy's resamples, its BCa steps with libm's pow) equals
    scipy.stats.bootstrap(method="BCa") on the same generator, as scipy computes it
    with NumPy's baseline loops; in this process NumPy may take its AVX-512 power."""
    for x, seed, lo, hi in library_at_baseline["bca"]:
        got = st.bca_interval(
            np.asarray(x), rng=np.random.default_rng(seed), n_resamples=1000
        )
        assert (got.lower, got.upper) == (lo, hi)


def test_sidak_adjust_is_statsmodels_at_numpy_baseline(library_at_baseline):
    p, want = library_at_baseline["sidak"]
    assert st.sidak_adjust(p).tolist() == want
