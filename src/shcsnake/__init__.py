"""shcsnake: SHC movement primitives for a simulated underwater snake robot.

A reproduction of Mohammadi, Rouse and Daltorio (2025), "Stable heteroclinic channels
for controlling a simulated aquatic serpentine robot in narrow crevices",
Frontiers in Electronics, doi:10.3389/felec.2025.1507644.
"""

__version__ = "0.1.0"

# The study's controllers, in the order used everywhere (tables, plots, categories).
STUDY_CONTROLLERS = ("serpenoid", "serpenoid_T", "shc_lu", "shc_lu_T", "shc_learned_T")
ALL_CONTROLLERS = STUDY_CONTROLLERS + ("shc_anguilliform", "shc_learned")

# Display names, as in the paper's tables.
CONTROLLER_LABELS = {
    "serpenoid": "Serpenoid",
    "serpenoid_T": "Serpenoid (+T)",
    "shc_lu": "Lateral Undulation SHC",
    "shc_lu_T": "Lateral Undulation SHC (+T)",
    "shc_learned_T": "Learned SHC (+T)",
    "shc_anguilliform": "Anguilliform SHC",
    "shc_learned": "Learned SHC",
}

#: The runs that count in the uneven-channel results (Table 5, Figure 10, statistics):
#: the robot entered the uneven section and did not leave it (SPEC §5), i.e. status ok.
VALID_UNEVEN_QUERY = "experiment == 'uneven' and status == 'ok'"
