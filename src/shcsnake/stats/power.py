"""The a priori power analysis of the uneven-channel experiment (paper §2.3.3).

* :func:`anova_sample_size`, :func:`anova_power` -- the G*Power one-way ANOVA
  calculation (``statsmodels`` ``FTestAnovaPower``).
* :func:`power_analysis` -- it on the config's ``stats.power_*`` keys, beside the
  design's number of channels (:func:`shcsnake.stats.write_power` writes it).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

__all__ = [
    "POWER_COLUMNS",
    "PowerResult",
    "anova_power",
    "anova_sample_size",
    "power_analysis",
]


@dataclass(frozen=True)
class PowerResult:
    """A priori sample size of a one-way ANOVA (paper §2.3.3).

    ``nobs_total`` is the (fractional) total sample size that reaches ``power``;
    ``n_per_group = ceil(nobs_total / k_groups)``; ``achieved_power`` is the power
    with ``n_per_group * k_groups`` observations.
    """

    effect_size: float
    alpha: float
    power: float
    k_groups: int
    nobs_total: float
    n_per_group: int
    achieved_power: float


def anova_power(
    nobs_total: float,
    effect_size: float = 0.25,
    alpha: float = 0.05,
    k_groups: int = 5,
) -> float:
    """Power of a one-way ANOVA with ``nobs_total`` observations (paper §2.3.3).

    ``statsmodels`` ``FTestAnovaPower().power``; Cohen's ``f = effect_size``.

    Examples
    --------
    >>> round(anova_power(305), 3)
    0.952
    """
    from statsmodels.stats.power import FTestAnovaPower

    return float(
        FTestAnovaPower().power(
            effect_size=effect_size, nobs=nobs_total, alpha=alpha, k_groups=k_groups
        )
    )


def anova_sample_size(
    effect_size: float = 0.25,
    alpha: float = 0.05,
    power: float = 0.95,
    k_groups: int = 5,
) -> PowerResult:
    """Sample size of a one-way ANOVA, the paper's G*Power calculation (§2.3.3).

    ``FTestAnovaPower().solve_power(effect_size, alpha=alpha, power=power,
    k_groups=k_groups)`` gives the total; the paper's n_channels,min is its per-group
    ceiling.

    Examples
    --------
    >>> r = anova_sample_size()
    >>> round(r.nobs_total, 1), r.n_per_group, round(r.achieved_power, 3)
    (301.9, 61, 0.952)
    """
    import warnings

    import statsmodels.tools.sm_exceptions  # noqa: F401  (sets its filters at import)
    from statsmodels.stats.power import FTestAnovaPower

    with warnings.catch_warnings():  # a failed root search is reported below
        warnings.simplefilter("ignore")
        nobs = float(
            FTestAnovaPower().solve_power(
                effect_size=effect_size,
                nobs=None,
                alpha=alpha,
                power=power,
                k_groups=k_groups,
            )
        )
    if not math.isfinite(nobs):  # statsmodels' root finder gave up
        raise ValueError(
            f"the power analysis has no finite sample size for effect size "
            f"{effect_size:g}, alpha {alpha:g} and power {power:g}"
        )
    per_group = math.ceil(nobs / k_groups)
    return PowerResult(
        effect_size=float(effect_size),
        alpha=float(alpha),
        power=float(power),
        k_groups=int(k_groups),
        nobs_total=nobs,
        n_per_group=per_group,
        achieved_power=anova_power(per_group * k_groups, effect_size, alpha, k_groups),
    )


#: Columns of ``power.csv`` (:func:`write_power`).
POWER_COLUMNS = (
    "effect_size",
    "alpha",
    "power",
    "k_groups",
    "nobs_total",
    "n_per_group",
    "achieved_power",
    "n_channels",
    "power_at_n_channels",
)


def power_analysis(cfg: dict) -> dict[str, float | int]:
    """The a priori sample size of §2.3.3 from the config, beside the design's.

    Cohen's ``f = stats.power_effect_size``, ``alpha = stats.power_alpha``, target
    power ``stats.power_target``, one group per controller of ``uneven.controllers``
    (:func:`anova_sample_size`); plus the power that ``uneven.n_channels`` channels
    per group actually give (:func:`anova_power`).

    Returns
    -------
    dict
        The keys of :data:`POWER_COLUMNS`.

    Examples
    --------
    >>> from shcsnake.config import load_config
    >>> r = power_analysis(load_config())
    >>> r["n_per_group"], round(r["achieved_power"], 3), r["n_channels"]
    (61, 0.952, 65)
    """
    st = cfg["stats"]
    k = len(cfg["uneven"]["controllers"])
    res = anova_sample_size(
        effect_size=st["power_effect_size"],
        alpha=st["power_alpha"],
        power=st["power_target"],
        k_groups=k,
    )
    n_channels = int(cfg["uneven"]["n_channels"])
    return asdict(res) | {
        "n_channels": n_channels,
        "power_at_n_channels": anova_power(
            n_channels * k, res.effect_size, res.alpha, k
        ),
    }
