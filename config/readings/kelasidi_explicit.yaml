# The two physical readings at SPEC's first choices together (issue 20 §3), i.e. the
# defaults before the study adopted the energy-consistent added mass and the implicit
# stiction step: §2.3.1's "irrotational" fluid with Kelasidi's normal-only added mass,
# and Eq. (23) stepped explicitly at 1 ms (§3.2: "frictional forces are overestimated
# such that the robot slows abruptly").
fluid:
  added_mass_form: kelasidi
contact:
  stiction: explicit
