"""Tests of shcsnake.learn: the finite-difference descent, its I/O and resume rules,
the weight analyses of Figs. 6–7 (Eqs. 24–27) and the ``shcsnake learn`` CLI."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from shcsnake import learn as L
from shcsnake.cli import main
from shcsnake.config import load_config
from shcsnake.control import weight_phases as W

# --------------------------------------------------------------- module-level toys
# (module level so that they pickle into worker processes)


class QuadCost:
    """cost = ½ a |λ − λ*|², v_avg = −cost, cot = |λ|₁ (finite)."""

    def __init__(self, lam_star, a=2.0):
        self.lam_star = np.asarray(lam_star, dtype=np.float64)
        self.a = float(a)

    def __call__(self, lam):
        e = np.asarray(lam) - self.lam_star
        c = 0.5 * self.a * float(np.sum(e * e))
        return c, -c, float(np.abs(lam).sum())


class MatrixQuadCost:
    """cost = ½ eᵀ A e + bᵀ e with e = λ − λ* flattened (an anisotropic quadratic)."""

    def __init__(self, lam_star, A, b):
        self.lam_star = np.asarray(lam_star, dtype=np.float64)
        self.A = np.asarray(A, dtype=np.float64)
        self.b = np.asarray(b, dtype=np.float64)

    def __call__(self, lam):
        e = (np.asarray(lam) - self.lam_star).ravel()
        return float(0.5 * e @ self.A @ e + self.b @ e), 0.0, 0.0

    def grad(self, lam):
        e = (np.asarray(lam) - self.lam_star).ravel()
        return (self.A @ e + self.b).reshape(self.lam_star.shape)


class NaNCotCost(QuadCost):
    """Like QuadCost but reports an undefined COT (penalised evaluation)."""

    def __call__(self, lam):
        c, v, _ = super().__call__(lam)
        return c, v, math.nan


class CountingCost(QuadCost):
    """QuadCost counting its calls (in-process only)."""

    def __init__(self, lam_star, a=2.0):
        super().__init__(lam_star, a)
        self.calls = 0

    def __call__(self, lam):
        self.calls += 1
        return super().__call__(lam)


LU = np.tile([3.0, 3.0, 7.0, 7.0], (5, 1))
STAR = LU + np.linspace(-1.0, 1.0, 20).reshape(5, 4)  # max |λ0 − λ*| = 1
KW = dict(learning_rate=0.1, fd_step=0.01, tolerance=0.01)


def _spec_weight_matrix(lam):
    """SPEC §3 weights, independent of control.shc: row i (1-based) has λ1 at column
    i−1, λ3 at i, λ4 at i+1, λ2 at i+2 (mod 9, 1-based); w = [w^s, −w^s]."""
    lam = np.asarray(lam, dtype=np.float64)
    ws = np.zeros((lam.shape[0], 9))
    for r in range(lam.shape[0]):
        i = r + 1
        l1, l2, l3, l4 = lam[r]
        for val, col in ((l1, i - 1), (l3, i), (l4, i + 1), (l2, i + 2)):
            ws[r, (col - 1) % 9] = val
    return np.hstack([ws, -ws])


def _assert_records_equal(a, b):
    assert len(a) == len(b)
    for ra, rb in zip(a, b, strict=True):
        assert ra.iteration == rb.iteration
        np.testing.assert_array_equal(ra.lam, rb.lam)
        np.testing.assert_array_equal(ra.grad, rb.grad)
        assert (ra.cost, ra.v_avg, ra.max_step, ra.grad_norm) == (
            rb.cost,
            rb.v_avg,
            rb.max_step,
            rb.grad_norm,
        )
        assert ra.cot == rb.cot or (math.isnan(ra.cot) and math.isnan(rb.cot))


# ------------------------------------------------------------------------ descend


class TestDescend:
    def test_descend_quadratic_converges_in_hand_computed_iterations(self):
        # error shrinks by (1 − η a) = 0.8 per step; max|Δλ_n| = η a 0.8^n max|e0|
        # = 0.2·0.8^n ≤ 0.01  ⇔  n ≥ ln(0.05)/ln(0.8) = 13.43  ⇒  stop at n = 14,
        # i.e. 15 recorded iterations (0 … 14).
        res = L.descend(QuadCost(STAR), LU, max_iterations=100, **KW)
        assert res.converged
        assert res.iterations == 15
        assert [r.iteration for r in res.records] == list(range(15))
        np.testing.assert_allclose(res.lam, STAR + 0.8**14 * (LU - STAR), atol=1e-9)
        for n, r in enumerate(res.records):
            np.testing.assert_allclose(r.max_step, 0.2 * 0.8**n, rtol=1e-7)

    def test_descend_central_difference_exact_for_quadratic(self):
        rng = np.random.default_rng(12)
        M = rng.normal(size=(20, 20))
        A = M @ M.T + 20 * np.eye(20)
        cost = MatrixQuadCost(STAR, A, rng.normal(size=20))
        for h in (1e-2, 0.5):  # exact for any step (no third derivative)
            res = L.descend(
                cost, LU, learning_rate=1e-3, fd_step=h, tolerance=0, max_iterations=1
            )
            np.testing.assert_allclose(
                res.records[0].grad, cost.grad(LU), rtol=1e-7, atol=1e-7
            )

    def test_descend_stops_at_first_iteration_within_tolerance(self):
        res = L.descend(QuadCost(STAR), LU, max_iterations=100, **KW)
        steps = [r.max_step for r in res.records]
        assert all(s > KW["tolerance"] for s in steps[:-1])
        assert steps[-1] <= KW["tolerance"]
        # the final (≤ tol) step is not applied: lam is the last evaluated λ
        np.testing.assert_array_equal(res.lam, res.records[-1].lam)
        assert res.cost == res.records[-1].cost

    def test_descend_stops_at_max_iterations(self):
        res = L.descend(QuadCost(STAR), LU, max_iterations=3, **KW)
        assert res.iterations == 3 and not res.converged
        np.testing.assert_array_equal(res.lam, res.records[-1].lam)

    def test_descend_with_zero_iterations_returns_start(self):
        res = L.descend(QuadCost(STAR), LU, max_iterations=0, **KW)
        assert res.iterations == 0 and not res.converged and res.records == ()
        np.testing.assert_array_equal(res.lam, LU)
        assert math.isnan(res.cost)

    def test_descend_records_update_rule_and_learning_curve(self):
        cost = QuadCost(STAR)
        res = L.descend(cost, LU, max_iterations=5, **KW)
        np.testing.assert_array_equal(res.records[0].lam, LU)
        for prev, nxt in zip(res.records, res.records[1:], strict=False):
            np.testing.assert_array_equal(nxt.lam, prev.lam - 0.1 * prev.grad)
        for r in res.records:
            c, v, cot = cost(r.lam)
            assert (r.cost, r.v_avg, r.cot) == (c, v, cot)
            assert r.grad_norm == pytest.approx(np.linalg.norm(r.grad))
            assert r.max_step == pytest.approx(0.1 * np.abs(r.grad).max())

    def test_descend_evaluates_stencil_in_order_through_map_fn(self):
        calls = []

        def recording_map(fn, points):
            points = list(points)
            calls.append(points)
            return map(fn, points)

        L.descend(QuadCost(STAR), LU, max_iterations=1, map_fn=recording_map, **KW)
        (points,) = calls
        assert len(points) == 41
        np.testing.assert_array_equal(points[0], LU)
        for k in range(20):
            e = np.zeros(20)
            e[k] = 0.01
            np.testing.assert_allclose(points[1 + 2 * k], LU + e.reshape(5, 4))
            np.testing.assert_allclose(points[2 + 2 * k], LU - e.reshape(5, 4))

    def test_descend_resume_matches_uninterrupted(self):
        full = L.descend(QuadCost(STAR), LU, max_iterations=10, **KW)
        part = L.descend(QuadCost(STAR), LU, max_iterations=4, **KW)
        # through the parquet representation, as learn() does
        start = L.frame_to_records(L.records_to_frame(part.records))
        resumed = L.descend(QuadCost(STAR), LU, max_iterations=10, start=start, **KW)
        _assert_records_equal(resumed.records, full.records)
        np.testing.assert_array_equal(resumed.lam, full.lam)

    def test_descend_resume_truncates_to_cap_and_tolerance(self):
        full = L.descend(QuadCost(STAR), LU, max_iterations=10, **KW)
        short = L.descend(QuadCost(STAR), LU, max_iterations=6, start=full, **KW)
        _assert_records_equal(short.records, full.records[:6])
        loose = dict(KW, tolerance=0.05)  # 0.2·0.8^n ≤ 0.05 first at n = 7
        res = L.descend(QuadCost(STAR), LU, max_iterations=10, start=full, **loose)
        assert res.converged and res.iterations == 8
        _assert_records_equal(res.records, full.records[:8])

    def test_descend_workers_1_vs_2_identical(self):
        one = L.descend(QuadCost(STAR), LU, max_iterations=3, **KW)
        with L.parallel_map(2) as pmap:
            two = L.descend(QuadCost(STAR), LU, max_iterations=3, map_fn=pmap, **KW)
        _assert_records_equal(one.records, two.records)

    def test_descend_counts_penalized_evaluations(self):
        res = L.descend(NaNCotCost(STAR), LU, max_iterations=1, **KW)
        assert res.records[0].n_penalized == 41

    def test_descend_rejects_nonfinite_cost(self):
        with pytest.raises(RuntimeError, match="non-finite cost"):
            L.descend(lambda lam: (math.nan, 0.0, 0.0), LU, max_iterations=1, **KW)

    @pytest.mark.parametrize(
        "kwargs, match",
        [
            (dict(fd_step=0.0), "fd_step"),
            (dict(learning_rate=-1.0), "learning_rate"),
            (dict(max_iterations=-1), "max_iterations"),
        ],
    )
    def test_descend_rejects_bad_arguments(self, kwargs, match):
        args = dict(KW, max_iterations=1) | kwargs
        with pytest.raises(ValueError, match=match):
            L.descend(QuadCost(STAR), LU, **args)


# --------------------------------------------------------------------- cost, I/O


class TestEq21Cost:
    def test_eq21_cost_values(self):
        assert L.eq21_cost(0.3, -0.1, cot_weight=5000, velocity_weight=5000) == (
            pytest.approx(5000 * 0.1 - 5000 * 0.3)
        )

    def test_eq21_cost_undefined_cot_is_finite_penalty(self):
        c = L.eq21_cost(math.nan, math.nan, cot_weight=5000, velocity_weight=5000)
        assert c == 5000 * L.COT_PENALTY
        c = L.eq21_cost(-0.01, math.nan, cot_weight=5000, velocity_weight=5000)
        assert c == pytest.approx(5000 * L.COT_PENALTY + 50)


@pytest.fixture
def cfg():
    return load_config(None, ["learning.learning_rate=0.1", "learning.tolerance=0.01"])


class TestLearnIO:
    def test_learn_writes_iterations_and_weights(self, cfg, tmp_path):
        res = L.learn(
            cfg,
            iterations=4,
            out_dir=tmp_path,
            progress=False,
            lam0=LU,
            cost_fn=QuadCost(STAR),
        )
        df, meta = L.read_iterations(tmp_path / "iterations.parquet")
        assert list(df["iteration"]) == [0, 1, 2, 3]
        for col in ["iteration", "cost", "v_avg", "cot", "grad_norm", "max_step"]:
            assert col in df
        lam_cols = L.lambda_columns(5)
        assert len(lam_cols) == 20 and lam_cols[0] == "lambda1_joint1"
        assert lam_cols[-1] == "lambda4_joint5"
        np.testing.assert_array_equal(df[lam_cols].to_numpy()[0].reshape(5, 4), LU)
        assert meta["learning_hash"] == L.learning_hash(cfg, LU)
        assert meta["seed_key"] == list(L.LEARN_KEY)
        w = json.loads((tmp_path / "weights.json").read_text())
        assert {"lambda", "iterations", "converged", "cost", "v_avg", "cot"} <= set(w)
        assert w["iterations"] == 4 and w["converged"] is False
        assert w["config_hash"] == meta["config_hash"]
        np.testing.assert_array_equal(
            L.load_weights(tmp_path / "weights.json"), res.lam
        )
        assert w["cost"] == res.cost
        assert not list(tmp_path.glob(".*.tmp"))  # atomic writes leave no temp files

    def test_learn_resume_matches_uninterrupted(self, cfg, tmp_path):
        fresh = L.learn(
            cfg,
            iterations=7,
            out_dir=tmp_path / "a",
            progress=False,
            lam0=LU,
            cost_fn=QuadCost(STAR),
        )
        L.learn(
            cfg,
            iterations=3,
            out_dir=tmp_path / "b",
            progress=False,
            lam0=LU,
            cost_fn=QuadCost(STAR),
        )
        counting = CountingCost(STAR)
        resumed = L.learn(
            cfg,
            iterations=7,
            out_dir=tmp_path / "b",
            progress=False,
            lam0=LU,
            cost_fn=counting,
        )
        assert counting.calls == 4 * 41  # only the 4 missing iterations ran
        _assert_records_equal(resumed.records, fresh.records)
        pd.testing.assert_frame_equal(
            pd.read_parquet(tmp_path / "a" / "iterations.parquet"),
            pd.read_parquet(tmp_path / "b" / "iterations.parquet"),
        )
        wa = json.loads((tmp_path / "a" / "weights.json").read_text())
        wb = json.loads((tmp_path / "b" / "weights.json").read_text())
        assert wa == wb

    def test_learn_resumes_after_its_outputs_are_deleted(self, cfg, tmp_path):
        """Snakemake deletes a killed job's outputs; the checkpoint is not one."""
        kw = dict(out_dir=tmp_path, progress=False, lam0=LU)
        L.learn(cfg, iterations=3, cost_fn=QuadCost(STAR), **kw)
        for name in ("iterations.parquet", "weights.json"):
            (tmp_path / name).unlink()
        counting = CountingCost(STAR)
        res = L.learn(cfg, iterations=4, cost_fn=counting, **kw)
        assert counting.calls == 41  # only the one missing iteration ran
        assert res.iterations == 4
        assert (tmp_path / L.CHECKPOINT).is_file()
        assert len(pd.read_parquet(tmp_path / "iterations.parquet")) == 4

    def test_learn_restarts_on_config_mismatch(self, cfg, tmp_path):
        L.learn(
            cfg, iterations=2, out_dir=tmp_path, progress=False, lam0=LU,
            cost_fn=QuadCost(STAR),
        )  # fmt: skip
        other = load_config(None, ["learning.learning_rate=0.05"])
        counting = CountingCost(STAR)
        with pytest.warns(UserWarning, match="different configuration"):
            res = L.learn(
                other, iterations=2, out_dir=tmp_path, progress=False, lam0=LU,
                cost_fn=counting,
            )  # fmt: skip
        assert counting.calls == 2 * 41
        _, meta = L.read_iterations(tmp_path / "iterations.parquet")
        assert meta["learning_hash"] == L.learning_hash(other, LU)
        assert res.iterations == 2

    def test_learn_hash_ignores_cap_and_tolerance(self, cfg):
        a = L.learning_hash(cfg, LU)
        b = load_config(
            None,
            [
                "learning.learning_rate=0.1",
                "learning.max_iterations=5",
                "learning.tolerance=0.5",
                "stats.n_resamples=10",
            ],
        )
        assert L.learning_hash(b, LU) == a
        assert L.learning_hash(cfg, LU + 1) != a
        c = load_config(None, ["learning.learning_rate=0.1", "shc.eta=1.0e-9"])
        assert L.learning_hash(c, LU) != a

    def test_learn_rejects_negative_iterations(self, cfg, tmp_path):
        with pytest.raises(ValueError, match="iterations"):
            L.learn(
                cfg, iterations=-1, out_dir=tmp_path, lam0=LU, cost_fn=QuadCost(STAR)
            )


