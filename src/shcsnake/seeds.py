"""The study's seed namespaces: every random draw comes from here.

Every stochastic stage draws from ``numpy.random.default_rng(SeedSequence(root,
spawn_key=(NAMESPACES[stage], *ids)))``: ``root`` is the config's ``seed`` and ``ids`` are
the job's stable identity (never list positions: a controller's id is its ``id`` in the
config), so a draw is the same whichever job, shard or core count makes it. Each stage
owns one namespace id. The stages that are not experiments have theirs here; an
experiment declares its own (``Experiment.seed_namespace``, the ids 1, 2, 3 and 11 of
the paper's and the bends experiments) and :func:`register_namespace` adds it when the
experiment is registered, refusing an id or a name already taken:

=============  ====  ====================================================  ============
stage          id    spawn key                                             drawn by
=============  ====  ====================================================  ============
open_water     1     (1, controller id, 0)                                 SHC noise
straight       2     (2, controller id, width in mm)                       SHC noise
uneven         3     (3, controller id, channel)                           SHC noise
learning       4     (4,)  (every evaluation: common random numbers)       SHC noise
single         5     (5, controller id, env id)  (``shcsnake simulate``)   SHC noise
bootstrap      6     (6, k), (6, k, r)  (group k; Monte-Carlo replicate r)  BCa
channels       7     (7, c)  (uneven channel c)                            wall steps
replicate      8     (8, r)  (root seed of replicated draw r)              seeds
channels_s     9     (9, c)  (S channel c, issue 22)                       bends, walls
channels_t     10    (10, c)  (T channel c, issue 22)                      walls
bends          11    (11, controller id, env id)  (S: c, T: 10000 + c)     SHC noise
screening      12    (12, 0) the Morris design; (12, 1) its bootstrap       design, CI
=============  ====  ====================================================  ============

Why no two stages share a stream: every id is a 32-bit word (0 <= id < 2**32) and every
root is below 2**63, so ``SeedSequence`` hashes exactly the words ``(root, 0…, stage id,
*ids)``; two different keys are two different word sequences, and keys of different
stages differ in their first word. (A larger id would be split into several words:
``(6, 2**32 + 5)`` would be the words of ``(6, 5, 1)``; hence the bound.)

Changed streams (issue 21): the uneven channels used ``spawn_key=(c,)``, so channel 4
drew the very stream of every learning evaluation, ``(4,)`` (identical normals), and
channels 1, 2, 3 and 5 the first words of the experiments' keys. They now draw from
their own namespace, ``(7, c)``, so every uneven channel (and every uneven-channel
result) changed once. All other keys are as before: runs ``(1–5, …)``, learning
``(4,)``, bootstrap ``(6, k[, r])``.

The one fixed generator outside this module is the jitter of Fig. 10's dots
(``default_rng(0)``, a plotting detail, the same for every root seed).
"""

from __future__ import annotations

import numbers

import numpy as np

__all__ = [
    "MAX_ID",
    "MAX_ROOT",
    "NAMESPACES",
    "check_key",
    "key_rng",
    "register_namespace",
    "replicate_seed",
    "rng",
    "seed_sequence",
    "spawn_key",
]

#: Namespace id of each stage (the first word of its spawn keys); unique. The
#: experiments' (open_water 1, straight 2, uneven 3, bends 11) are added as they are
#: registered (:func:`register_namespace`).
NAMESPACES: dict[str, int] = {
    "learning": 4,
    "single": 5,
    "bootstrap": 6,
    "channels": 7,
    "replicate": 8,
    "channels_s": 9,
    "channels_t": 10,
    "screening": 12,
}

#: Largest id of a spawn key: one 32-bit word of the SeedSequence's entropy.
MAX_ID = 2**32 - 1
#: Largest root seed: seeds are stored as int64.
MAX_ROOT = 2**63 - 1


def _check_int(value: object, what: str, maximum: int) -> int:
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{what} must be an integer, got {value!r}")
    if not 0 <= int(value) <= maximum:
        raise ValueError(f"{what} must be in [0, {maximum}], got {value}")
    return int(value)


def register_namespace(stage: str, namespace: int) -> None:
    """Give ``stage`` the namespace id ``namespace`` (an experiment's, when it is
    registered); ValueError when the id is another stage's or the stage has another."""
    namespace = _check_int(namespace, f"seed namespace of '{stage}'", MAX_ID)
    owner = {v: k for k, v in NAMESPACES.items()}.get(namespace)
    if owner not in (None, stage):
        raise ValueError(
            f"seed namespace {namespace} of '{stage}' is already '{owner}''s"
        )
    if NAMESPACES.get(stage, namespace) != namespace:
        raise ValueError(
            f"seed stage '{stage}' already has the namespace {NAMESPACES[stage]}"
        )
    NAMESPACES[stage] = namespace


def check_key(key: tuple[int, ...]) -> tuple[int, ...]:
    """``key`` as a tuple of Python ints, each in [0, MAX_ID] (else ValueError)."""
    return tuple(_check_int(k, "spawn key id", MAX_ID) for k in key)


def spawn_key(stage: str, *ids: int) -> tuple[int, ...]:
    """The spawn key ``(NAMESPACES[stage], *ids)`` of one draw of ``stage``."""
    if stage not in NAMESPACES:
        raise ValueError(
            f"unknown seed stage '{stage}' (choose from {', '.join(NAMESPACES)})"
        )
    return (NAMESPACES[stage], *check_key(ids))


def seed_sequence(root: int, stage: str, *ids: int) -> np.random.SeedSequence:
    """``SeedSequence(root, spawn_key=(NAMESPACES[stage], *ids))``."""
    return np.random.SeedSequence(
        _check_int(root, "root seed", MAX_ROOT), spawn_key=spawn_key(stage, *ids)
    )


def rng(root: int, stage: str, *ids: int) -> np.random.Generator:
    """The generator of one draw of ``stage``: ``default_rng(seed_sequence(...))``."""
    return np.random.default_rng(seed_sequence(root, stage, *ids))


def key_rng(root: int, key: tuple[int, ...]) -> np.random.Generator:
    """The generator of a spawn key made by :func:`spawn_key` and carried as data
    (a simulation's ``seed_key``): ``default_rng(SeedSequence(root, spawn_key=key))``.
    """
    return np.random.default_rng(
        np.random.SeedSequence(
            _check_int(root, "root seed", MAX_ROOT), spawn_key=check_key(tuple(key))
        )
    )


def replicate_seed(root: int, r: int) -> int:
    """Root seed of replicated draw ``r`` of the study (e.g. a fresh set of channels).

    ``r = 0`` is ``root`` itself, so replicate 0 is the reported study. For ``r >= 1`` it
    is the first 64-bit word of ``SeedSequence(root, spawn_key=(8, r))`` shifted right
    by one bit: a non-negative int64 (valid config seed), the same on every machine.
    """
    root = _check_int(root, "root seed", MAX_ROOT)
    r = _check_int(r, "replicate", MAX_ID)
    if r == 0:
        return root
    word = seed_sequence(root, "replicate", r).generate_state(1, np.uint64)[0]
    return int(word >> np.uint64(1))
