# SPEC.md's first choices for every reading, the defaults before the sensitivity study
# chose them from its evidence (docs/fidelity.md §6): ‖COT‖ in Eq. (21) as the scalar
# |COT|, Eq. (20) over the displacement since t_start, and W_min as the Euclidean
# distance to the opposite wall; Kelasidi's added mass and Eq. (23) stepped explicitly.
# (The other readings' SPEC choices are still the defaults.)
learning:
  cot_norm: scalar
metrics:
  cot_distance: displacement
uneven:
  width_min_rule: euclidean
fluid:
  added_mass_form: kelasidi
contact:
  stiction: explicit
