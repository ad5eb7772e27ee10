# Table 2: "λ_{1-4}  Weight parameter  [3, 7, 3, 7] (Lateral undulation SHC only)";
# §2.2.3.2: "We assign λ1 = λ2 = 3 and λ3 = λ4 = 7".
# Reading: Table 2's order (SPEC follows the text): the lateral-undulation weights,
# and so the learning's starting point, read λ1 = 3, λ2 = 7, λ3 = 3, λ4 = 7.
shc:
  lambda: [3.0, 7.0, 3.0, 7.0]
