"""Seed namespaces (shcsnake.seeds): one per stage, never shared (issue 21)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from shcsnake import seeds
from shcsnake.channels import uneven_channel
from shcsnake.config import load_config
from shcsnake.experiments import (
    Environment,
    open_environment,
    parse_environment,
    seed_key,
)
from shcsnake.learn import LEARN_KEY, SimulatorCost
from shcsnake.stats import group_rng

ROOT = 1507644
IDS = range(6)


def stage_keys(stage: str) -> set[tuple[int, ...]]:
    """Every spawn key a stage makes, its ids over a small range (as the code uses it)."""
    if stage == "learning":
        return {seeds.spawn_key(stage)}
    if stage in ("channels", "replicate"):
        return {seeds.spawn_key(stage, i) for i in IDS}
    if stage == "bootstrap":
        return {seeds.spawn_key(stage, k) for k in IDS} | {
            seeds.spawn_key(stage, k, r) for k in IDS for r in IDS
        }
    return {seeds.spawn_key(stage, c, e) for c in IDS for e in IDS}  # experiments


def test_namespace_ids_are_unique_words():
    ids = list(seeds.NAMESPACES.values())
    assert len(set(ids)) == len(ids)
    assert all(isinstance(i, int) and 0 <= i <= seeds.MAX_ID for i in ids)
    assert {"channels", "learning", "bootstrap", "replicate"} <= set(seeds.NAMESPACES)


def test_every_key_starts_with_its_stages_id():
    for stage, sid in seeds.NAMESPACES.items():
        assert all(key[0] == sid for key in stage_keys(stage)), stage


def test_no_two_stages_share_a_key_or_a_stream():
    keys = {stage: stage_keys(stage) for stage in seeds.NAMESPACES}
    for a, b in itertools.combinations(keys, 2):
        assert not keys[a] & keys[b], (a, b)
    # ... nor a stream: the first draws of all keys of all stages are distinct
    first = [
        seeds.key_rng(ROOT, key).integers(0, 2**63)
        for ks in keys.values()
        for key in ks
    ]
    assert len(set(first)) == len(first)


def test_ids_are_single_words():
    # a two-word id would alias a longer key: (6, 2**32 + 5) hashes as (6, 5, 1)
    with pytest.raises(ValueError, match=r"spawn key id must be in \[0, 4294967295\]"):
        seeds.spawn_key("bootstrap", 2**32 + 5)


def test_the_modules_draw_from_their_namespaces():
    cfg = load_config()
    lu = cfg["controllers"]["shc_lu_T"]["id"]  # its config id, 3
    assert lu == 3
    assert seed_key(open_environment(), lu) == seeds.spawn_key("open_water", lu, 0)
    assert seed_key(parse_environment(cfg, "straight:0.30"), lu) == (
        seeds.spawn_key("straight", lu, 300)
    )
    uneven = Environment("uneven", "uneven:17", 17)
    assert seed_key(uneven, lu) == seeds.spawn_key("uneven", lu, 17)
    assert LEARN_KEY == seeds.spawn_key("learning")
    a, b = group_rng(ROOT, 3, 2), seeds.rng(ROOT, "bootstrap", 3, 2)
    assert a.random(4).tolist() == b.random(4).tolist()


def test_channel_walls_come_from_the_channels_namespace():
    """Uneven channel c's first step is the first pair of ``rng(root, "channels", c)``,
    not the learning evaluations' normals (the streams of channel 4 before issue 21)."""
    p = load_config()["uneven"]
    w = uneven_channel(4, ROOT, p)
    i = np.flatnonzero(w.x > p["lead_in_length"] + 1e-12)[0]  # first random vertex
    step = (w.y_upper[i] - w.y_upper[i - 1], w.y_lower[i] - w.y_lower[i - 1])
    # the first pair is not redrawn in this channel (the width rules hold for it)
    np.testing.assert_allclose(
        step, seeds.rng(ROOT, "channels", 4).normal(0.0, p["sigma"], 2), rtol=1e-12
    )
    learning = seeds.key_rng(ROOT, LEARN_KEY).standard_normal(2) * p["sigma"]
    assert not np.allclose(step, learning, rtol=1e-6, atol=0.0)


