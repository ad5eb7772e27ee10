# §2.3.1: "The authors develop equations of motion ... including linear drag, nonlinear
# drag, and added mass"; SPEC §2 makes the normal added mass configurable and §10 lists
# it among the readings.
# Reading: the fluid model without the normal added mass (the paper's own words include
# it: this tests how much of the fit depends on it, it is not a reading of ambiguous
# words).
fluid:
  added_mass: false
