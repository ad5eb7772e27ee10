"""Energy accounts (shcsnake.energy): the work-energy theorem as physics.

ΔT = Σ W must hold within the integrator's error, and that error must shrink at the
integrator's order (semi-implicit Euler: first) as dt halves, in open water, in a
straight channel pressed against a wall and in an uneven channel. Plus hand-worked
cases (a passive robot coasting; one outline point pressed into a wall), the
conservative parts (Kirchhoff's added mass, the wall spring), the accounts against
Eq. (20)'s numerator, and the compiled accounts against their NumPy twins.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from shcsnake import energy
from shcsnake.channels import generate_uneven_channels, read_channel, straight_channel
from shcsnake.config import load_config
from shcsnake.contact import (
    N_PARTS,
    ContactParams,
    monotone_wall_forces,
    monotone_wall_forces_numpy,
)
from shcsnake.contact.polyline import from_walls
from shcsnake.experiments import open_environment, run_row
from shcsnake.sim import _run, pack_run, run_numpy, series_columns, simulate

DTS = (1e-3, 5e-4, 2.5e-4)  # s: each halves the last


@pytest.fixture(scope="module")
def uneven_walls(cfg):
    """Channel 0 of the configured generator."""
    return read_channel(generate_uneven_channels(1, cfg["seed"], cfg["uneven"]), 0)


def _cases(walls):
    """(controller, run spec, duration) of the three environments of the balance."""
    x0 = 4.0  # inside the uneven section, 1 cm from its lower wall
    y0 = float(np.interp(x0, walls.x, walls.y_lower)) + 0.10
    return {
        "open water": ("serpenoid", {}, 2.0),
        "straight, pressed": (
            "shc_lu_T", {"walls": straight_channel(0.20), "start": (0.0, 0.015)}, 2.0,
        ),
        "uneven": (
            "serpenoid_T", {"walls": walls, "start": (x0, y0), "steering": False}, 2.0,
        ),
    }  # fmt: skip


def _accounts(controller, spec, duration, *overrides):
    cfg = load_config(overrides=list(overrides))
    run = simulate(cfg, controller, duration, record=False, **spec)
    assert run.status == "ok"
    return run.summary["energy"]


@pytest.fixture(scope="module")
def ladders(uneven_walls):
    """Each environment's accounts at dt = 1, 0.5 and 0.25 ms."""
    return {
        name: [_accounts(c, spec, d, f"sim.dt={dt}") for dt in DTS]
        for name, (c, spec, d) in _cases(uneven_walls).items()
    }


def _first_order(errors):
    """Each halving of dt halves the error (ratio 2 ± 20 %)."""
    ratios = [a / b for a, b in zip(errors, errors[1:], strict=False)]
    return all(1.6 < r < 2.4 for r in ratios), ratios


ENVIRONMENTS = ("open water", "straight, pressed", "uneven")


class TestWorkEnergyTheorem:
    @pytest.mark.parametrize("name", ENVIRONMENTS)
    def test_balance_holds_within_the_integrators_error(self, ladders, name):
        e = ladders[name][0]  # dt = 1 ms
        works = sum(e[k] for k in energy.BALANCE_WORKS)
        assert e["e_residual"] == pytest.approx(
            e["ke_end"] - e["ke_start"] - works, abs=1e-12
        )
        # the residual is a small part of the energy that flowed
        assert abs(e["e_residual"]) < 1e-4 * e["e_motor_pos"]

    @pytest.mark.parametrize("name", ENVIRONMENTS)
    def test_residual_shrinks_at_first_order_with_dt(self, ladders, name):
        ok, ratios = _first_order([e["e_residual"] for e in ladders[name]])
        assert ok, ratios

    @pytest.mark.parametrize("name", ENVIRONMENTS)
    def test_eq20_pairing_converges_to_the_balances_motor_work(self, ladders, name):
        # Σ u φ̇ dt at each sub-step's start (Eq. 20) against the midpoint pairing
        diff = [
            e["e_motor_pos"] + e["e_motor_neg"] - e["e_motor"] for e in ladders[name]
        ]
        ok, ratios = _first_order(diff)
        assert ok, ratios

    def test_contact_runs_have_contact_accounts_of_the_right_sign(self, ladders):
        for name in ("straight, pressed", "uneven"):
            e = ladders[name][0]
            assert e["e_wall_damping"] < 0 and e["e_kinetic_friction"] < 0
            assert e["e_stiction"] < 0 and e["e_stiction_implicit"] < 0
            assert e["e_friction"] == pytest.approx(
                e["e_stiction"] + e["e_kinetic_friction"] + e["e_stiction_implicit"]
            )
        e = ladders["open water"][0]
        assert e["e_drag"] < 0 < e["e_motor_pos"] and e["e_motor_neg"] < 0
        contact = ("e_wall_spring", "e_wall_damping", "e_friction", "pe_wall_end")
        assert all(e[k] == 0.0 for k in contact)


