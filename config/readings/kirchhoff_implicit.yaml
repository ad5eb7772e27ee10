# The two physical readings together (issue 20 §3): §2.3.1's "irrotational in the
# reference frame of the robot" as Kirchhoff's potential-flow added mass, and §3.2's
# "this can be resolved with smaller time steps during contact" as the implicit
# stiction step that converges at the 1 ms step (docs/fidelity.md).
fluid:
  added_mass_form: kirchhoff
contact:
  stiction: implicit
