"""shcsnake: SHC movement primitives for a simulated underwater snake robot.

A reproduction of Mohammadi, Rouse and Daltorio (2025), "Stable heteroclinic channels
for controlling a simulated aquatic serpentine robot in narrow crevices",
Frontiers in Electronics, doi:10.3389/felec.2025.1507644.
"""

__version__ = "0.1.0"

from typing import Any, NamedTuple


class Look(NamedTuple):
    """How a controller is shown: its name in the paper's tables, its short name on
    crowded axes (Fig. 10B–D), its colour and marker in the figures."""

    label: str
    short: str
    color: str
    marker: str


# The one registry of how the controllers are shown. Which controllers exist, and in
# what order, is the config's: the keys of ``controllers`` in the order of their ids
# (see :func:`controllers`, :class:`shcsnake.study.Study`).
# Okabe–Ito colours: orange/vermillion (serpenoid), sky blue/blue (LU SHC), bluish
# green (learned), reddish purple (anguilliform); the pairs with and without tactile
# sensing share a hue (lighter without, darker with) and a marker.
LOOKS: dict[str, Look] = {
    "serpenoid": Look("Serpenoid", "Serp.", "#E69F00", "s"),
    "serpenoid_T": Look("Serpenoid (+T)", "Serp.\n(+T)", "#D55E00", "s"),
    "shc_lu": Look("Lateral Undulation SHC", "LU\nSHC", "#56B4E9", "o"),
    "shc_lu_T": Look("Lateral Undulation SHC (+T)", "LU\nSHC\n(+T)", "#0072B2", "o"),
    "shc_learned_T": Look("Learned SHC (+T)", "Learned\nSHC\n(+T)", "#009E73", "D"),
    "shc_anguilliform": Look("Anguilliform SHC", "Angu.\nSHC", "#CC79A7", "^"),
    "shc_learned": Look("Learned SHC", "Learned\nSHC", "#009E73", "D"),
    # the paper's future work (§4, docs/future.md): tactile adaptation per joint
    "serpenoid_joint_T": Look(
        "Serpenoid (+T per joint)", "Serp.\n(+T/j)", "#8C510A", "v"
    ),
    "shc_joint_T": Look("LU SHC (+T per joint)", "LU\nSHC\n(+T/j)", "#332288", "P"),
}

#: Display names, as in the paper's tables (a controller without a look shows its name).
CONTROLLER_LABELS: dict[str, str] = {c: look.label for c, look in LOOKS.items()}


def controllers(cfg: dict[str, Any]) -> tuple[str, ...]:
    """The controllers of ``cfg``, in the order used everywhere (tables, plots,
    categories): the order of their ids (:attr:`shcsnake.study.Study.order`)."""
    entries = cfg["controllers"]
    return tuple(sorted(entries, key=lambda c: int(entries[c]["id"])))


def study_controllers(cfg: dict[str, Any]) -> tuple[str, ...]:
    """The controllers the claims compare: the uneven channels' (the paper's five in
    the default config); :attr:`shcsnake.study.Study.judged_controllers` is the same,
    from the judged experiment of the registry."""
    return tuple(cfg["uneven"]["controllers"])


def controller_label(controller: str) -> str:
    """Display name of a controller (the paper's wording); unknown names pass through."""
    look = LOOKS.get(str(controller))
    return look.label if look else str(controller)


def __getattr__(name: str) -> tuple[str, ...]:
    """``ALL_CONTROLLERS`` and ``STUDY_CONTROLLERS``: :func:`controllers` and
    :func:`study_controllers` of the packaged default config (the paper's), read on
    first use. Kept for the modules not yet given the run's
    :class:`~shcsnake.study.Study`; a run's code takes its controllers from that."""
    if name not in ("ALL_CONTROLLERS", "STUDY_CONTROLLERS"):
        raise AttributeError(f"module 'shcsnake' has no attribute {name!r}")
    from shcsnake.config import default_config_path, read_yaml

    cfg = read_yaml(default_config_path())
    value = controllers(cfg) if name == "ALL_CONTROLLERS" else study_controllers(cfg)
    globals()[name] = value
    return value


#: The runs that count in the uneven-channel results (Table 5, Figure 10, statistics):
#: the robot entered the uneven section and did not leave it (SPEC §5), i.e. status ok.
VALID_UNEVEN_QUERY = "experiment == 'uneven' and status == 'ok'"
