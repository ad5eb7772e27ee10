"""The groups of a statistics frame (paper §3.3; SPEC §7): their order, their values
and the bootstrap stream of each.

* :func:`group_order` -- the order of the groups of a column.
* :func:`split_groups` -- the finite values of each group, the non-finite ones dropped
  and counted (:class:`Groups`).
* :func:`group_rng` -- the seeded bootstrap generator of group ``k``.
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from shcsnake import seeds

__all__ = ["Groups", "group_order", "group_rng", "is_constant", "split_groups"]


@dataclass(frozen=True)
class Groups:
    """The finite values of each group, in group order.

    ``labels[k]``'s values are ``values[k]``; ``n_dropped[k]`` counts its non-finite
    values (NaN, infinite), left out.
    """

    labels: tuple[Hashable, ...]
    values: tuple[np.ndarray, ...]
    n_dropped: tuple[int, ...]


def group_order(
    df: pd.DataFrame, group: str, order: Sequence[Hashable] | None = None
) -> tuple[Hashable, ...]:
    """The order of the groups of ``df[group]``.

    Parameters
    ----------
    df : pandas.DataFrame
    group : str
        Name of the grouping column.
    order : sequence, optional
        Explicit order. Rows of other groups are ignored by the functions of
        :mod:`shcsnake.stats`; listed groups without rows are empty groups.

    Returns
    -------
    tuple
        ``order`` if given; else the category order of an *ordered* categorical column
        (restricted to the categories that occur); else the order of first appearance.
        Missing group labels are never a group.
    """
    _require_column(df, group, "group")
    if order is not None:
        order = tuple(order)
        if len(set(order)) != len(order):
            raise ValueError(f"order must not repeat a group, got {order!r}")
        return order
    col = df[group]
    present = pd.unique(col.dropna())
    if isinstance(col.dtype, pd.CategoricalDtype) and col.dtype.ordered:
        seen = set(present)
        return tuple(c for c in col.dtype.categories if c in seen)
    return tuple(present)


def group_rng(seed: int, k: int, replicate: int | None = None) -> np.random.Generator:
    """Generator of group ``k``: ``seeds.rng(seed, "bootstrap", k)``, i.e.
    ``default_rng(SeedSequence(seed, spawn_key=(6, k)))``.

    Each group's bootstrap stream depends only on the root ``seed`` and the group's
    index ``k`` in the group order, never on the other groups' data; the bootstrap
    namespace (:mod:`shcsnake.seeds`) keeps it apart from the channel and run streams.
    ``replicate`` r = 1, 2, … gives the independent streams ``spawn_key=(6, k, r)`` of
    the Monte-Carlo error (:func:`shcsnake.stats.bca_mc_error`); the reported interval
    always uses ``(6, k)``.
    """
    ids = (k,) if replicate is None else (k, replicate)
    return seeds.rng(seed, "bootstrap", *ids)


def _require_column(df: pd.DataFrame, name: str, what: str) -> None:
    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"df must be a pandas DataFrame, got {type(df).__name__}")
    if name not in df.columns:
        raise ValueError(
            f"{what} column {name!r} not in the data (columns: {', '.join(map(str, df.columns))})"
        )


def split_groups(
    df: pd.DataFrame, value: str, group: str, order: Sequence[Hashable] | None
) -> Groups:
    """Finite values of each group in ``group_order``; non-finite values dropped.

    Parameters
    ----------
    df : pandas.DataFrame
        One row per run.
    value : str
        Numeric metric column.
    group, order
        As in :func:`group_order`.

    Returns
    -------
    Groups
        The groups' labels, finite values and counts of dropped values.
    """
    _require_column(df, value, "value")
    labels = group_order(df, group, order)
    col = df[value]
    if not pd.api.types.is_numeric_dtype(col) or pd.api.types.is_bool_dtype(col):
        raise ValueError(
            f"value column {value!r} must be numeric, got dtype {col.dtype}"
        )
    x = col.to_numpy(dtype=float, na_value=np.nan)
    g = df[group].to_numpy(dtype=object)
    values, dropped = [], []
    for label in labels:
        xi = x[g == label]
        finite = np.isfinite(xi)
        values.append(xi[finite])
        dropped.append(int(xi.size - finite.sum()))
    return Groups(labels, tuple(values), tuple(dropped))


def is_constant(x: np.ndarray) -> bool:
    """Whether ``x`` has values and all of them are equal."""
    return x.size > 0 and bool(np.all(x == x[0]))
