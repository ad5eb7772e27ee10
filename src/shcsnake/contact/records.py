"""The wall contact's records: its parameters from the config, and one link's load.

:class:`ContactParams` is what every contact kernel reads of ``config["contact"]``
(§2.3.2, Eq. 23, Table 3), built and validated by :func:`pack`; :class:`ContactForces`
is the allocating front end's result (:func:`shcsnake.contact.link_contact_forces`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np

__all__ = ["ContactForces", "ContactParams", "pack", "validate_params"]


class ContactForces(NamedTuple):
    """Per-link contact load. fx, fy : (n,) N; tau : (n,) N m about the link CM."""

    fx: np.ndarray
    fy: np.ndarray
    tau: np.ndarray
    n_contact: int


class ContactParams(NamedTuple):
    """Wall contact (§2.3.2, Eq. 23, Table 3); built by :func:`pack`."""

    k_wall: float  # N/m (per unit length of outline under the "spacing" factor)
    c_wall: float  # N s/m
    mu_s: float  # static friction coefficient
    mu_k: float  # kinetic friction coefficient
    v0: float  # m/s, speed of maximum static friction
    v1: float  # m/s, speed from which friction is kinetic only
    dx_segment: float  # m, spacing of the outline points
    force_factor: float  # m, the factor in F_N; 0 means each point's Δs ("spacing")


def pack(contact: Mapping[str, Any]) -> ContactParams:
    """:class:`ContactParams` from ``config["contact"]``, validated.

    ``force_factor`` is ``"spacing"`` (or absent: SPEC's force per unit length) or a
    length in m (see :mod:`shcsnake.contact.law`).
    """
    try:
        values = {k: contact[k] for k in ContactParams._fields if k != "force_factor"}
    except KeyError as exc:
        raise ValueError(f"contact config lacks key {exc.args[0]!r}") from None
    factor = contact.get("force_factor", "spacing")
    values["force_factor"] = 0.0 if factor == "spacing" else factor
    try:
        p = ContactParams(**{k: float(v) for k, v in values.items()})
    except (TypeError, ValueError):
        raise ValueError(f"contact parameters must be numbers, got {values}") from None
    validate_params(p)
    return p


def validate_params(p: ContactParams) -> None:
    """Raise ValueError unless ``p`` is finite with k, c, μ ≥ 0, 0 < v0 < v1,
    dx_segment > 0 and force_factor ≥ 0."""
    if not np.isfinite(np.array(p)).all():
        raise ValueError(f"contact parameters must be finite, got {p}")
    if p.k_wall < 0 or p.c_wall < 0 or p.mu_s < 0 or p.mu_k < 0:
        raise ValueError(f"k_wall, c_wall, mu_s, mu_k must be >= 0, got {p}")
    if not (0 < p.v0 < p.v1):
        raise ValueError(f"need 0 < v0 < v1, got v0={p.v0}, v1={p.v1}")
    if not p.dx_segment > 0:
        raise ValueError(f"dx_segment must be positive, got {p.dx_segment}")
    if p.force_factor < 0:
        raise ValueError(
            f"force_factor must be 'spacing' or >= 0, got {p.force_factor}"
        )
