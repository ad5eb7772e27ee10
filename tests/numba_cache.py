"""A private numba cache for tests whose processes must not write to the project's."""

from __future__ import annotations

import shutil
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def seeded_numba_cache(cache: Path) -> Path:
    """``cache`` as a private numba cache (``NUMBA_CACHE_DIR``) holding a copy of the
    project's compiled kernels (its in-tree ``__pycache__``), so a process that
    specialises the loop for a test-only family compiles only that loop, and not
    every kernel again from cold, while the project's cache index never sees it.

    The copies sit where numba's user-provided locator looks for each source
    directory's cache. A missing entry (no in-tree cache yet) or a stale one is only
    compiled again, since numba checks each entry's source stamp."""
    from numba.core.caching import UserProvidedCacheLocator

    for index in sorted((REPO / "src").rglob("__pycache__/*.nbi")):
        source_dir = index.parent.parent
        sub = UserProvidedCacheLocator.get_suitable_cache_subpath(source_dir / "_.py")
        dst = cache / sub
        dst.mkdir(parents=True, exist_ok=True)
        for f in index.parent.glob(index.name.removesuffix(".nbi") + ".*"):
            if f.suffix in (".nbi", ".nbc"):
                shutil.copy2(f, dst / f.name)
    return cache