class TestLoadWeights:
    def test_load_weights_missing_file_says_how_to_make_it(self, tmp_path):
        with pytest.raises(FileNotFoundError, match="shcsnake learn") as exc:
            L.load_weights(tmp_path / "nope" / "weights.json")
        assert "snakemake results/learning/weights.json" in str(exc.value)

    @pytest.mark.parametrize(
        "content, match",
        [
            ("{not json", "not valid JSON"),
            ('{"weights": []}', "no 'lambda' key"),
            ('{"lambda": [[1, 2, 3, 4]]}', r"shape \(5, 4\)"),
            ('{"lambda": [["a", 1, 1, 1]]}', "array of numbers"),
        ],
    )
    def test_load_weights_rejects_bad_content(self, tmp_path, content, match):
        p = tmp_path / "weights.json"
        p.write_text(content)
        with pytest.raises(ValueError, match=match):
            L.load_weights(p)

    def test_load_weights_roundtrip(self, tmp_path):
        p = tmp_path / "weights.json"
        p.write_text(json.dumps({"lambda": (LU + 0.25).tolist()}))
        np.testing.assert_array_equal(L.load_weights(p), LU + 0.25)


# ---------------------------------------------------------------- weight analyses


class TestWeightAnalysis:
    @pytest.mark.parametrize("k", range(1, 10))
    def test_weight_phase_single_kernel_gives_40_k_minus_1(self, k):
        w = np.zeros((1, 18))
        w[0, k - 1] = 2.5
        w[0, 9 + k - 1] = -2.5  # the clockwise half is ignored (first K/2 only)
        expected = ((40.0 * (k - 1) + 180.0) % 360.0) - 180.0
        expected = 180.0 if expected == -180.0 else expected
        np.testing.assert_allclose(W.weight_phase_deg(w), [expected], atol=1e-9)

    def test_weight_phase_symmetric_pair_is_midpoint(self):
        w = np.zeros((1, 18))
        w[0, [2, 3]] = 5.0  # kernels 3 and 4 → 80° and 120°
        np.testing.assert_allclose(W.weight_phase_deg(w), [100.0])

    def test_weight_phase_zero_row_is_nan(self):
        assert np.isnan(W.weight_phase_deg(np.zeros((1, 18)))).all()

    def test_weight_amplitude_is_row_max(self):
        w = np.zeros((2, 18))
        w[0, 3] = 7.0
        w[1, 4] = -2.0  # the −w^s half then holds +2
        w[1, 13] = 2.0
        np.testing.assert_array_equal(W.weight_amplitude(w), [7.0, 2.0])

    def test_weight_analyses_lu_offsets_are_plus_40(self):
        w = _spec_weight_matrix(LU)
        np.testing.assert_allclose(W.weight_phase_deg(w), [20, 60, 100, 140, 180])
        np.testing.assert_allclose(W.weight_phase_offsets_deg(w), [40.0] * 4)
        np.testing.assert_array_equal(W.weight_amplitude(w), [7.0] * 5)

    def test_weight_phase_offsets_wrap(self):
        w = np.zeros((2, 18))
        w[0, 8] = 1.0  # 320° = −40°
        w[1, 0] = 1.0  # 0°
        np.testing.assert_allclose(W.weight_phase_offsets_deg(w), [40.0])

    def test_weight_analysis_is_tidy(self):
        w = _spec_weight_matrix(LU)
        df = W.weight_analysis({"shc_lu": w, "half": 0.5 * w})
        assert list(df.columns) == [
            "weights",
            "joint",
            "amplitude",
            "phase",
            "phase_offset",
        ]
        assert len(df) == 10
        assert list(df["weights"].cat.categories) == ["shc_lu", "half"]
        lu = df[df["weights"] == "shc_lu"]
        assert list(lu["joint"]) == [1, 2, 3, 4, 5]
        assert np.isnan(lu["phase_offset"].iloc[0])
        np.testing.assert_allclose(lu["phase_offset"].iloc[1:], 40.0)
        np.testing.assert_allclose(df[df["weights"] == "half"]["amplitude"], 3.5)

    def test_weight_analyses_reject_bad_shape(self):
        with pytest.raises(ValueError, match="K even"):
            W.weight_phase_deg(np.ones((5, 9)))

    def test_weight_analyses_lu_offsets_with_control_weight_matrix(self):
        from shcsnake.control.shc import lu_lambda, weight_matrix

        cfg = load_config()
        lam = np.asarray(lu_lambda(cfg))
        np.testing.assert_array_equal(lam, LU)
        w = weight_matrix(lam)
        np.testing.assert_allclose(w, _spec_weight_matrix(lam))
        np.testing.assert_allclose(W.weight_phase_offsets_deg(w), [40.0] * 4)


