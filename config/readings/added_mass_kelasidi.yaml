# §2.3.1 (SPEC §10 cites it as §2.1): "Fluid is viscous, incompressible, and
# irrotational in the reference frame of the robot. The authors develop equations of
# motion ... including linear drag, nonlinear drag, and added mass".
# The default reads "irrotational" as potential flow, so each link takes Kirchhoff's
# added-mass force and moment (Lamb, Hydrodynamics, ch. VI; Newman, Marine
# Hydrodynamics, ch. 4), which conserves the kinetic energy of body plus fluid.
# Reading (SPEC §2's first choice): Kelasidi's normal-only term f_A = -mu_n n n^T r''
# per link, as the cited model writes it; it is not energy-consistent (a passive robot
# in ideal fluid gains ~12 % of its energy in 1 s, docs/fidelity.md §1).
fluid:
  added_mass_form: kelasidi
