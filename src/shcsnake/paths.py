"""Reference paths of a run: progress along them and the CM's offset from them.

The records the environments (:mod:`shcsnake.environments`) and the channel generators
(:mod:`shcsnake.channels`, :mod:`shcsnake.bend_channels`) share: a straight
:class:`Line` (every paper experiment's), a :class:`PolylinePath` (a centre line) and a
:class:`BranchPath` (a stem and its exits, a T channel), all of the :class:`Path`
protocol. They sit below both, so a generator builds the path of its channels without
importing the environments.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["BranchPath", "Line", "Path", "PolylinePath"]


@dataclass(frozen=True)
class Line:
    """A straight reference path along +x through y = ``y0`` (every experiment's today).

    Progress along it is X_CM (:meth:`arc_length`, SPEC §5) and the heading control of
    Eq. (3) steers the CM's offset from it (:meth:`offset`) to zero. The compiled
    steering kernel reads Y_CM itself, so a steered environment needs ``y0 = 0``.
    """

    y0: float = 0.0

    def arc_length(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Distance travelled along the path at the CM positions (x, y): X_CM itself."""
        return np.asarray(x)

    def offset(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Signed lateral offset of the CM from the path (m), the error steering removes."""
        return np.asarray(y) - self.y0

    def heading(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """The path's direction: +x everywhere."""
        return np.zeros(np.shape(x))

    def steering_vertices(self) -> None:
        """The vertices the heading control steers along: None, the line y = 0 itself
        (the steering kernel's Eq. (3) on Y_CM, SPEC §3)."""
        if self.y0 != 0.0:
            raise ValueError("steering along a line needs y0 = 0 (Eq. 3 reads Y_CM)")


class Path(Protocol):
    """A run's reference path: progress along it and the CM's offset from it.

    ``arc_length`` is the distance along the path of the CM's nearest point on it
    (progress, SPEC §5, measured along the channel), ``offset`` the CM's signed
    lateral distance from it (left positive: the error the heading control of
    Eq. (3) removes) and ``heading`` the path's direction there (rad).
    """

    def arc_length(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]: ...

    def offset(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]: ...

    def heading(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]: ...

    def steering_vertices(self) -> NDArray[np.float64] | None: ...


@dataclass(frozen=True, eq=False)
class PolylinePath:
    """A centre line through vertices ``xy`` ((m, 2), m): arc length from ``xy[0]``.

    A point's arc length is that of its nearest point on the polyline (first
    segment on ties); before the first vertex and past the last the end segments
    continue as rays (``rays``: at the start, at the end), so the arc length keeps
    growing (or falls below 0). Along a straight line y = 0 from (x0, 0) it is
    X_CM − x0.
    """

    xy: NDArray[np.float64]
    rays: tuple[bool, bool] = (True, True)

    def __post_init__(self) -> None:
        xy = np.ascontiguousarray(self.xy, dtype=np.float64)
        if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < 2:
            raise ValueError(f"a path needs (m >= 2, 2) vertices, got {xy.shape}")
        seg = np.diff(xy, axis=0)
        length = np.hypot(seg[:, 0], seg[:, 1])
        if not (length > 0).all():
            raise ValueError("a path's segments must have positive length")
        object.__setattr__(self, "xy", xy)
        object.__setattr__(self, "_t", seg / length[:, None])
        object.__setattr__(self, "_cum", np.concatenate([[0.0], np.cumsum(length)]))

    @property
    def length(self) -> float:
        """The path's total arc length (m)."""
        return float(self._cum[-1])

    def project(self, x: ArrayLike, y: ArrayLike):
        """(arc length, offset, segment, distance²) of the nearest points."""
        x = np.asarray(x, dtype=np.float64)[..., None]
        y = np.asarray(y, dtype=np.float64)[..., None]
        a, t, L = self.xy[:-1], self._t, np.diff(self._cum)
        along = (x - a[:, 0]) * t[:, 0] + (y - a[:, 1]) * t[:, 1]
        k = np.arange(len(L))
        lo = np.where((k == 0) & self.rays[0], -np.inf, 0.0)
        hi = np.where((k == len(L) - 1) & self.rays[1], np.inf, L)
        s = np.clip(along, lo, hi)
        ex = x - a[:, 0] - s * t[:, 0]
        ey = y - a[:, 1] - s * t[:, 1]
        d2 = ex * ex + ey * ey
        j = np.argmin(d2, axis=-1)
        pick = np.take_along_axis
        jj = j[..., None]
        arc = self._cum[j] + pick(s, jj, -1)[..., 0]
        off = pick(t[:, 0] * ey - t[:, 1] * ex, jj, -1)[..., 0]
        return arc, off, j, pick(d2, jj, -1)[..., 0]

    def arc_length(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        return self.project(x, y)[0]

    def offset(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        return self.project(x, y)[1]

    def heading(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        from shcsnake import _libm  # NumPy's arctan2 is CPU-dispatched

        j = self.project(x, y)[2]
        return _libm.arctan2(self._t[j, 1], self._t[j, 0])

    def steering_vertices(self) -> NDArray[np.float64]:
        """The vertices the heading control steers along (``control.steering``)."""
        return self.xy


@dataclass(frozen=True, eq=False)
class BranchPath:
    """A stem and the exits leaving from its end (a T channel): the arc length of an
    exit's point continues the stem's (the exits start where the stem ends).

    An exit has no ray before its start (``PolylinePath.rays``). A point belongs to
    the branch it is nearest to (the stem on ties);
    :meth:`branch` says which (−1 the stem, k exit k).
    """

    stem: PolylinePath
    exits: tuple[PolylinePath, ...]

    def __post_init__(self) -> None:
        exits = tuple(PolylinePath(e.xy, (False, e.rays[1])) for e in self.exits)
        object.__setattr__(self, "exits", exits)

    def _all(self, x: ArrayLike, y: ArrayLike):
        from shcsnake import _libm  # NumPy's arctan2 is CPU-dispatched

        parts = [self.stem.project(x, y)]
        parts += [e.project(x, y) for e in self.exits]
        d2 = np.stack([p[3] for p in parts])
        k = np.argmin(d2, axis=0)
        arc = np.stack([p[0] for p in parts])
        arc[1:] += self.stem.length
        off = np.stack([p[1] for p in parts])
        head = np.stack(
            [_libm.arctan2(b._t[p[2], 1], b._t[p[2], 0])
             for b, p in zip([self.stem, *self.exits], parts, strict=True)]
        )  # fmt: skip
        pick = lambda a: np.take_along_axis(a, k[None], 0)[0]  # noqa: E731
        return pick(arc), pick(off), pick(head), k - 1

    def arc_length(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        return self._all(x, y)[0]

    def offset(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        return self._all(x, y)[1]

    def heading(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        return self._all(x, y)[2]

    def steering_vertices(self) -> NDArray[np.float64]:
        """Steering along a branching path is undefined (which exit?): refused."""
        raise ValueError(
            "steering along a branching path (a T channel) is undefined: run it with "
            "steering off"
        )

    def branch(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.int64]:
        """−1 where the CM is nearest the stem, k where it is nearest exit k."""
        return self._all(x, y)[3]
