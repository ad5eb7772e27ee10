"""Tests of shcsnake.progress (paper §2.3.3, Table 5; SPEC §5)."""

from __future__ import annotations

import numpy as np
import pytest

from shcsnake.progress import PROGRESS_CATEGORIES, forward_progress, progress_category

DT = 0.01  # s, the decimated sampling of the time series


def time(duration: float, dt: float = DT) -> np.ndarray:
    return np.arange(round(duration / dt) + 1) * dt


def forward_progress_loop(t, x, window):
    """Reference: the definition, one window at a time."""
    out = np.full(len(t), np.nan)
    for i in range(len(t)):
        j = np.flatnonzero(t >= t[i] + window - 1e-9)
        if j.size:
            out[i] = x[i : j[0] + 1].max() - x[i]
    return out


def staircase(flat_from: int, flat_to: int, n: int, rise: float = 0.5) -> np.ndarray:
    """x rises by ``rise`` at every sample except on samples ``flat_from..flat_to``."""
    steps = np.full(n, rise)
    steps[0] = 0.0
    steps[flat_from + 1 : flat_to + 1] = 0.0
    return np.cumsum(steps)


class TestForwardProgress:
    @pytest.mark.parametrize("n", [1, 2, 7, 64, 65, 1000])
    def test_forward_progress_matches_loop(self, n):
        rng = np.random.default_rng(n)
        t = np.cumsum(rng.uniform(0.005, 0.02, n))
        x = np.cumsum(rng.normal(0.0, 0.01, n))
        window = 0.25 * (t[-1] - t[0]) + 1e-3
        np.testing.assert_allclose(
            forward_progress(t, x, window),
            forward_progress_loop(t, x, window),
            rtol=0,
            atol=0,
        )

    def test_forward_progress_backwards_is_zero(self):
        t = time(20.0)
        p = forward_progress(t, -0.1 * t, 7.2)
        assert np.all(p[~np.isnan(p)] == 0.0)
        assert np.isnan(p[t > 20.0 - 7.2 + 1e-6]).all()

    def test_forward_progress_window_end_inclusive(self):
        # window of 1.0 s on samples 1 s apart ends exactly at the next sample
        p = forward_progress([0.0, 1.0, 2.0], [0.0, 0.3, 0.3], 1.0)
        np.testing.assert_array_equal(p, [0.3, 0.0, np.nan])


class TestProgressCategory:
    def test_progress_category_continual_constant_speed(self):
        t = time(60.0)
        assert progress_category(t, 0.05 * t) == "continual"

    def test_progress_category_continual_undulating(self):
        t = time(60.0)
        x = 0.05 * t + 0.03 * np.sin(2 * np.pi * t / 3.6)
        assert progress_category(t, x) == "continual"

    def test_progress_category_ceased(self):
        t = time(60.0)
        assert progress_category(t, np.minimum(0.1 * t, 2.0)) == "ceased"

    def test_progress_category_intermittent(self):
        t = time(60.0)
        v = np.where((t > 20.0) & (t < 30.0), 0.0, 0.1)
        x = np.concatenate([[0.0], np.cumsum(v[1:] * DT)])
        assert progress_category(t, x) == "intermittent"

    def test_progress_category_stall_resume_then_cease(self):
        t = time(60.0)
        v = np.where(((t > 10.0) & (t < 20.0)) | (t > 40.0), 0.0, 0.1)
        x = np.concatenate([[0.0], np.cumsum(v[1:] * DT)])
        assert progress_category(t, x) == "ceased"

    def test_progress_category_creep_below_threshold_is_ceased(self):
        t = time(60.0)
        assert progress_category(t, 0.09 / 7.2 * t) == "ceased"

    def test_progress_category_backwards_then_back_to_stall_position(self):
        # x rises to 1 at t = 10, falls back 0.5 m, returns to 1.05 (< 1 + 0.1) and stays
        t = time(60.0)
        x = np.interp(t, [0, 10, 20, 30, 60], [0, 1.0, 0.5, 1.05, 1.05])
        assert progress_category(t, x) == "ceased"
        # ... and to 1.2 (>= 1 + 0.1), then keeps swimming: progress resumed
        x = np.interp(t, [0, 10, 20, 30, 60], [0, 1.0, 0.5, 1.2, 4.0])
        assert progress_category(t, x) == "intermittent"

    def test_progress_category_short_run_is_continual(self):
        t = time(7.0)
        assert progress_category(t, np.zeros_like(t)) == "continual"

    def test_progress_category_stall_at_end_is_ceased(self):
        n = 3001  # 30 s
        x = staircase(n - 1 - 720, n - 1, n)  # flat for the last 7.2 s
        assert progress_category(time(30.0), x) == "ceased"

    def test_progress_category_returns_known_category(self):
        rng = np.random.default_rng(3)
        t = time(30.0)
        x = np.cumsum(rng.normal(0.0, 0.01, t.size))
        assert progress_category(t, x) in PROGRESS_CATEGORIES


