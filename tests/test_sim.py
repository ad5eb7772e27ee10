"""Whole-robot behaviour in open water: gait, phase, scaling, determinism, divergence."""

from __future__ import annotations

import json

import numpy as np
import pytest

from shcsnake.channels import straight_channel
from shcsnake.config import load_config
from shcsnake.control import shc
from shcsnake.sim import (
    RunSpec,
    SimulationError,
    _run,
    pack_run,
    run_numpy,
    series_columns,
    simulate,
    simulate_many,
)


@pytest.fixture(scope="module")
def open_runs(cfg):
    return {
        c: simulate(cfg, c, 30.0) for c in ("serpenoid", "shc_lu", "shc_anguilliform")
    }


class TestOpenWater:
    @pytest.mark.parametrize("controller", ["serpenoid", "shc_lu"])
    def test_head_leads_by_about_40_degrees_and_robot_swims_forward(
        self, open_runs, controller
    ):
        run = open_runs[controller]
        offsets = np.array(run.summary["joint_phase_offset_deg"])
        assert np.all(np.abs(offsets - 40.0) < 8.0), offsets
        x = run.series["x_cm"].to_numpy()
        assert run.summary["v_avg"] > 0.2
        assert x[-1] > x[len(x) // 2] > 0

    def test_transposed_rho_swims_backwards(self, cfg):
        h = cfg["shc"]
        rho = shc.inhibition_matrix(9, h["alpha"], h["beta"], h["nu"]).T.copy()
        run = simulate(cfg, "shc_lu", 20.0, rho=rho, steering=False)
        assert run.summary["v_avg"] < -0.1
        assert np.all(np.array(run.summary["joint_phase_offset_deg"]) < -30)

    @pytest.mark.parametrize("scale", [0.25, 0.5, 1.5])
    def test_scaling_weights_scales_joint_amplitudes(self, cfg, scale):
        lam = shc.lu_lambda(cfg)
        base = simulate(cfg, "shc_lu", 20.0, steering=False, weights=lam)
        run = simulate(cfg, "shc_lu", 20.0, steering=False, weights=scale * lam)
        ratio = np.array(run.summary["joint_amplitude_deg"]) / np.array(
            base.summary["joint_amplitude_deg"]
        )
        assert np.allclose(ratio, scale, rtol=0.05), ratio

    def test_anguilliform_anterior_amplitude_is_g5_of_lu(self, open_runs):
        lu = open_runs["shc_lu"].summary["joint_amplitude_deg"]
        an = open_runs["shc_anguilliform"].summary["joint_amplitude_deg"]
        g = shc.anguilliform_scale(6)
        assert an[4] / lu[4] == pytest.approx(g[4], rel=0.2)
        assert np.all(np.diff(an) < 0)  # amplitudes fall from tail to head
        assert (
            0
            < open_runs["shc_anguilliform"].summary["v_avg"]
            < open_runs["shc_lu"].summary["v_avg"]
        )

    def test_serpenoid_transient_costs_more_than_shc(self, open_runs):
        # the serpenoid starts with φ*(0) ≠ 0; the SHC reference starts from rest (§3.1.1)
        s, h = open_runs["serpenoid"].summary, open_runs["shc_lu"].summary
        assert s["cot"] / s["cot_after_1s"] > 1.1
        assert h["cot"] / h["cot_after_1s"] < 1.05

    def test_open_water_has_no_contact(self, open_runs):
        assert open_runs["shc_lu"].summary["contact_fraction"] == 0.0
        assert np.all(open_runs["shc_lu"].series["z_T"] == 0)


class TestRunMechanics:
    def test_series_columns_and_decimation(self, cfg):
        run = simulate(cfg, "shc_lu", 1.0)
        assert list(run.series.columns) == series_columns(6)
        assert len(run.series) == 1000 // cfg["sim"]["decimation"] + 1
        assert run.series["t"].iloc[-1] == pytest.approx(1.0)
        assert run.series["energy"].is_monotonic_increasing

    def test_same_seed_key_gives_identical_series(self, cfg):
        a = simulate(cfg, "shc_lu", 3.0, seed_key=(1, 2, 3))
        b = simulate(cfg, "shc_lu", 3.0, seed_key=(1, 2, 3))
        assert a.series.equals(b.series)

    @pytest.mark.parametrize("controller", ["shc_lu_T", "serpenoid_T"])
    def test_batch_in_threads_gives_each_run_the_single_run_bytes(
        self, cfg, controller
    ):
        # runs of differing work per step (open water, contact in two widths) and
        # differing seeds, three threads over four runs: each exactly as alone
        specs = [
            RunSpec(seed_key=(5, 0)),
            RunSpec(walls=straight_channel(0.25), seed_key=(5, 1)),
            RunSpec(walls=straight_channel(0.30), seed_key=(5, 2), start=(0.1, 0.01)),
            RunSpec(seed_key=(5, 3), steering=False),
        ]
        batch = simulate_many(cfg, controller, 2.0, specs, threads=3)
        for spec, run in zip(specs, batch, strict=True):
            alone = simulate(
                cfg, controller, 2.0, walls=spec.walls, seed_key=spec.seed_key,
                start=spec.start, steering=spec.steering,
            )  # fmt: skip
            assert run.series.equals(alone.series)
            # repr of a float is exact, and NaN (a run too short for a COT) is "NaN"
            assert json.dumps(run.summary, sort_keys=True) == json.dumps(
                alone.summary, sort_keys=True
            )
        assert batch[0].summary["contact_fraction"] == 0
        assert batch[1].summary["contact_fraction"] > 0

    def test_batch_rejects_a_bad_thread_count(self, cfg):
        with pytest.raises(SimulationError, match="threads must be an integer"):
            simulate_many(cfg, "shc_lu", 0.1, [RunSpec()], threads=0)

    def test_huge_dt_reports_diverged_with_identity(self):
        cfg = load_config(overrides=["sim.dt=0.05"])
        run = simulate(cfg, "serpenoid", 5.0, environment="open")
        assert run.status == "diverged"
        assert "serpenoid" in run.summary["reason"] and "open" in run.summary["reason"]
        assert np.isnan(run.summary["v_avg"])

    def test_unknown_controller_and_bad_duration_raise(self, cfg):
        with pytest.raises(SimulationError, match="unknown controller 'nope'"):
            simulate(cfg, "nope", 1.0)
        with pytest.raises(SimulationError, match="duration"):
            simulate(cfg, "shc_lu", -1.0)
        with pytest.raises(SimulationError, match="weights"):
            simulate(cfg, "shc_lu", 1.0, weights=np.ones((4, 4)))
        with pytest.raises(SimulationError, match="block-diagonal"):
            simulate(cfg, "shc_lu", 1.0, rho=np.ones((18, 18)))
        with pytest.raises(SimulationError, match="learned controller needs"):
            simulate(cfg, "shc_learned_T", 1.0)

    def test_run_too_long_to_record_is_refused_before_allocating(self, cfg):
        with pytest.raises(SimulationError, match="GiB"):
            simulate(cfg, "shc_lu", 1e6)

    def test_joint_energies_add_up_to_the_recorded_energy(self, cfg):
        run = simulate(cfg, "shc_lu", 3.0)
        total = run.series["energy"].iloc[-1]
        assert sum(run.summary["joint_energy"]) == pytest.approx(total, rel=1e-12)
        assert all(e > 0 for e in run.summary["joint_energy"])


# ---- the whole step: compiled loop vs its NumPy twin ---------------------------------

_TWIN_CASES = {
    # environment: (walls, start): the narrow channel is touched from the first step
    "open water": (None, (0.0, 0.0)),
    "contact": (straight_channel(0.20), (0.0, 0.015)),
}


@pytest.mark.parametrize("case", list(_TWIN_CASES))
@pytest.mark.parametrize("controller", ["serpenoid_T", "shc_lu_T", "shc_learned_T"])
def test_compiled_loop_matches_numpy_twin_step_by_step(cfg, controller, case):
    walls, start = _TWIN_CASES[case]
    c = load_config(overrides=["sim.decimation=1"])
    weights = np.full((5, 4), 4.0) if "learned" in controller else None
    packed = pack_run(c, controller, 0.3, walls=walls, start=start, weights=weights)
    n_rec = packed.sim.n_steps + 1
    rec = np.full((n_rec, len(series_columns())), np.nan)
    status, _, contact_steps, r, *_ = _run(*packed, np.random.default_rng(5), rec)
    ref = run_numpy(packed, np.random.default_rng(5))
    assert status == 0 and r == n_rec == ref.shape[0]
    if case == "contact":
        assert contact_steps > 100  # the walls were pressed for much of the run
    scale = np.maximum(np.abs(ref).max(axis=0), 1e-3)
    assert np.all(np.abs(rec - ref) <= 1e-10 * scale), np.max(np.abs(rec - ref) / scale)
