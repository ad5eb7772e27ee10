"""The named metrics of the fidelity scorecard: our value of each claim, from the results.

A claim of ``data/claims.yaml`` names one metric of :data:`METRICS` and its arguments;
the metric reads the pipeline's outputs through an :class:`Inputs` and returns our value
(a number, or an :class:`Ours` with an extra condition ``ok`` and a note). A metric
raises :class:`Missing` when an input it needs is absent (the claim reads ``n/a``).

Arguments use the paper's vocabulary: ``controller`` (a controller id, SPEC §3),
``column`` (a column of ``runs.parquet``: ``v_avg``, ``cot``, ``cot_after_1s``,
``amp_5``, …), ``a``/``b`` (the two controllers compared, ``a`` relative to ``b``),
``base`` (an unsensorised controller, compared with its tactile variant ``base_T``),
``weights`` (``lu``, ``anguilliform`` or ``learned``: the SHC weight matrix w),
``value`` (the metric of ``shcsnake stats``: ``v_avg`` or ``cot``).

Inputs (all optional; a metric whose input is missing raises :class:`Missing`):

* ``runs.parquet`` — the aggregated run rows (open water, straight, uneven);
* ``stats/{v_avg,cot}/{kruskal,dunn,bca}.csv`` — ``shcsnake stats`` of the uneven runs;
* ``learning/weights.json`` — the learned λ (weight phases and amplitudes);
* ``channels/uneven.parquet`` — the uneven channels (width and wander of the Discussion);
* a config (the packaged paper config by default) for the LU λ and the robot geometry.

The metrics live by the paper's section, each module registering its own in
:data:`METRICS` (:func:`metric`):

* :mod:`~shcsnake.claim_metrics.core` -- :class:`Ours`, :class:`Missing`,
  :class:`Inputs`, :data:`CONFIG_READS`, the registry and the shared access helpers;
* :mod:`~shcsnake.claim_metrics.swimming` -- obstacle-free swimming (§3.1, Table 4:
  velocities, COT, gait amplitudes and phases, the SHC weights);
* :mod:`~shcsnake.claim_metrics.straight` -- the straight channels (§3.2);
* :mod:`~shcsnake.claim_metrics.uneven` -- the uneven channels (§3.3, Table 5: progress
  classes and the statistics of ``shcsnake stats``);
* :mod:`~shcsnake.claim_metrics.discussion` -- the Discussion's channel geometry (§4:
  width and lateral wander in robot widths, §2.3.3).
"""

from __future__ import annotations

# the section modules register their metrics in METRICS when imported
from shcsnake.claim_metrics import discussion, straight, swimming, uneven  # noqa: F401
from shcsnake.claim_metrics.core import (
    ALPHA,
    CONFIG_READS,
    METRICS,
    Inputs,
    Missing,
    Ours,
    metric,
)

__all__ = ["ALPHA", "CONFIG_READS", "METRICS", "Inputs", "Missing", "Ours", "metric"]