# ------------------------------------------------------------------------------ CLI


class TestCli:
    @pytest.mark.parametrize(
        "argv",
        [["--iterations", "-1"], ["--workers", "0"]],
    )
    def test_cli_learn_bad_input_exits_2(self, tmp_path, argv, capsys):
        assert main(["learn", "--out", str(tmp_path), *argv]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and argv[0] in err

    def test_cli_learn_unknown_key_exits_2(self, tmp_path, capsys):
        assert main(["learn", "--out", str(tmp_path), "--set", "learning.nope=1"]) == 2
        assert "learning.nope" in capsys.readouterr().err

    def test_cli_learn_runs_and_prints_json(self, tmp_path, monkeypatch, capsys):
        monkeypatch.setattr(L, "_lu_lambda", lambda cfg: LU)
        monkeypatch.setattr(L, "SimulatorCost", lambda cfg: QuadCost(STAR))
        argv = ["learn", "--out", str(tmp_path), "--iterations", "2", "--no-progress"]
        assert main([*argv, "--set", "learning.learning_rate=0.1"]) == 0
        out = capsys.readouterr().out.strip().splitlines()
        assert len(out) == 1
        summary = json.loads(out[0])
        assert summary["iterations"] == 2
        assert np.array(summary["lambda"]).shape == (5, 4)
        assert pq.read_metadata(tmp_path / "iterations.parquet").num_rows == 2


# ------------------------------------------------------------------ real simulator


# ≈ 4 s with a warm numba cache, ≈ 8 s cold: kept in the fast suite
def test_learn_one_real_iteration(tmp_path):
    # the scalar ||COT|| reading, so the recorded cost is checked by hand below
    cfg = load_config(None, ["learning.duration=1.0", "learning.cot_norm=scalar"])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no penalised (non-swimming) evaluation
        res = L.learn(cfg, iterations=1, workers=2, out_dir=tmp_path, progress=False)
    df, meta = L.read_iterations(tmp_path / "iterations.parquet")
    assert len(df) == 1 and res.iterations == 1
    np.testing.assert_array_equal(df[L.lambda_columns(5)].to_numpy()[0], LU.ravel())
    assert np.isfinite(df[["cost", "v_avg", "cot", "grad_norm"]].to_numpy()).all()
    assert df["v_avg"].iloc[0] > 0 and df["n_penalized"].iloc[0] == 0
    w = json.loads((tmp_path / "weights.json").read_text())
    assert w["iterations"] == 1 and np.array(w["lambda"]).shape == (5, 4)
    assert w["cost"] == pytest.approx(
        5000 * abs(w["cot"]) - 5000 * w["v_avg"], rel=1e-12
    )
    # the same evaluation, in-process, reproduces the recorded cost (CRN seeding)
    assert L.SimulatorCost(cfg)(LU)[0] == w["cost"]


def test_iterations_table_of_a_three_joint_robot_round_trips():
    rec = L.IterationRecord(
        iteration=0, lam=np.arange(12.0).reshape(3, 4), cost=1.0, v_avg=0.1, cot=0.2,
        grad=np.ones((3, 4)), grad_norm=2.0, max_step=0.1, n_penalized=0,
    )  # fmt: skip
    df = L.records_to_frame([rec])
    assert [c for c in df.columns if c.startswith("lambda")] == L.lambda_columns(3)
    back = L.frame_to_records(df)[0]
    np.testing.assert_array_equal(back.lam, rec.lam)
    assert back.lam.shape == (3, 4)