class TestConservativeParts:
    def test_kirchhoff_added_mass_work_is_minus_the_waters_kinetic_energy(
        self, ladders
    ):
        # -> 0 at first order: the water lends kinetic energy and dissipates none
        diff = [
            e["e_added_mass"] + e["ke_fluid_end"] - e["ke_fluid_start"]
            for e in ladders["open water"]
        ]
        ok, ratios = _first_order(diff)
        assert ok, ratios
        assert abs(diff[-1]) < 0.03 * abs(ladders["open water"][-1]["e_added_mass"])

    def test_kelasidi_added_mass_does_spurious_work(self):
        # Kelasidi's form delivers the power −μ_n ω u v: no convergence to 0
        diff = [
            e["e_added_mass"] + e["ke_fluid_end"] - e["ke_fluid_start"]
            for e in (
                _accounts(
                    "serpenoid",
                    {},
                    2.0,
                    f"sim.dt={dt}",
                    "fluid.added_mass_form=kelasidi",
                )  # fmt: skip
                for dt in DTS[::2]
            )
        ]
        assert abs(diff[1]) > 0.7 * abs(diff[0]) > 1e-3

    def test_wall_spring_work_is_minus_the_change_of_elastic_energy(self, ladders):
        ladder = ladders["straight, pressed"]
        assert ladder[0]["pe_wall_start"] > 0.1  # started pressed into the wall
        diff = [
            e["e_wall_spring"] + e["pe_wall_end"] - e["pe_wall_start"] for e in ladder
        ]
        ok, ratios = _first_order(diff)
        assert ok, ratios


class TestAgainstEq20:
    def test_motor_work_is_the_cot_numerator(self, cfg):
        run = simulate(cfg, "shc_lu", 3.0)
        e, s = run.summary["energy"], run.summary
        numerator = e["e_motor_pos"] - e["e_motor_neg"]
        assert numerator == pytest.approx(run.series["energy"].iloc[-1], rel=1e-12)
        assert numerator == pytest.approx(sum(s["joint_energy"]), rel=1e-12)
        ig = s["integrals"]  # open water: COT from t = 0 (position reading)
        dx = ig["x_cm_end"] - ig["x_cm_origin"]
        g, m = cfg["sim"]["gravity"], run.setup.robot.total_mass
        assert s["cot"] == pytest.approx(numerator / (g * m * dx), rel=1e-12)


