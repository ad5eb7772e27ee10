"""Placeholder until the seeds branch lands (replicate_seed only)."""

import numpy as np


def replicate_seed(root: int, r: int) -> int:
    if r == 0:
        return int(root)
    ss = np.random.SeedSequence(root, spawn_key=(8, r))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))
