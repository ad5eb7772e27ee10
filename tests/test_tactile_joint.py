"""Per-joint tactile adaptation (issue 22; shcsnake.control.tactile): the reach of each
tactile signal, the equivalences with the paper's global z_T (every link in contact)
and with the controllers without sensing (no link in contact), the kernels against
their NumPy twins, the locality of a partial contact, and real runs in a channel.

The controllers are driven without the plant: ``reference`` then ``advance`` each step,
as :mod:`shcsnake.sim` calls them, with a scripted :class:`shcsnake.contact.Sensors`
record (the per-link ``touch`` of each step, z_T and forces consistent with it) and a
scripted heading error.
"""

from __future__ import annotations

import numpy as np
import pytest

from shcsnake import control
from shcsnake.channels import straight_channel
from shcsnake.contact import Sensors
from shcsnake.control import shc, steering, tactile
from shcsnake.sim import pack_run, simulate

N_LINKS = 6
N_JOINTS = N_LINKS - 1
DT = 1e-3

# per-joint controller -> (its global (+T) counterpart, its counterpart without sensing)
PAIRS = {
    "shc_joint_T": ("shc_lu_T", "shc_lu"),
    "serpenoid_joint_T": ("serpenoid_T", "serpenoid"),
}


def _params(cfg, controller):
    spec = cfg["controllers"][controller]
    return control.FAMILIES[spec["family"]].pack(cfg, spec)


def _sensors(touch) -> Sensors:
    """A Sensors record as contact.sense writes it for the links ``touch`` marks."""
    touch = np.asarray(touch, dtype=float)
    z_t = np.array([1.0 if np.any(touch > 0) else 0.0])
    return Sensors(z_t, touch.copy(), 0.3 * touch, -0.1 * touch)


def _drive(p, touches, *, seed=3, twin=False):
    """Run ``reference`` + ``advance`` over the scripted ``touches`` (n_steps × n_links).

    Returns the joint references φ* (n_steps × n_joints), their rates φ̇*, the forcing
    term (SHC; zeros for the serpenoid) and the final controller state.
    """
    module = control.family_of(p)
    ref_fn = control.twin(p, "reference") if twin else module.reference
    adv_fn = control.twin(p, "advance") if twin else module.advance
    s = (
        module.init_state.py_func(p, N_JOINTS)
        if twin
        else module.init_state(p, N_JOINTS)
    )
    st = steering.init_state()
    ref, ref_d = np.zeros(N_JOINTS), np.zeros(N_JOINTS)
    err_rng = np.random.default_rng(99)  # a scripted heading error, the same each run
    rng = np.random.default_rng(seed)
    n = len(touches)
    refs, refs_d, forcing = (np.zeros((n, N_JOINTS)) for _ in range(3))
    f_out, x_out = np.zeros(N_JOINTS), np.zeros(shc.N_KERNELS)
    for k in range(n):
        err = 0.05 * err_rng.standard_normal(3)
        st.integral[0] = 0.01 * k * DT
        ref_fn(p, s, st, err, k * DT, ref, ref_d)
        module.observe(p, s, x_out, f_out)
        forcing[k] = f_out
        adv_fn(p, s, _sensors(touches[k]), DT, ref, ref_d, rng)
        refs[k], refs_d[k] = ref, ref_d
    return refs, refs_d, forcing, s