class TestHandWorked:
    def test_passive_robot_coasting_loses_exactly_the_drag_work(self):
        """Motors off, the straight robot translating along its axis at u0: only the
        tangential drag acts, m_t u̇ = −C (u + u²) with C = Σ c_t, so
        u(t) = a e^(−kt) / (1 − a e^(−kt)), a = u0 / (1 + u0), k = C / m_t; and with
        the mass matrix constant, each step's ΔT is its drag work exactly."""
        from shcsnake.fluid import coefficients_from_config

        u0, duration = 0.2, 1.0
        errors = []
        for dt in DTS[::2]:
            cfg = load_config(overrides=["motor.k_p=0", "motor.k_d=0", f"sim.dt={dt}"])
            run = simulate(cfg, "serpenoid", duration, velocity=(u0, 0.0))
            e = run.summary["energy"]
            m = run.setup.robot.total_mass
            for k in ("e_motor_pos", "e_motor_neg", "e_motor", "e_added_mass"):
                assert e[k] == 0.0, k
            assert e["ke_start"] == pytest.approx(0.5 * m * u0**2, rel=1e-14)
            assert e["ke_fluid_end"] == 0.0
            assert e["ke_end"] - e["ke_start"] == pytest.approx(e["e_drag"], rel=1e-12)
            assert run.series["theta_1"].abs().max() == 0.0  # it went straight
            k = float(np.sum(coefficients_from_config(cfg).c_t)) / m
            a = u0 / (1 + u0) * math.exp(-k * duration)
            errors.append(e["ke_end"] / (0.5 * m * (a / (1 - a)) ** 2) - 1)
        # semi-implicit Euler's own error: first order, 4x smaller at dt / 4
        assert abs(errors[0]) < 2e-3 and 3.2 < errors[0] / errors[1] < 4.8, errors

    P = ContactParams(3e4, 500.0, 0.8, 0.6, 1e-3, 2e-3, 0.01, 0.0)

    def _pressed(self, vx, vy):
        """One link 1 mm into the lower wall of a 0.30 m channel: 19 points of its
        lower side touch (the doctest of contact.link_contact_forces). Returns the
        link's load parts and its contact force (F_x, F_y)."""
        z = np.zeros(1)
        args = (z, np.array([-0.061]), z, np.array([vx]), np.array([vy]), z,
                np.array([0.09]), 0.09, *straight_channel(0.3), self.P)  # fmt: skip
        out = [np.zeros(1) for _ in range(4)]
        load = np.zeros((1, N_PARTS))
        monotone_wall_forces(*args, *out, None, load)
        ref = np.zeros((1, N_PARTS))
        monotone_wall_forces_numpy(*args, load=ref)
        np.testing.assert_allclose(load, ref, rtol=1e-12, atol=1e-15)
        return load[0], out[0][0], out[1][0]

    def test_point_loads_split_into_spring_damping_and_friction(self):
        k, c, d, ds, n = 3e4, 500.0, 1e-3, 0.01, 19
        load, _, fy = self._pressed(0.0, -0.01)  # moving 1 cm/s into the wall
        assert load[1] == pytest.approx(n * k * d * ds)  # spring, up
        assert fy - load[1] == pytest.approx(n * c * 0.01 * ds)  # damping, up
        assert load[9] == pytest.approx(n * 0.5 * k * d**2 * ds)  # ½ k d² Δs
        assert not load[3:9].any()  # no tangential speed, no friction
        # leaving fast: F_N clips to 0; the damping part cancels the spring's
        load, _, fy = self._pressed(0.0, 1.0)
        assert fy == 0.0 and load[1] > 0
        # sliding at 0.5 mm/s (the stiction ramp) and at 1 cm/s (Coulomb)
        f_n = n * k * d * ds
        load, fx, _ = self._pressed(5e-4, 0.0)
        assert load[3] == pytest.approx(-0.5 * 0.8 * f_n) == pytest.approx(fx)
        assert load[6] == 0.0
        load, fx, _ = self._pressed(1e-2, 0.0)
        assert load[6] == pytest.approx(-0.6 * f_n) == pytest.approx(fx)
        assert load[3] == 0.0


_TWIN_CASES = {
    "open water (kirchhoff)": ({}, ()),
    "open water (kelasidi)": ({}, ("fluid.added_mass_form=kelasidi",)),
    "contact (implicit)": (
        {"walls": straight_channel(0.20), "start": (0.0, 0.015)}, (),
    ),
    "contact (explicit)": (
        {"walls": straight_channel(0.20), "start": (0.0, 0.015)},
        ("contact.stiction=explicit",),
    ),
    "contact (polyline walls)": (
        {"walls": from_walls(straight_channel(0.20)), "start": (0.0, 0.015)}, (),
    ),
}  # fmt: skip


@pytest.mark.parametrize("case", list(_TWIN_CASES))
def test_compiled_accounts_match_their_numpy_twins(case):
    spec, overrides = _TWIN_CASES[case]
    cfg = load_config(overrides=["sim.decimation=1", *overrides])
    packed = pack_run(cfg, "shc_lu_T", 0.1, **spec)
    rec = np.full((packed.sim.n_steps + 1, len(series_columns())), np.nan)
    out = _run(*packed, np.random.default_rng(5), rec)
    ref = np.zeros(len(energy.ACCOUNTS))
    run_numpy(packed, np.random.default_rng(5), ref)
    got = out[5]
    scale = max(np.abs(ref).max(), 1e-6)
    assert np.all(np.abs(got - ref) <= 1e-9 * scale), np.abs(got - ref).max() / scale
    if "contact" in case:
        assert ref[energy.E_WALL_DAMPING] < 0 and ref[energy.PE_WALL] > 0


class TestRunRows:
    def test_every_run_row_carries_the_accounts(self, cfg):
        env = open_environment()
        run = simulate(cfg, "shc_lu", 0.5)
        row = run_row(cfg, env, run)
        assert all(np.isfinite(row[k]) for k in energy.COLUMNS)

    def test_a_diverged_run_has_no_accounts(self):
        cfg = load_config(overrides=["sim.dt=0.05"])
        run = simulate(cfg, "serpenoid", 5.0)
        assert run.status == "diverged"
        assert all(math.isnan(v) for v in run.summary["energy"].values())
        assert list(run.summary["energy"]) == list(energy.COLUMNS)