class TestProgressBoundaries:
    """Stall: progress < 0.1 m (exclusive) over >= 7.2 s (inclusive), SPEC §5."""

    N = 6001  # 60 s at 0.01 s

    @pytest.mark.parametrize("start", [108, 1000])
    @pytest.mark.parametrize(
        ("flat_samples", "expected"),
        [(720, "intermittent"), (721, "intermittent"), (719, "continual")],
    )
    def test_stall_duration_boundary(self, start, flat_samples, expected):
        # no progress on samples start..start+flat_samples, +0.5 m per sample elsewhere;
        # 720 samples of 0.01 s is exactly 7.2 s, a stall (inclusive), 719 is not
        t = time(60.0)
        x = staircase(start, start + flat_samples, self.N)
        assert progress_category(t, x) == expected

    def test_stall_duration_boundary_needs_tolerance(self):
        # in floating point t[108] + 7.2 > t[828]: without the 1e-9 s tolerance the
        # window of exactly 7.2 s from sample 108 would be missed
        t = time(60.0)
        assert t[108] + 7.2 > t[108 + 720]
        assert progress_category(t, staircase(108, 108 + 720, self.N)) == "intermittent"

    def test_stall_duration_boundary_with_float_times(self):
        # times accumulated by repeated addition drift from i * dt
        t = np.cumsum(np.full(self.N, DT)) - DT
        x = staircase(1000, 1720, self.N)
        assert abs((t[1720] - t[1000]) - 7.2) > 0  # not exact in floating point
        assert progress_category(t, x) == "intermittent"

    @pytest.mark.parametrize(
        ("step", "expected"),
        [
            (0.1, "continual"),  # exactly 0.1 m per 7.2 s: not a stall (exclusive)
            (0.1 - 1e-6, "ceased"),  # just below: stalls all the time, never resumes
            (0.1 + 1e-6, "continual"),
        ],
    )
    def test_stall_distance_boundary(self, step, expected):
        # x jumps by ``step`` every 720 samples, so every 7.2 s window gains one step;
        # 0.1 * k is inexact (0.7 - 0.6 = 0.0999...): the tolerance keeps it 0.1
        t = time(60.0)
        x = step * (np.arange(self.N) // 720)
        assert progress_category(t, x) == expected

    def test_stall_distance_boundary_resume(self):
        # flat for 10 s at x = 0.3, then exactly 0.1 m further and flat again: resumed
        t = time(60.0)
        x = np.where(t < 10.0, 0.03 * t, 0.3)
        x = np.where(t >= 20.0, 0.3 + 0.1, x)
        x = np.where(t >= 21.0, x + 0.05 * (t - 21.0), x)
        assert progress_category(t, x) == "intermittent"
        x = np.where(t >= 20.0, 0.3 + 0.1 - 1e-6, np.where(t < 10.0, 0.03 * t, 0.3))
        assert progress_category(t, x) == "ceased"

    @pytest.mark.parametrize(
        ("gain", "expected"), [(0.15, "intermittent"), (0.05, "ceased")]
    )
    def test_resume_needs_stall_distance_beyond_stall_position(self, gain, expected):
        # stall at x = 1 for 10 s, then gain ``gain`` within 1 s and stay for the last
        # 6 s (too short to be a new stall)
        t = time(27.0)
        x = np.interp(t, [0, 10, 20, 21, 27], [0, 1.0, 1.0, 1.0 + gain, 1.0 + gain])
        assert progress_category(t, x) == expected

    def test_custom_thresholds(self):
        t = time(60.0)
        x = np.minimum(0.1 * t, 2.0)  # stops at t = 20 s
        assert progress_category(t, x, stall_time=41.0) == "continual"
        assert progress_category(t, x, stall_time=39.0) == "ceased"
        assert progress_category(t, 0.05 * t, stall_distance=0.5) == "ceased"


class TestValidation:
    @pytest.mark.parametrize(
        ("t", "x", "match"),
        [
            ([0.0, 1.0], [0.0], "equal length"),
            ([[0.0, 1.0]], [[0.0, 1.0]], "1-D"),
            ([], [], "at least one"),
            ([0.0, 1.0], [0.0, np.nan], "finite"),
            ([0.0, 0.0], [0.0, 1.0], "strictly increasing"),
            ([1.0, 0.0], [0.0, 1.0], "strictly increasing"),
        ],
    )
    def test_progress_category_rejects_bad_trace(self, t, x, match):
        with pytest.raises(ValueError, match=match):
            progress_category(t, x)

    @pytest.mark.parametrize("kw", [{"stall_distance": 0.0}, {"stall_time": -1.0}])
    def test_progress_category_rejects_bad_thresholds(self, kw):
        with pytest.raises(ValueError, match=next(iter(kw))):
            progress_category([0.0, 1.0], [0.0, 1.0], **kw)

    def test_progress_category_single_sample(self):
        assert progress_category([0.0], [0.0]) == "continual"


class TestRunTable:
    """The shared 'valid uneven run' filter and the Table 5 percentages."""

    @staticmethod
    def runs():
        import pandas as pd

        rows = [("uneven", "a", "ok", "continual"), ("uneven", "a", "ok", "ceased"),
                ("uneven", "a", "ok", "ceased"), ("uneven", "a", "excluded", "continual"),
                ("uneven", "b", "ok", "intermittent"), ("straight", "b", "ok", "continual"),
                ("uneven", "c", "excluded", "ceased")]  # fmt: skip
        return pd.DataFrame(
            rows, columns=["experiment", "controller", "status", "progress"]
        )

    def test_valid_uneven_runs_drops_excluded_and_other_experiments(self):
        from shcsnake.progress import VALID_UNEVEN_QUERY, valid_uneven_runs

        runs = self.runs()
        valid = valid_uneven_runs(runs)
        assert valid.index.tolist() == [0, 1, 2, 4]
        assert valid.equals(runs.query(VALID_UNEVEN_QUERY))

    def test_progress_percentages_counts(self):
        from shcsnake.progress import progress_percentages

        pct = progress_percentages(self.runs(), ["b", "a", "c"])
        assert pct.index.tolist() == ["b", "a", "c"]
        assert pct.loc["a", "n"] == 3 and pct.loc["b", "n"] == 1
        assert pct.loc["a", "continual"] == pytest.approx(100 / 3)
        assert pct.loc["a", "ceased"] == pytest.approx(200 / 3)
        assert pct.loc["a", "intermittent"] == 0.0
        assert pct.loc["b", "intermittent"] == 100.0
        # a controller whose runs were all excluded: no percentages, not zeros
        assert (
            pct.loc["c", "n"] == 0
            and pct.loc["c", list(PROGRESS_CATEGORIES)].isna().all()
        )

    def test_progress_percentages_default_rows_are_the_valid_controllers(self):
        from shcsnake.progress import progress_percentages

        assert progress_percentages(self.runs()).index.tolist() == ["a", "b"]