def test_an_uneven_channel_and_the_learning_never_share_a_stream(monkeypatch):
    """Issue 21, through the modules themselves: the streams uneven channel 4 and a
    learning evaluation draw from (every SeedSequence they make) are distinct. On the
    old code both were ``SeedSequence(seed, spawn_key=(4,))``."""
    made: list[np.random.SeedSequence] = []

    class Recording(np.random.SeedSequence):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            made.append(self)

    monkeypatch.setattr(np.random, "SeedSequence", Recording)
    cfg = load_config(overrides=["learning.duration=0.01"])
    uneven_channel(4, cfg["seed"], cfg["uneven"])
    channel, made[:] = list(made), []
    SimulatorCost(cfg)(np.tile([3.0, 3.0, 7.0, 7.0], (5, 1)))
    learning = list(made)
    assert channel and learning

    def normals(seqs):
        return {tuple(np.random.default_rng(s).standard_normal(4)) for s in seqs}

    assert not normals(channel) & normals(learning)


class TestReplicateSeed:
    def test_zero_is_the_root(self):
        assert seeds.replicate_seed(ROOT, 0) == ROOT
        assert seeds.replicate_seed(0, 0) == 0

    def test_deterministic_distinct_non_negative_int64(self):
        s = [seeds.replicate_seed(ROOT, r) for r in range(100)]
        assert s == [seeds.replicate_seed(ROOT, r) for r in range(100)]
        assert len(set(s)) == 100
        assert all(type(x) is int and 0 <= x <= np.iinfo(np.int64).max for x in s)
        assert [seeds.replicate_seed(ROOT + 1, r) for r in range(1, 100)] != s[1:]

    def test_documented_derivation(self):
        word = np.random.SeedSequence(
            ROOT, spawn_key=(seeds.NAMESPACES["replicate"], 7)
        ).generate_state(1, np.uint64)[0]
        assert seeds.replicate_seed(ROOT, 7) == int(word) >> 1

    def test_a_replicate_root_is_a_valid_root(self):
        r1 = seeds.replicate_seed(ROOT, 1)
        assert seeds.replicate_seed(r1, 0) == r1
        seeds.rng(r1, "channels", 0)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: seeds.rng(-1, "channels", 0), "root seed must be in"),
        (lambda: seeds.rng(2**63, "channels", 0), "root seed must be in"),
        (lambda: seeds.rng(True, "channels", 0), "root seed must be an integer"),
        (lambda: seeds.rng(1.0, "channels", 0), "root seed must be an integer"),
        (lambda: seeds.rng(1, "channels", -1), "spawn key id must be in"),
        (lambda: seeds.rng(1, "channels", 2.0), "spawn key id must be an integer"),
        (lambda: seeds.rng(1, "channels", False), "spawn key id must be an integer"),
        (lambda: seeds.rng(1, "nowhere", 0), "unknown seed stage 'nowhere'"),
        (lambda: seeds.key_rng(1, (4, -2)), "spawn key id must be in"),
        (lambda: seeds.replicate_seed(-5, 1), "root seed must be in"),
        (lambda: seeds.replicate_seed(5, -1), "replicate must be in"),
        (lambda: seeds.replicate_seed(5, 1.5), "replicate must be an integer"),
        (lambda: seeds.replicate_seed(5, True), "replicate must be an integer"),
    ],
)
def test_bad_input_is_a_clear_value_error(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_numpy_integers_are_accepted():
    a = seeds.rng(np.int64(ROOT), "channels", np.int32(3)).random()
    assert a == seeds.rng(ROOT, "channels", 3).random()