def _blocks(pattern, n_steps, block=250):
    """Touches that switch between the link patterns ``pattern`` every ``block`` steps."""
    rows = [pattern[(k // block) % len(pattern)] for k in range(n_steps)]
    return np.array(rows, dtype=float)


ALL = np.ones(N_LINKS)
NONE = np.zeros(N_LINKS)


class TestReach:
    def test_joint_reach_joins_links_i_and_i_plus_1(self):
        r = tactile.joint_reach(N_LINKS)
        assert r.shape == (N_JOINTS, N_LINKS)
        for j in range(N_JOINTS):
            assert np.flatnonzero(r[j]).tolist() == [j, j + 1]
        assert np.all(r.sum(axis=0) >= 1)  # every link reaches a joint

    def test_global_and_no_sensing_read_every_link_once(self):
        for value in (True, False):
            r = tactile.reach({"tactile": value}, N_LINKS)
            assert r.shape == (1, N_LINKS) and np.all(r == 1.0)

    def test_mode_rejects_other_values(self):
        assert tactile.mode({"tactile": "joint"}) == "joint"
        for bad in ("global", 1, None, "Joint"):
            with pytest.raises(ValueError, match="tactile must be"):
                tactile.mode({"tactile": bad})

    def test_shc_kernel_reach_follows_the_forcing_rows_of_eq13(self, cfg):
        p = _params(cfg, "shc_joint_T")
        assert p.reach.shape == (shc.N_KERNELS, N_LINKS)
        # head joint (row 4) reads kernels 3..6 of each cycle: they read links 4 and 5
        for k in (3, 4, 5, 6, 12, 13, 14, 15):
            assert p.reach[k, 5] == 1.0
        # kernel 0 is read by joints 0 and 1 (rows 0, 1: columns j-1..j+2): links 0..2
        assert np.flatnonzero(p.reach[0]).tolist() == [0, 1, 2]
        # kernel 7 (and 16) no joint reads: it keeps the global z_T
        w = shc.weight_matrix(shc.lu_lambda(cfg))
        unread = np.flatnonzero(~np.any(w != 0, axis=0))
        assert unread.tolist() == [7, 16]
        assert np.all(p.reach[unread] == 1.0)
        # everything else reads exactly the links next to the joints reading it
        for k in range(shc.N_KERNELS):
            if k in unread:
                continue
            joints = np.flatnonzero(w[:, k] != 0)
            links = sorted({i for j in joints for i in (j, j + 1)})
            assert np.flatnonzero(p.reach[k]).tolist() == links

    def test_touched_matches_twin_on_random_patterns(self, rng):
        for _ in range(50):
            reach = (rng.random((7, N_LINKS)) < 0.4).astype(float)
            touch = (rng.random(N_LINKS) < 0.3).astype(float)
            got = [tactile.touched(reach, r, touch) for r in range(7)]
            assert np.array_equal(got, tactile.touched_numpy(reach, touch))


@pytest.mark.parametrize("controller", list(PAIRS))
class TestEquivalences:
    """Bit-identical to the paper's controllers when contact is all-or-nothing."""

    def test_every_link_in_contact_is_the_global_controller(self, cfg, controller):
        # contact switches between all links and none, so z_T changes during the run
        touches = _blocks([ALL, NONE, ALL, ALL, NONE], 2000)
        joint = _drive(_params(cfg, controller), touches)
        glob = _drive(_params(cfg, PAIRS[controller][0]), touches)
        for a, b in zip(joint[:3], glob[:3], strict=True):
            assert np.array_equal(a, b)
        # and it did adapt: the run differs from the one without sensing
        none = _drive(_params(cfg, PAIRS[controller][1]), touches)
        assert not np.allclose(joint[0], none[0], atol=1e-6)

    def test_no_link_in_contact_is_the_controller_without_sensing(
        self, cfg, controller
    ):
        touches = _blocks([NONE], 2000)
        joint = _drive(_params(cfg, controller), touches)
        none = _drive(_params(cfg, PAIRS[controller][1]), touches)
        for a, b in zip(joint[:3], none[:3], strict=True):
            assert np.array_equal(a, b)

    def test_kernels_match_numpy_twins_under_partial_contact(
        self, cfg, rng, controller
    ):
        p = _params(cfg, controller)
        touches = (rng.random((1500, N_LINKS)) < 0.3).astype(float)
        touches[:300] = 0.0  # a run in the open first
        got = _drive(p, touches)
        want = _drive(p, touches, twin=True)
        for a, b in zip(got[:3], want[:3], strict=True):
            scale = max(np.abs(b).max(), 1e-3)
            assert np.max(np.abs(a - b)) <= 1e-10 * scale
        for name, a, b in zip(got[3]._fields, got[3], want[3], strict=True):
            if name != "tmp":
                assert np.allclose(a, b, rtol=1e-10, atol=1e-13), name


class TestPartialContact:
    def test_serpenoid_only_joints_next_to_touching_links_change(self, cfg):
        p = _params(cfg, "serpenoid_joint_T")
        free = _drive(p, _blocks([NONE], 1500))
        for links, joints in (
            ([0], [0]),
            ([2], [1, 2]),
            ([5], [4]),
            ([1, 4], [0, 1, 3, 4]),
        ):
            touch = NONE.copy()
            touch[links] = 1.0
            run = _drive(p, _blocks([touch, NONE], 1500, block=500))
            others = [j for j in range(N_JOINTS) if j not in joints]
            assert np.array_equal(run[0][:, others], free[0][:, others]), links
            # the touched joints narrowed (Eq. 7: α_h,i falls while z_i = 1)
            a = run[3].alpha
            assert np.all(a[joints] < p.alpha_ref - 0.05)
            assert np.all(a[others] == p.alpha_ref)

    def test_shc_one_step_of_contact_moves_only_the_touched_joints_kernels(self, cfg):
        p = _params(cfg, "shc_joint_T")
        touch = NONE.copy()
        touch[5] = 1.0  # the head link: joint 4 (kernels 3..6 of each cycle) and z_T
        _, _, _, s_touch = _drive(p, touch[None, :])  # contact on the first advance
        _, _, _, s_free = _drive(p, NONE[None, :])
        reached = [3, 4, 5, 6, 7, 12, 13, 14, 15, 16]  # and kernels 7, 16 (z_T)
        assert np.flatnonzero(s_touch.rate == 1.0 + p.k_T).tolist() == reached
        assert np.all(np.delete(s_touch.rate, reached) == 1.0)
        changed = np.flatnonzero(s_touch.x != s_free.x)
        assert 0 < len(changed) and set(changed) <= set(reached)

    @pytest.mark.parametrize("link", [0, 5])
    def test_shc_contact_at_one_end_narrows_the_joints_nearest_it_most(self, cfg, link):
        touch = NONE.copy()
        touch[link] = 1.0  # the tail (0) or head (5) link held against a wall
        n = 12000  # 12 s, amplitudes over the last 8 s
        amp = {}
        for name, t in (("shc_joint_T", touch), ("shc_lu_T", touch), ("shc_lu", NONE)):
            refs = _drive(_params(cfg, name), _blocks([t], n))[0][4000:]
            amp[name] = np.ptp(refs, axis=0)
        joint = amp["shc_joint_T"] / amp["shc_lu"]
        glob = amp["shc_lu_T"] / amp["shc_lu"]
        order = joint if link == 0 else joint[::-1]  # nearest joint first
        assert np.all(np.diff(order) > 0)  # narrowest next to the touching link
        assert np.all(joint < 1.0)  # every joint shares the sped-up network
        assert np.all(joint > glob)  # one link in contact narrows less than z_T does


class TestRuns:
    @pytest.mark.parametrize("controller", list(PAIRS))
    def test_compiled_loop_matches_numpy_twin_in_a_narrow_channel(
        self, cfg, controller
    ):
        from shcsnake.config import load_config
        from shcsnake.sim import _run, run_numpy, series_columns

        c = load_config(overrides=["sim.decimation=1"])
        walls, start = straight_channel(0.20), (0.0, 0.015)
        packed = pack_run(c, controller, 0.3, walls=walls, start=start)
        n_rec = packed.sim.n_steps + 1
        rec = np.full((n_rec, len(series_columns())), np.nan)
        status, _, contact_steps, r, *_ = _run(*packed, np.random.default_rng(5), rec)
        ref = run_numpy(packed, np.random.default_rng(5))
        assert status == 0 and r == n_rec == ref.shape[0] and contact_steps > 100
        # rounding only (the twin's xρ is a matrix product): a touch sensed on a
        # different step would differ by orders more; per-kernel rates grow it to
        # ~3e-10 in 0.3 s where test_sim's global ones reach ~4e-11
        scale = np.maximum(np.abs(ref).max(axis=0), 1e-3)
        assert np.all(np.abs(rec - ref) <= 1e-9 * scale)

    @pytest.mark.slow
    @pytest.mark.parametrize("controller", list(PAIRS))
    def test_per_joint_controller_swims_through_a_straight_channel(
        self, cfg, controller
    ):
        run = simulate(
            cfg, controller, 20.0, walls=straight_channel(0.30),
            environment="straight:0.30",
        )  # fmt: skip
        free = simulate(
            cfg, PAIRS[controller][1], 20.0, walls=straight_channel(0.30),
            environment="straight:0.30",
        )  # fmt: skip
        assert run.status == "ok"
        assert run.summary["contact_fraction"] > 0.2  # the walls were felt
        assert run.summary["v_avg"] > 0.02  # forward, as the (+T) controllers do
        assert run.summary["v_avg"] > free.summary["v_avg"]  # better than no sensing
