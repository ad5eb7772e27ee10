"""How the hot loop is compiled.

:data:`kernel` compiles a per-step function: ``numba.njit(cache=True)`` without
numba's runtime (NRT). A kernel therefore cannot allocate (numba refuses to compile one
that tries), which enforces the loop's "nothing allocated per step", and it pays no
atomic reference counting when it reads arrays out of the typed records it is given
(that would cost ~10 ns per array per call: the heading error took 105 ns instead of
8 ns with NRT). Functions that allocate (the loop's set-up, ``init_state``) use plain
``numba.njit(cache=True)``.
"""

from __future__ import annotations

import numba

__all__ = ["kernel"]

kernel = numba.njit(cache=True, _nrt=False)
