# §2.3.1 (SPEC §10 cites it as §2.1): "Fluid is viscous, incompressible, and
# irrotational in the reference frame of the robot. The authors develop equations of
# motion ... including linear drag, nonlinear drag, and added mass".
# Reading: in irrotational flow added mass is a potential-flow effect, so each link
# takes Kirchhoff's force and moment (Lamb, Hydrodynamics, ch. VI; Newman, Marine
# Hydrodynamics, ch. 4): Kelasidi's normal term plus the rotational force terms and the
# Munk moment. It conserves the kinetic energy of body plus fluid; Kelasidi's form (the
# default) lets a passive robot in ideal fluid gain ~12 % in 1 s (docs/fidelity.md §1).
fluid:
  added_mass_form: kirchhoff
